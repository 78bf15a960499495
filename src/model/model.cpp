#include "cfmpc/model/model.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "cfmpc/spatial/rotation.hpp"

namespace cfmpc {

namespace {

template <class Items>
std::string joinNames(const Items& items) {
  std::ostringstream out;
  for (size_t i = 0; i < items.size(); ++i) out << (i ? ", " : "") << "'" << items[i].name << "'";
  return out.str();
}

}  // namespace

int Model::linkIndex(const std::string& link_name) const {
  for (size_t k = 0; k < links_.size(); ++k)
    if (links_[k].name == link_name) return static_cast<int>(k);
  throw std::invalid_argument("model '" + name_ + "': no link named '" + link_name +
                              "' (links: " + joinNames(links_) + ")");
}

int Model::frameIndex(const std::string& frame_name) const {
  for (size_t k = 0; k < frames_.size(); ++k)
    if (frames_[k].name == frame_name) return static_cast<int>(k);
  throw std::invalid_argument("model '" + name_ + "': no frame named '" + frame_name +
                              "' (frames: " + joinNames(frames_) + ")");
}

int Model::tipFrameIndex() const {
  for (size_t k = frames_.size(); k-- > 0;)
    if (frames_[k].link == nq()) return static_cast<int>(k);
  return static_cast<int>(frames_.size()) - 1;  // not reached: every link has its own frame
}

bool Model::hasFrame(const std::string& frame_name) const {
  for (const Frame& f : frames_)
    if (f.name == frame_name) return true;
  return false;
}

Model Model::withGravity(const Eigen::Vector3d& gravity) const {
  if (!gravity.allFinite()) throw std::invalid_argument("model '" + name_ + "': gravity must be finite");
  Model copy = *this;
  copy.gravity_ = gravity;
  return copy;
}

Model Model::withLinkInertia(int k, const Inertia& inertia) const {
  const std::string where = "model '" + name_ + "', link " + std::to_string(k);
  if (k < 1 || k > nq()) throw std::invalid_argument(where + ": expected a moving link 1.." + std::to_string(nq()));
  if (const char* defect = inertiaDefect(inertia)) throw std::invalid_argument(where + ": " + defect);
  if (!(inertia.mass > 0.0)) throw std::invalid_argument(where + ": a moving link needs a positive mass");
  Model copy = *this;
  copy.links_[static_cast<size_t>(k)].inertia = inertia;
  return copy;
}

bool Model::setLinkInertia(int k, const Inertia& inertia) noexcept {
  if (k < 1 || k > nq() || inertiaDefect(inertia) != nullptr || !(inertia.mass > 0.0) || !inertia.com.allFinite())
    return false;
  links_[static_cast<size_t>(k)].inertia = inertia;
  return true;
}

ModelBuilder::ModelBuilder(std::string model_name, std::string base_name) {
  model_.name_ = std::move(model_name);
  Link base;
  base.name = base_name;
  model_.links_.push_back(base);
  model_.frames_.push_back(Frame{base_name, 0, Transform{}});
}

void ModelBuilder::checkNewName(const std::string& name, const char* what) const {
  if (name.empty()) throw std::invalid_argument("model '" + model_.name_ + "': " + what + " with an empty name");
  if (model_.hasFrame(name))
    throw std::invalid_argument("model '" + model_.name_ + "': " + what + " '" + name +
                                "' has the name of an existing frame");
}

ModelBuilder& ModelBuilder::setBaseInertia(const Inertia& inertia) {
  if (const char* defect = inertiaDefect(inertia))
    throw std::invalid_argument("model '" + model_.name_ + "', base link '" + model_.links_[0].name +
                                "': " + defect);
  model_.links_[0].inertia = inertia;
  return *this;
}

ModelBuilder& ModelBuilder::addLink(const std::string& link_name, const Joint& joint, const Inertia& inertia) {
  checkNewName(link_name, "link");
  const std::string where = "model '" + model_.name_ + "', link '" + link_name + "' (joint '" + joint.name + "')";
  if (std::abs(joint.axis.norm() - 1.0) > 1e-9)
    throw std::invalid_argument(where + ": joint axis must be a unit vector, got norm " +
                                std::to_string(joint.axis.norm()));
  if (!isRotation(joint.placement.rotation) || !joint.placement.translation.allFinite())
    throw std::invalid_argument(where + ": joint placement is not a finite proper rotation and translation");
  if (std::isnan(joint.position_lower) || std::isnan(joint.position_upper) || !(joint.position_lower <= joint.position_upper))
    throw std::invalid_argument(where + ": position limits [" + std::to_string(joint.position_lower) + ", " +
                                std::to_string(joint.position_upper) + "] are empty");
  if (!(joint.velocity_limit > 0.0) || !(joint.effort_limit > 0.0))
    throw std::invalid_argument(where + ": velocity and effort limits must be positive, got " +
                                std::to_string(joint.velocity_limit) + " and " + std::to_string(joint.effort_limit));
  if (const char* defect = inertiaDefect(inertia)) throw std::invalid_argument(where + ": " + defect);
  if (!(inertia.mass > 0.0)) throw std::invalid_argument(where + ": a moving link needs a positive mass");

  Link link;
  link.name = link_name;
  link.joint = joint;
  link.joint.axis_index = -1;
  link.joint.axis_sign = 1.0;
  for (int k = 0; k < 3; ++k)
    if (std::abs(joint.axis(k)) == 1.0 && joint.axis.squaredNorm() == 1.0) {
      link.joint.axis_index = k;
      link.joint.axis_sign = joint.axis(k);
    }
  link.joint.placement_rotates = joint.placement.rotation != Eigen::Matrix3d::Identity();
  link.inertia = inertia;
  model_.links_.push_back(link);
  model_.frames_.push_back(Frame{link_name, lastLink(), Transform{}});
  return *this;
}

ModelBuilder& ModelBuilder::addCollisionShape(int link, const CollisionShape& shape) {
  if (link < 0 || link > lastLink())
    throw std::invalid_argument("model '" + model_.name_ + "': collision shape on unknown link " + std::to_string(link));
  const bool ok = (shape.type == ShapeType::Sphere && shape.radius > 0.0) ||
                  (shape.type == ShapeType::Cylinder && shape.radius > 0.0 && shape.length > 0.0) ||
                  (shape.type == ShapeType::Box && (shape.size.array() > 0.0).all());
  if (!ok)
    throw std::invalid_argument("model '" + model_.name_ + "', link '" + model_.links_[static_cast<size_t>(link)].name +
                                "': collision shape with non-positive dimensions");
  model_.links_[static_cast<size_t>(link)].collision_shapes.push_back(shape);
  return *this;
}

ModelBuilder& ModelBuilder::addFrame(const std::string& frame_name, int link, const Transform& placement) {
  checkNewName(frame_name, "frame");
  if (link < 0 || link > lastLink())
    throw std::invalid_argument("model '" + model_.name_ + "': frame '" + frame_name + "' on unknown link " +
                                std::to_string(link));
  model_.frames_.push_back(Frame{frame_name, link, placement});
  return *this;
}

ModelBuilder& ModelBuilder::setGravity(const Eigen::Vector3d& gravity) {
  if (!gravity.allFinite()) throw std::invalid_argument("model '" + model_.name_ + "': gravity must be finite");
  model_.gravity_ = gravity;
  return *this;
}

ModelBuilder& ModelBuilder::addNote(std::string note) {
  model_.notes_.push_back(std::move(note));
  return *this;
}

Model ModelBuilder::build() const {
  if (model_.links_.size() < 2)
    throw std::invalid_argument("model '" + model_.name_ + "': a chain needs at least one moving joint");
  Model model = model_;
  const int n = model.nq();
  model.position_lower_.resize(n);
  model.position_upper_.resize(n);
  model.velocity_limit_.resize(n);
  model.effort_limit_.resize(n);
  for (int k = 1; k <= n; ++k) {
    const Joint& j = model.links_[static_cast<size_t>(k)].joint;
    model.position_lower_(k - 1) = j.position_lower;
    model.position_upper_(k - 1) = j.position_upper;
    model.velocity_limit_(k - 1) = j.velocity_limit;
    model.effort_limit_(k - 1) = j.effort_limit;
  }
  return model;
}

}  // namespace cfmpc

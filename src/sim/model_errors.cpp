// See cfmpc/sim/model_errors.hpp.

#include "cfmpc/sim/model_errors.hpp"

#include <cmath>
#include <stdexcept>

namespace cfmpc {
namespace {

void checkJointVector(const Model& model, const Eigen::VectorXd& values, const char* name, const std::string& where) {
  if (values.size() == 0) return;
  if (values.size() != model.nv())
    throw std::invalid_argument(where + ": " + name + " has " + std::to_string(values.size()) + " values, expected " +
                                std::to_string(model.nv()) + " (one per joint) or none");
  for (int i = 0; i < values.size(); ++i)
    if (!(std::isfinite(values(i)) && values(i) >= 0.0))
      throw std::invalid_argument(where + ": " + name + "(" + std::to_string(i) + ") = " + std::to_string(values(i)) +
                                  " for joint '" + model.joint(i + 1).name + "', expected finite and >= 0");
}

}  // namespace

double ModelErrors::massScaleOf(int link) const {
  return link_mass_scale.size() ? mass_scale * link_mass_scale(link - 1) : mass_scale;
}

Inertia ModelErrors::scaled(Inertia inertia, int link) const {
  const double scale = massScaleOf(link);
  inertia.mass *= scale;
  inertia.rotational_inertia *= scale;
  return inertia;
}

void ModelErrors::validate(const Model& model, const std::string& where) const {
  checkJointVector(model, joint_damping, "joint_damping", where);
  checkJointVector(model, armature, "armature", where);
  checkJointVector(model, friction_loss, "friction_loss", where);
  if (!(std::isfinite(mass_scale) && mass_scale > 0.0 && mass_scale <= kMaximumMassScale))
    throw std::invalid_argument(where + ": mass_scale = " + std::to_string(mass_scale) + ", expected in (0, " +
                                std::to_string(static_cast<int>(kMaximumMassScale)) + "]");
  checkJointVector(model, link_mass_scale, "link_mass_scale", where);
  for (int i = 0; i < link_mass_scale.size(); ++i)
    if (!(link_mass_scale(i) > 0.0 && link_mass_scale(i) <= kMaximumMassScale))
      throw std::invalid_argument(where + ": link_mass_scale(" + std::to_string(i) + ") = " +
                                  std::to_string(link_mass_scale(i)) + ", expected in (0, " +
                                  std::to_string(static_cast<int>(kMaximumMassScale)) + "]");
  if (!(std::isfinite(payload_mass) && payload_mass >= 0.0))
    throw std::invalid_argument(where + ": payload mass = " + std::to_string(payload_mass) + " kg, expected finite and >= 0");
  if (!payload_center.allFinite()) throw std::invalid_argument(where + ": the payload's center is not finite");
  if (!payload_frame.empty() && model.frame(model.frameIndex(payload_frame)).link < 1)  // frameIndex names the known frames
    throw std::invalid_argument(where + ": the payload's frame '" + payload_frame +
                                "' is on the fixed base, expected a frame on a moving link");
}

Inertia ModelErrors::payload(const Model& model, int& link) const {
  link = model.nq();
  Eigen::Vector3d center = payload_center;
  if (!payload_frame.empty()) {
    const Frame& frame = model.frame(model.frameIndex(payload_frame));
    link = frame.link;
    center = frame.placement.act(payload_center);
  }
  return Inertia{payload_mass, center, Eigen::Matrix3d::Zero()};
}

Model withMassErrors(const Model& model, const ModelErrors& errors) {
  errors.validate(model, "model errors");
  Model result = model;
  for (int k = 1; k <= model.nq(); ++k) result = result.withLinkInertia(k, errors.scaled(model.link(k).inertia, k));
  if (errors.payload_mass > 0.0) {
    int link = 0;
    const Inertia payload = errors.payload(model, link);
    result = result.withLinkInertia(link, result.link(link).inertia + payload);
  }
  return result;
}

}  // namespace cfmpc

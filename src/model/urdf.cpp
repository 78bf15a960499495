#include "cfmpc/model/urdf.hpp"

#include <console_bridge/console.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <urdf_parser/urdf_parser.h>

namespace cfmpc {

namespace {

// urdfdom reports through console_bridge and returns null; collect its words for our message.
class CapturedConsole : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_WARN) return;
    if (!messages.empty()) messages += "; ";
    messages += text;
  }
  std::string messages;
};

Transform toTransform(const urdf::Pose& pose) {
  Transform t;
  t.rotation = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  t.translation = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return t;
}

const char* jointTypeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

void addCollision(ModelBuilder& builder, int link, const urdf::Geometry& geometry, const Transform& placement,
                  const std::string& link_name) {
  switch (geometry.type) {
    case urdf::Geometry::SPHERE:
      builder.addCollisionShape(link, CollisionShape::sphere(static_cast<const urdf::Sphere&>(geometry).radius, placement));
      break;
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(geometry);
      builder.addCollisionShape(link, CollisionShape::cylinder(c.radius, c.length, placement));
      break;
    }
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(geometry);
      builder.addCollisionShape(link, CollisionShape::box(Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z), placement));
      break;
    }
    default:
      builder.addNote("link '" + link_name + "': mesh collision geometry skipped (only sphere, cylinder, box)");
  }
}

class ChainBuilder {
 public:
  ChainBuilder(const urdf::ModelInterface& urdf, std::string source) : urdf_(urdf), source_(std::move(source)) {}

  Model build(const UrdfOptions& options);

 private:
  // A group: the links welded to `head` by fixed joints, each with its placement in head's frame.
  struct Group {
    urdf::LinkConstSharedPtr head;
    std::vector<std::pair<urdf::LinkConstSharedPtr, Transform>> members;
    std::vector<std::pair<urdf::JointConstSharedPtr, Transform>> moving_children;  // joint, parent-in-head
  };

  [[noreturn]] void fail(const std::string& what) const {
    throw std::invalid_argument("URDF " + source_ + ": " + what);
  }
  void checkTree() const;
  Group collectGroup(const urdf::LinkConstSharedPtr& head) const;
  Inertia groupInertia(const Group& group, bool moving) const;
  Joint convertJoint(const urdf::Joint& joint, const Transform& parent_in_head) const;

  const urdf::ModelInterface& urdf_;
  std::string source_;
};

// urdfdom accepts a link that is the child of two joints, and a kinematic loop away from the root;
// both would make the walks below repeat links (mass counted twice) or never end.
void ChainBuilder::checkTree() const {
  std::map<std::string, std::string> parent_joint;
  for (const auto& [name, joint] : urdf_.joints_) {
    const auto [it, inserted] = parent_joint.emplace(joint->child_link_name, name);
    if (!inserted)
      fail("link '" + joint->child_link_name + "' is the child of two joints ('" + it->second + "' and '" + name +
           "'); a URDF must be a tree");
  }
  // With one parent per link, a link not reached from the root lies on a loop.
  std::set<std::string> reached;
  std::vector<urdf::LinkConstSharedPtr> stack{urdf_.getRoot()};
  while (!stack.empty()) {
    const urdf::LinkConstSharedPtr link = stack.back();
    stack.pop_back();
    reached.insert(link->name);
    for (const urdf::LinkSharedPtr& child : link->child_links) stack.push_back(child);
  }
  for (const auto& [name, link] : urdf_.links_)
    if (!reached.count(name))
      fail("link '" + name + "' is not connected to the root link '" + urdf_.getRoot()->name +
           "' (it lies on a kinematic loop); a URDF must be a tree");
}

ChainBuilder::Group ChainBuilder::collectGroup(const urdf::LinkConstSharedPtr& head) const {
  Group group;
  group.head = head;
  std::vector<std::pair<urdf::LinkConstSharedPtr, Transform>> stack{{head, Transform{}}};
  while (!stack.empty()) {
    auto [link, in_head] = stack.back();
    stack.pop_back();
    group.members.emplace_back(link, in_head);
    for (const urdf::JointSharedPtr& joint : link->child_joints) {
      if (joint->type == urdf::Joint::FLOATING || joint->type == urdf::Joint::PLANAR || joint->type == urdf::Joint::UNKNOWN)
        fail("joint '" + joint->name + "' has unsupported type '" + jointTypeName(joint->type) +
             "' (supported: revolute, continuous, prismatic, fixed)");
      if (joint->type == urdf::Joint::FIXED) {
        urdf::LinkConstSharedPtr child = urdf_.getLink(joint->child_link_name);
        stack.emplace_back(child, in_head * toTransform(joint->parent_to_joint_origin_transform));
      } else {
        group.moving_children.emplace_back(joint, in_head);
      }
    }
  }
  return group;
}

Inertia ChainBuilder::groupInertia(const Group& group, bool moving) const {
  Inertia total;
  bool any_inertial = false;
  for (const auto& [link, in_head] : group.members) {
    if (!link->inertial) continue;
    const urdf::Inertial& in = *link->inertial;
    Inertia body;
    body.mass = in.mass;
    body.rotational_inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (const char* defect = inertiaDefect(body))
      fail("link '" + link->name + "' <inertial>: " + defect + " (mass " + std::to_string(in.mass) + ")");
    const Transform inertial_frame = toTransform(in.origin);
    body.com = inertial_frame.translation;
    body.rotational_inertia = inertial_frame.rotation * body.rotational_inertia * inertial_frame.rotation.transpose();
    total = total + body.transformed(in_head);
    any_inertial = true;
  }
  if (moving && !any_inertial)
    fail("moving link '" + group.head->name + "' has no <inertial> (nor has any link fixed to it)");
  if (moving && !(total.mass > 0.0))
    fail("moving link '" + group.head->name + "' has zero mass: its joint-space inertia would be singular");
  return total;
}

Joint ChainBuilder::convertJoint(const urdf::Joint& joint, const Transform& parent_in_head) const {
  if (joint.mimic) fail("joint '" + joint.name + "' mimics another joint; mimic joints are not supported");
  Joint out;
  out.name = joint.name;
  out.type = joint.type == urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
  out.placement = parent_in_head * toTransform(joint.parent_to_joint_origin_transform);
  const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
  if (!(axis.norm() > 1e-12) || !axis.allFinite()) fail("joint '" + joint.name + "' has a zero or non-finite axis");
  out.axis = axis.normalized();
  if (joint.limits) {
    if (joint.type != urdf::Joint::CONTINUOUS) {
      out.position_lower = joint.limits->lower;
      out.position_upper = joint.limits->upper;
      if (!(out.position_lower <= out.position_upper))
        fail("joint '" + joint.name + "' <limit>: lower " + std::to_string(out.position_lower) + " > upper " +
             std::to_string(out.position_upper));
    }
    for (const auto& [attribute, value] : {std::pair<const char*, double>{"velocity", joint.limits->velocity},
                                           std::pair<const char*, double>{"effort", joint.limits->effort}})
      if (!(value >= 0.0))
        fail("joint '" + joint.name + "' <limit>: " + attribute + " " + std::to_string(value) +
             ", expected a number >= 0 (0: no limit)");
    if (joint.limits->velocity > 0.0) out.velocity_limit = joint.limits->velocity;
    if (joint.limits->effort > 0.0) out.effort_limit = joint.limits->effort;
  }
  return out;
}

Model ChainBuilder::build(const UrdfOptions& options) {
  checkTree();
  urdf::LinkConstSharedPtr root = options.root_link.empty() ? urdf_.getRoot() : urdf_.getLink(options.root_link);
  if (!root) fail("unknown root link '" + options.root_link + "'");
  urdf::LinkConstSharedPtr tip;
  if (!options.tip_link.empty()) {
    tip = urdf_.getLink(options.tip_link);
    if (!tip) fail("unknown tip link '" + options.tip_link + "'");
  }

  // With a tip, the chain is the path up from it; check that it reaches the root.
  std::set<std::string> on_path;
  if (tip) {
    for (urdf::LinkConstSharedPtr l = tip; l; l = l->getParent()) {
      on_path.insert(l->name);
      if (l == root) break;
      if (!l->getParent()) fail("tip link '" + tip->name + "' is not below root link '" + root->name + "'");
    }
  }

  std::vector<Group> groups{collectGroup(root)};
  std::vector<urdf::JointConstSharedPtr> joints;
  std::vector<Transform> joint_parent_in_head;
  for (;;) {
    const Group& g = groups.back();
    const bool is_base = groups.size() == 1;
    const bool holds_tip = tip && std::any_of(g.members.begin(), g.members.end(),
                                              [&](const auto& m) { return m.first == tip; });
    std::vector<size_t> next;
    for (size_t c = 0; c < g.moving_children.size(); ++c) {
      const auto& joint = g.moving_children[c].first;
      if (holds_tip || (tip && !on_path.count(joint->child_link_name))) {
        if (is_base && !holds_tip) continue;  // another arm on the fixed base: it does not move this chain
        fail("branch: moving joint '" + joint->name + "' (to link '" + joint->child_link_name + "') hangs off link '" +
             g.head->name + "' " + (holds_tip ? "past the tip" : "off the chain") +
             "; the chain's dynamics would leave its mass out (choose root_link/tip_link accordingly)");
      }
      next.push_back(c);
    }
    if (next.empty()) {
      if (tip && !holds_tip) fail("tip link '" + tip->name + "' was not reached from root '" + root->name + "'");
      break;
    }
    if (next.size() > 1)
      fail("branch at link '" + g.head->name + "': " + std::to_string(next.size()) +
           " moving joints lead on (e.g. '" + g.moving_children[next[0]].first->name + "' and '" +
           g.moving_children[next[1]].first->name + "'); name tip_link to pick one chain");
    const auto& [joint, parent_in_head] = g.moving_children[next[0]];
    joints.push_back(joint);
    joint_parent_in_head.push_back(parent_in_head);
    groups.push_back(collectGroup(urdf_.getLink(joint->child_link_name)));
  }
  if (joints.empty()) fail("no moving joint between root '" + root->name + "' and the tip");

  ModelBuilder builder(urdf_.getName(), root->name);
  const auto add_members = [&](const Group& g, int link) {
    for (const auto& [member, in_head] : g.members) {
      if (member != g.head) builder.addFrame(member->name, link, in_head);
      for (const urdf::CollisionSharedPtr& col : member->collision_array) {
        if (!col || !col->geometry) continue;
        const Transform placement = in_head * toTransform(col->origin);
        try {
          addCollision(builder, link, *col->geometry, placement, member->name);
        } catch (const std::invalid_argument& e) {
          fail("link '" + member->name + "' <collision>: " + e.what());
        }
      }
    }
  };
  builder.setBaseInertia(groupInertia(groups[0], false));
  add_members(groups[0], 0);
  for (size_t k = 0; k < joints.size(); ++k) {
    const Group& g = groups[k + 1];
    try {
      builder.addLink(g.head->name, convertJoint(*joints[k], joint_parent_in_head[k]), groupInertia(g, true));
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      if (what.rfind("URDF ", 0) == 0) throw;
      fail(what);
    }
    add_members(g, builder.lastLink());
  }
  return builder.build();
}

std::mutex& consoleMutex() {
  static std::mutex m;
  return m;
}

// console_bridge keeps a pointer to the handler: it must be restored even if urdfdom throws.
class ConsoleCapture {
 public:
  ConsoleCapture() : lock_(consoleMutex()) { console_bridge::useOutputHandler(&console_); }
  ~ConsoleCapture() { console_bridge::restorePreviousOutputHandler(); }
  ConsoleCapture(const ConsoleCapture&) = delete;
  ConsoleCapture& operator=(const ConsoleCapture&) = delete;
  const std::string& messages() const { return console_.messages; }

 private:
  std::lock_guard<std::mutex> lock_;
  CapturedConsole console_;
};

// Far above any robot description; a path naming something else (a device, a disk image) must not
// be read for ever or into all memory.
constexpr std::uintmax_t kMaxUrdfBytes = 64u << 20;

// urdfdom's links own their children, so a kinematic loop in the file is a shared_ptr cycle that
// would outlive the model (a leak per load); emptying the child lists frees it.
class ChildLinkRelease {
 public:
  explicit ChildLinkRelease(urdf::ModelInterface& urdf) : urdf_(urdf) {}
  ~ChildLinkRelease() {
    for (auto& entry : urdf_.links_) entry.second->child_links.clear();
  }
  ChildLinkRelease(const ChildLinkRelease&) = delete;
  ChildLinkRelease& operator=(const ChildLinkRelease&) = delete;

 private:
  urdf::ModelInterface& urdf_;
};

}  // namespace

Model loadUrdfFromString(const std::string& xml, const UrdfOptions& options, const std::string& source_name) {
  urdf::ModelInterfaceSharedPtr urdf;
  std::string messages;
  {
    ConsoleCapture capture;
    urdf = urdf::parseURDF(xml);
    messages = capture.messages();
  }
  if (!urdf)
    throw std::invalid_argument("URDF " + source_name + ": malformed or invalid (urdfdom: " +
                                (messages.empty() ? std::string("no details") : messages) + ")");
  const ChildLinkRelease release(*urdf);
  try {
    return ChainBuilder(*urdf, source_name).build(options);
  } catch (const std::invalid_argument& e) {
    // ModelBuilder's own checks do not know the file.
    if (std::string(e.what()).rfind("URDF " + source_name + ": ", 0) == 0) throw;
    throw std::invalid_argument("URDF " + source_name + ": " + e.what());
  }
}

Model loadUrdf(const std::string& path, const UrdfOptions& options) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) throw std::invalid_argument("URDF " + path + ": file not found or not readable");
  if (!std::filesystem::is_regular_file(status))
    throw std::invalid_argument("URDF " + path + ": not a regular file, expected a URDF (XML) file");
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error || size > kMaxUrdfBytes)
    throw std::invalid_argument("URDF " + path + ": larger than " + std::to_string(kMaxUrdfBytes >> 20) +
                                " MiB, expected a URDF (XML) file");
  std::ifstream file(path);
  if (!file) throw std::invalid_argument("URDF " + path + ": file not found or not readable");
  std::stringstream text;
  text << file.rdbuf();
  return loadUrdfFromString(text.str(), options, path);
}

}  // namespace cfmpc

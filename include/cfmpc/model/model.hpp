#pragma once
// The robot: a serial chain of rigid links joined by 1-DOF joints (paper §II-A). Link 0 is the
// fixed base; link k (k = 1..n) is moved by joint k, whose coordinate is q[k-1]. Links joined by
// fixed joints are already merged into one link here (their inertias summed, their names kept as
// frames). A Model is immutable once built; ModelBuilder and loadUrdf() build it.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "cfmpc/model/collision_shape.hpp"
#include "cfmpc/spatial/inertia.hpp"
#include "cfmpc/spatial/transform.hpp"

namespace cfmpc {

enum class JointType { Revolute, Prismatic };

struct Joint {
  std::string name;
  JointType type = JointType::Revolute;
  Transform placement;  // joint frame in the parent link's frame, at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, in the joint frame
  // Limits. A continuous joint has infinite position limits; an unspecified velocity or effort
  // limit (URDF value 0) is infinite.
  double position_lower = -std::numeric_limits<double>::infinity();
  double position_upper = std::numeric_limits<double>::infinity();
  double velocity_limit = std::numeric_limits<double>::infinity();
  double effort_limit = std::numeric_limits<double>::infinity();

  // Derived by ModelBuilder::addLink for the kinematics' fast paths; not to be set by hand.
  int axis_index = -1;            // k if axis = ±e_k, else −1
  double axis_sign = 1.0;         // the sign of that axis
  bool placement_rotates = true;  // false if placement.rotation is exactly the identity
};

struct Link {
  std::string name;
  Joint joint;      // the joint that moves this link; unused for link 0
  Inertia inertia;  // in this link's frame
  std::vector<CollisionShape> collision_shapes;  // in this link's frame
};

// A named frame rigidly attached to a link (the flange, a tool, a merged URDF link).
struct Frame {
  std::string name;
  int link = 0;
  Transform placement;  // in the link's frame
};

class Model {
 public:
  const std::string& name() const { return name_; }
  int nq() const { return static_cast<int>(links_.size()) - 1; }
  int nv() const { return nq(); }
  int numLinks() const { return static_cast<int>(links_.size()); }  // n + 1, with the base

  const std::vector<Link>& links() const { return links_; }
  const Link& link(int k) const { return links_.at(static_cast<size_t>(k)); }
  const Joint& joint(int k) const { return link(k).joint; }  // k = 1..n
  const std::vector<Frame>& frames() const { return frames_; }
  const Frame& frame(int index) const { return frames_.at(static_cast<size_t>(index)); }
  const Eigen::Vector3d& gravity() const { return gravity_; }

  // Limits stacked over the joints (size n).
  const Eigen::VectorXd& positionLower() const { return position_lower_; }
  const Eigen::VectorXd& positionUpper() const { return position_upper_; }
  const Eigen::VectorXd& velocityLimit() const { return velocity_limit_; }
  const Eigen::VectorXd& effortLimit() const { return effort_limit_; }

  // Throw std::invalid_argument naming the unknown name and the known ones.
  int linkIndex(const std::string& link_name) const;
  int frameIndex(const std::string& frame_name) const;
  bool hasFrame(const std::string& frame_name) const;
  // The frame at the chain's tip: the last frame on link n (from loadUrdf, the tip link or the last
  // link fixed to it, a flange such as lwr_flange or iiwa_flange). The end-effector frame of the
  // costs and the controller where none is named.
  int tipFrameIndex() const;

  // Notes from loading that change nothing in the dynamics (e.g. mesh collision geometry skipped).
  const std::vector<std::string>& notes() const { return notes_; }

  // A copy with another gravity vector (world frame, m/s²).
  Model withGravity(const Eigen::Vector3d& gravity) const;
  // A copy in which moving link k (1..n) has `inertia` (its frame). Throws std::invalid_argument on
  // a link out of range or an inertia ModelBuilder::addLink would reject.
  Model withLinkInertia(int k, const Inertia& inertia) const;
  // The one change a built model takes in place, for an identified payload or link mass: moving link
  // k's inertia. Every algorithm reads it at each call, so the next one sees it; no allocation.
  // Returns false, and changes nothing, where withLinkInertia would throw.
  bool setLinkInertia(int k, const Inertia& inertia) noexcept;

 private:
  friend class ModelBuilder;
  std::string name_;
  std::vector<Link> links_;
  std::vector<Frame> frames_;
  Eigen::Vector3d gravity_{0.0, 0.0, -9.81};
  Eigen::VectorXd position_lower_, position_upper_, velocity_limit_, effort_limit_;
  std::vector<std::string> notes_;
};

// Builds a Model link by link from the base outwards, checking each part as it is added.
class ModelBuilder {
 public:
  explicit ModelBuilder(std::string model_name, std::string base_name = "base");

  // Mass and shapes of the fixed base (link 0); they do not enter the dynamics.
  ModelBuilder& setBaseInertia(const Inertia& inertia);
  // Appends link k+1 moved by `joint` relative to the current last link. Throws
  // std::invalid_argument on a non-unit axis, an empty range of limits, a non-physical inertia or
  // a duplicate name.
  ModelBuilder& addLink(const std::string& link_name, const Joint& joint, const Inertia& inertia);
  ModelBuilder& addCollisionShape(int link, const CollisionShape& shape);
  ModelBuilder& addFrame(const std::string& frame_name, int link, const Transform& placement);
  ModelBuilder& setGravity(const Eigen::Vector3d& gravity);
  ModelBuilder& addNote(std::string note);
  int lastLink() const { return static_cast<int>(model_.links_.size()) - 1; }

  // Throws std::invalid_argument if a moving link has no mass (M would be singular).
  Model build() const;

 private:
  void checkNewName(const std::string& name, const char* what) const;
  Model model_;
};

}  // namespace cfmpc

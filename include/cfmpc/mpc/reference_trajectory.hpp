#pragma once
// Time-varying references of the MPC (paper §IV): the end-effector position p_des(t) and orientation
// R_des(t), and the desired contact force λ_des(t). Evaluated for every node at every update, so
// they return fixed-size values and never allocate.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "cfmpc/spatial/rotation.hpp"

namespace cfmpc {

struct Reference {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();        // p_des [m], world
  Eigen::Matrix3d orientation = Eigen::Matrix3d::Identity();  // R_des, world
  Eigen::Vector3d contact_force = Eigen::Vector3d::Zero();    // λ_des [N], world
};

class ReferenceTrajectory {
 public:
  virtual ~ReferenceTrajectory() = default;
  virtual Reference at(double t) const = 0;
};

// A sequence of segments, each over [start, end): hold a pose, move linearly between two positions
// (the paper's scenario 1), or run laps of a circle (scenario 2). Orientation and desired force are
// constant per segment. Past the last segment its end value holds.
class PiecewiseTrajectory : public ReferenceTrajectory {
 public:
  enum class Kind { Hold, Line, Circle };
  struct Segment {
    Kind kind = Kind::Hold;
    double start = 0.0, end = 0.0;                       // [s]
    Eigen::Vector3d from = Eigen::Vector3d::Zero();      // Hold: the position; Line: the start
    Eigen::Vector3d to = Eigen::Vector3d::Zero();        // Line: the end
    Eigen::Vector3d center = Eigen::Vector3d::Zero();    // Circle
    Eigen::Vector3d axis_u = Eigen::Vector3d::UnitY();   // Circle: p = c + r (cos φ u + sin φ w)
    Eigen::Vector3d axis_w = Eigen::Vector3d::UnitZ();
    double radius = 0.0;                                 // [m]
    double phase = 0.0;                                  // φ at start [rad]
    double laps = 1.0;                                   // turns between start and end
    Eigen::Matrix3d orientation = Eigen::Matrix3d::Identity();
    Eigen::Vector3d contact_force = Eigen::Vector3d::Zero();
  };

  // Throws std::invalid_argument on segments that overlap, run backwards, or hold non-finite values.
  explicit PiecewiseTrajectory(std::vector<Segment> segments);

  Reference at(double t) const override;

  const std::vector<Segment>& segments() const { return segments_; }

 private:
  std::vector<Segment> segments_;
};

}  // namespace cfmpc

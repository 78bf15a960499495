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
  explicit PiecewiseTrajectory(std::vector<Segment> segments) : segments_(std::move(segments)) {
    if (segments_.empty()) throw std::invalid_argument("trajectory: no segment");
    for (size_t i = 0; i < segments_.size(); ++i) {
      const Segment& s = segments_[i];
      const std::string where = "trajectory segment " + std::to_string(i);
      if (!(s.end >= s.start) || !std::isfinite(s.start) || !std::isfinite(s.end))
        throw std::invalid_argument(where + ": needs finite start ≤ end, got [" + std::to_string(s.start) + ", " +
                                    std::to_string(s.end) + "]");
      if (i > 0 && s.start < segments_[i - 1].end - 1e-12)
        throw std::invalid_argument(where + ": starts at " + std::to_string(s.start) + " before the previous one ends at " +
                                    std::to_string(segments_[i - 1].end));
      if (!s.from.allFinite() || !s.to.allFinite() || !s.center.allFinite() || !s.contact_force.allFinite() ||
          !std::isfinite(s.radius) || !std::isfinite(s.laps) || !std::isfinite(s.phase))
        throw std::invalid_argument(where + ": non-finite value");
      if (!isRotation(s.orientation))
        throw std::invalid_argument(where + ": orientation is not a rotation matrix");
    }
  }

  Reference at(double t) const override {
    const Segment* s = &segments_.front();
    for (const Segment& candidate : segments_)
      if (t >= candidate.start) s = &candidate;
    Reference r;
    r.orientation = s->orientation;
    r.contact_force = s->contact_force;
    const double duration = s->end - s->start;
    const double tau = duration > 0.0 ? std::clamp((t - s->start) / duration, 0.0, 1.0) : 1.0;
    switch (s->kind) {
      case Kind::Hold: r.position = s->from; break;
      case Kind::Line: r.position = s->from + tau * (s->to - s->from); break;
      case Kind::Circle: {
        const double phi = s->phase + 2.0 * M_PI * s->laps * tau;
        r.position = s->center + s->radius * (std::cos(phi) * s->axis_u + std::sin(phi) * s->axis_w);
        break;
      }
    }
    return r;
  }

  const std::vector<Segment>& segments() const { return segments_; }

 private:
  std::vector<Segment> segments_;
};

}  // namespace cfmpc

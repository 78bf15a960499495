#pragma once
// A human hand (or forearm) pressing on one link (paper §IV-C, Fig. 9d): a compliant sphere whose
// centre follows a scripted path. Its force comes from how deep the link is in it, λ = max(0,
// k δ + d δ̇) like any obstacle, so it depends on how the arm yields: a hand script, unlike a force
// script, is something a controller can keep "below 15 N" by moving away.
//
// The path is time-stamped waypoints; between them the centre moves on straight segments, either
// at constant speed (Linear) or with a smoothstep timing 3s² − 2s³ (Smooth: the hand starts and
// stops at each waypoint with zero velocity, so the force has no kinks from the script). Before the
// first waypoint and after the last the hand holds still. It touches only its own link: the
// operator presses one link, and one contact per link is what the feedback can carry.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "cfmpc/model/model.hpp"
#include "cfmpc/spatial/transform.hpp"
#include "cfmpc/sim/contact_material.hpp"

namespace cfmpc {

struct HandWaypoint {
  double time = 0.0;                                   // [s]
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // centre of the hand, world [m]
};

enum class HandInterpolation { Linear, Smooth };

class HumanHand {
 public:
  // Throws std::invalid_argument naming the bad value (link outside 1..n, non-positive radius, an
  // empty path, waypoint times not increasing, a bad material).
  HumanHand(const Model& model, int link, double radius, const ContactMaterial& material, std::vector<HandWaypoint> path,
            HandInterpolation interpolation = HandInterpolation::Smooth)
      : link_(link), radius_(radius), material_(material), path_(std::move(path)), interpolation_(interpolation) {
    const std::string where = "human hand";
    if (link < 1 || link > model.nq())
      throw std::invalid_argument(where + ": link = " + std::to_string(link) + ", expected 1.." + std::to_string(model.nq()));
    if (!(std::isfinite(radius) && radius > 0.0))
      throw std::invalid_argument(where + ": radius = " + std::to_string(radius) + ", expected finite and > 0 m");
    material_.validate(where);
    if (path_.empty()) throw std::invalid_argument(where + ": path has no waypoint, expected at least one");
    for (size_t i = 0; i < path_.size(); ++i) {
      if (!std::isfinite(path_[i].time) || !path_[i].position.allFinite())
        throw std::invalid_argument(where + ": waypoint " + std::to_string(i) + " is not finite");
      if (i > 0 && !(path_[i].time > path_[i - 1].time))
        throw std::invalid_argument(where + ": waypoint " + std::to_string(i) + " time = " + std::to_string(path_[i].time) +
                                    ", expected > the previous waypoint's " + std::to_string(path_[i - 1].time) + " s");
    }
  }

  // A hand that reaches for the link where it is, not where a script guessed it would be: the path's
  // positions become offsets, in the link's frame, from `point_in_link`, and that frame is frozen in
  // the world where the link is at `anchor_time` (Simulator calls anchor(); NaN: the first
  // waypoint's time). Until then the hand is away and touches nothing.
  void setRelativeToLink(const Eigen::Vector3d& point_in_link,
                         double anchor_time = std::numeric_limits<double>::quiet_NaN()) {
    if (!point_in_link.allFinite()) throw std::invalid_argument("human hand: anchor point on the link is not finite");
    if (std::isinf(anchor_time)) throw std::invalid_argument("human hand: anchor time is infinite");
    relative_ = true;
    anchored_ = false;
    point_in_link_ = point_in_link;
    anchor_time_ = std::isnan(anchor_time) ? path_.front().time : anchor_time;
  }
  bool relativeToLink() const { return relative_; }
  // True once the path is placed in the world (always for a world-fixed path).
  bool placed() const { return !relative_ || anchored_; }
  bool needsAnchor(double time) const { return relative_ && !anchored_ && time >= anchor_time_; }
  void anchor(const Transform& link_placement) {
    anchor_rotation_ = link_placement.rotation;
    anchor_point_ = link_placement.act(point_in_link_);
    anchored_ = true;
  }
  void clearAnchor() { anchored_ = false; }  // a reset simulator places the path again

  int link() const { return link_; }
  double radius() const { return radius_; }
  const ContactMaterial& material() const { return material_; }
  const std::vector<HandWaypoint>& path() const { return path_; }

  // Meaningful once placed().
  Eigen::Vector3d position(double time) const {
    double s, unused;
    const size_t i = segment(time, s, unused);
    const Eigen::Vector3d p = i + 1 >= path_.size() ? path_[i].position
                                                    : Eigen::Vector3d(path_[i].position + s * (path_[i + 1].position - path_[i].position));
    return relative_ ? Eigen::Vector3d(anchor_point_ + anchor_rotation_ * p) : p;
  }

  Eigen::Vector3d velocity(double time) const {
    double s, ds_dt;
    const size_t i = segment(time, s, ds_dt);
    if (i + 1 >= path_.size()) return Eigen::Vector3d::Zero();
    const Eigen::Vector3d v = ds_dt * (path_[i + 1].position - path_[i].position);
    return relative_ ? Eigen::Vector3d(anchor_rotation_ * v) : v;
  }

 private:
  // The segment [i, i+1] holding `time`, the timing s ∈ [0, 1] along it and ds/dt. i is the last
  // waypoint (and ds/dt = 0) outside the path's time span.
  size_t segment(double time, double& s, double& ds_dt) const {
    s = 0.0;
    ds_dt = 0.0;
    if (time <= path_.front().time) return 0;
    if (time >= path_.back().time) return path_.size() - 1;
    const auto after = std::upper_bound(path_.begin(), path_.end(), time,
                                        [](double t, const HandWaypoint& w) { return t < w.time; });
    const size_t i = static_cast<size_t>(after - path_.begin()) - 1;
    const double duration = path_[i + 1].time - path_[i].time;
    const double u = (time - path_[i].time) / duration;
    if (interpolation_ == HandInterpolation::Linear) {
      s = u;
      ds_dt = 1.0 / duration;
    } else {
      s = u * u * (3.0 - 2.0 * u);
      ds_dt = 6.0 * u * (1.0 - u) / duration;
    }
    return i;
  }

  int link_;
  double radius_;  // [m]
  ContactMaterial material_;
  std::vector<HandWaypoint> path_;
  HandInterpolation interpolation_;
  bool relative_ = false, anchored_ = false;
  double anchor_time_ = 0.0;
  Eigen::Vector3d point_in_link_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d anchor_point_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d anchor_rotation_ = Eigen::Matrix3d::Identity();
};

}  // namespace cfmpc

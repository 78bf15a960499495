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
#include <limits>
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
            HandInterpolation interpolation = HandInterpolation::Smooth);

  // A hand that reaches for the link where it is, not where a script guessed it would be: the path's
  // positions become offsets, in the link's frame, from `point_in_link`, and that frame is frozen in
  // the world where the link is at `anchor_time` (Simulator calls anchor(); NaN: the first
  // waypoint's time). Until then the hand is away and touches nothing.
  void setRelativeToLink(const Eigen::Vector3d& point_in_link,
                         double anchor_time = std::numeric_limits<double>::quiet_NaN());
  // True once the path is placed in the world (always for a world-fixed path).
  bool placed() const { return !relative_ || anchored_; }
  bool needsAnchor(double time) const { return relative_ && !anchored_ && time >= anchor_time_; }
  void anchor(const Transform& link_placement);
  void clearAnchor() { anchored_ = false; }  // a reset simulator places the path again

  int link() const { return link_; }
  double radius() const { return radius_; }
  const ContactMaterial& material() const { return material_; }
  const std::vector<HandWaypoint>& path() const { return path_; }

  // Meaningful once placed().
  Eigen::Vector3d position(double time) const;
  Eigen::Vector3d velocity(double time) const;

 private:
  // The segment [i, i+1] holding `time`, the timing s ∈ [0, 1] along it and ds/dt. i is the last
  // waypoint (and ds/dt = 0) outside the path's time span.
  size_t segment(double time, double& s, double& ds_dt) const;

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

#pragma once
// The contact the world really makes on one link, as a plant knows it: the ground truth that the
// feedback channel measures, the metrics score and the logs record. Never shown to the controller
// as such: the controller sees ContactFeedback (contact_feedback.hpp).
//
// One per link, as MCP-EP reports them (paper §II-B): when several sources press one link their
// forces are summed and applied at the deepest source's point, whose depth, rate, normal and
// identity are reported.

#include <Eigen/Core>

namespace cfmpc {

struct TrueContact {
  int link = 0;                                             // 1..n
  Eigen::Vector3d point = Eigen::Vector3d::Zero();          // world, on the link's surface [m]
  Eigen::Vector3d point_in_link = Eigen::Vector3d::Zero();  // the same point, link frame [m]
  Eigen::Vector3d force = Eigen::Vector3d::Zero();          // λ on the robot, world [N]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();        // unit, the deepest source's outward normal
  double depth = 0.0;                                       // δ of the deepest source [m]
  double depth_rate = 0.0;                                  // δ̇ of the deepest source [m/s]
  int source = 0;            // deepest source: obstacle index ≥ 0, or −1 − h for hand h
  int pressing_sources = 0;  // how many sources press the link
};

}  // namespace cfmpc

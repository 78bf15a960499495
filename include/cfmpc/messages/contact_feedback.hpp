#pragma once
// Contact feedback (paper §II-B): what a contact estimator such as MCP-EP delivers for each link in
// contact: a point r̃ on the link and the force λ̃ the environment applies there, both in the world
// frame. At most one contact per link.
//
// A plain message: the simulator produces it, the controller consumes it (after
// ocp/contact_feedback_check.hpp), and neither needs the other to speak it.

#include <Eigen/Core>

namespace cfmpc {

struct ContactFeedback {
  int link = 0;                                     // 1..n, the link touched
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // r̃, world frame
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // λ̃, world frame, applied to the robot
};

}  // namespace cfmpc

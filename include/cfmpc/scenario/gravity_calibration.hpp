#pragma once
// A load-data determination, as an industrial arm runs one before a task with a new tool: the arm
// is taken to a few poses and held at rest there, and at each the link-side joint torque sensors
// read the true gravity torque g_true(q), whose difference from the model's g(q) is a sample of the
// gravity error (estimation/gravity_parameter_estimator.hpp). One pose cannot tell a payload's mass
// from its first moment along the lever, nor a link's error from its neighbours': poses that turn
// the wrist and the arm can. The samples go into the offset-free MPC's prior (and the
// proprioceptive channel's), which then starts from them.
//
// The arm is moved by the robot's own joint controller, not the MPC: computed torque on the model,
//     u = g(q) + (M(q) + I_d) (q̈_ref + K_p e + K_i ∫e + K_d ė) + k_p e + k_i ∫e,   e = q_ref − q,
// along a minimum-jerk path from pose to pose. The integral takes out the unknown weight's droop, so
// that each pose is reached; the sample is the mean of q and τ_J over the first window of
// `average_time` after `settle_time` in which every joint is slower than `rest_speed`: at rest τ_J
// holds the weight alone (joint friction and damping act on the motor's side of the sensor).

#include <Eigen/Core>
#include <vector>

#include "cfmpc/estimation/gravity_parameter_estimator.hpp"
#include "cfmpc/sim/plant.hpp"

namespace cfmpc {

struct GravityCalibrationSettings {
  std::vector<Eigen::VectorXd> poses;  // nq [rad] each; empty: no calibration
  double move_time = 2.0;              // [s] from one pose to the next
  double settle_time = 1.0;            // [s] of hold before the first average
  double average_time = 0.5;           // [s] of an average
  double rest_speed = 0.02;            // [rad/s] every joint slower over an average, or it is no rest
  double maximum_hold = 10.0;          // [s] of hold without rest before it is given up
};

// Moves `plant` from its current state through settings.poses, holding each, and returns one sample
// per pose. Throws std::invalid_argument on a pose of the wrong size, not finite or beyond the
// model's limits, or bad times; std::runtime_error naming the pose if the plant fails, any link
// touches the world on the way, or the arm is not at rest within maximum_hold. Allocates: not for the
// real-time path.
std::vector<GravitySample> measureGravityCalibration(Plant& plant, const GravityCalibrationSettings& settings);

}  // namespace cfmpc

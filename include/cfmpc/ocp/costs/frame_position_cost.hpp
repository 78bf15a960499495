#pragma once
// End-effector position term of the motion cost, paper eq. (14): l = c_p ‖p_f(q) − p_des‖² for a
// frame f (default the flange), r = p_f(q) − p_des, ∂r/∂q = J_f (the frame origin's linear
// Jacobian, world axes). Weight convention c‖r‖² (see joint_velocity_cost.hpp). The Hessian is
// Gauss–Newton, 2c J_fᵀJ_f: the curvature of p_f(q) is dropped. Only the q-q block of Lxx is touched.

#include <memory>
#include <string>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/ocp/cost.hpp"
#include "cfmpc/ocp/costs/cost_checks.hpp"

namespace cfmpc {

class FramePositionCost : public Cost {
 public:
  // `frame` empty: the model's tip frame (Model::tipFrameIndex). Throws std::invalid_argument naming
  // the frame if the model has none of that name.
  FramePositionCost(const Model& model, double weight, const std::string& frame = "",
                    const Eigen::Vector3d& reference = Eigen::Vector3d::Zero());

  // p_des, world frame.
  void setReference(const Eigen::Vector3d& reference);  // throws if not finite
  const Eigen::Vector3d& reference() const { return reference_; }

  double calc(CostData& data, const NodeState& node) const override;
  void calcDiff(CostData& data, const NodeState& node, double scale, ActionData& out) const override;

 private:
  Frame frame_;
  Eigen::Vector3d reference_;
};

}  // namespace cfmpc

#pragma once
// Joint-posture penalty: l = c_q ‖q − q_ref‖², r = q − q_ref. Not in the paper's motion cost (14):
// a 7-DOF arm under a 6-D end-effector task keeps one direction of self-motion that no term of (14)
// holds, and every push along it stays. Over a soak of many presses the elbow walked to joints 2, 3
// and 7's limits (docs/notes/soak.md), where the state-limit term, not the force barrier, decided
// how far link 3 could yield. A small c_q pulls the self-motion back between presses.
// Weight convention c‖r‖² (see joint_velocity_cost.hpp); the residual is linear: the Hessian is exact.

#include <Eigen/Core>
#include <memory>
#include <string>

#include "cfmpc/ocp/cost.hpp"
#include "cfmpc/ocp/costs/cost_checks.hpp"

namespace cfmpc {

class JointPostureCost : public Cost {
 public:
  // Throws std::invalid_argument if q_ref does not have the model's nq entries or is not finite.
  JointPostureCost(const Model& model, double weight, const Eigen::VectorXd& reference);

  // q_ref [rad]; the size is checked against the model's nq (the residual size).
  void setReference(const Eigen::VectorXd& reference);
  const Eigen::VectorXd& reference() const { return reference_; }

  // ∂r/∂q = I is constant: set here, once.
  std::unique_ptr<CostData> createData(const Model& model, int nu) const override;

  double calc(CostData& data, const NodeState& node) const override;
  void calcDiff(CostData& data, const NodeState& node, double scale, ActionData& out) const override;

 private:
  Eigen::VectorXd reference_;  // q_ref
};

}  // namespace cfmpc

#pragma once
// Joint-velocity penalty of the motion cost, paper eq. (14): l = c_v ‖v‖², r = v.
// Weights in cfmpc multiply the squared norm itself (c‖r‖², not ½c‖r‖²), as in the paper, so the
// gradient is 2c Rᵀr and the Hessian 2c RᵀR. The residual is linear in v: the Hessian is exact.

#include <memory>

#include "cfmpc/ocp/cost.hpp"
#include "cfmpc/ocp/costs/cost_checks.hpp"

namespace cfmpc {

class JointVelocityCost : public Cost {
 public:
  JointVelocityCost(const Model& model, double weight) : Cost("joint_velocity", weight, model.nv()) {}

  // ∂r/∂v = I is constant: set here, once.
  std::unique_ptr<CostData> createData(const Model& model, int nu) const override;

  double calc(CostData& data, const NodeState& node) const override;
  void calcDiff(CostData& data, const NodeState& node, double scale, ActionData& out) const override;
};

}  // namespace cfmpc

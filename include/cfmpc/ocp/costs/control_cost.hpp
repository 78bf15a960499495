#pragma once
// Control penalty of the running cost, paper eq. (12): l = c_u ‖u − u₀‖², r = u − u₀, with u₀ either
// a constant vector or the gravity torque g(q) at the node (holding the arm costs nothing), less the
// known joint torque d̂ where the OCP has one (known_joint_torque.hpp): the torque that holds the arm
// whose model misses d̂.
// Weight convention c‖r‖² (see joint_velocity_cost.hpp). ∂r/∂u = I, and with u₀ = g(q)
// ∂r/∂q = −∂g/∂q; the Hessian is exact in u (2c I, and Lqu = −2c ∂g/∂qᵀ) and Gauss–Newton in q
// (2c ∂g/∂qᵀ ∂g/∂q, dropping g's curvature).
//
// The term needs a control: on a terminal node (node.u null), or with u₀ = g(q) on a node evaluated
// without g(q), it cannot be evaluated and reports NaN, which the solver rejects.

#include <limits>
#include <memory>

#include "cfmpc/ocp/cost.hpp"
#include "cfmpc/ocp/costs/cost_checks.hpp"

namespace cfmpc {

class ControlCost : public Cost {
 public:
  // u₀ constant, of the control's size.
  static ControlCost withConstantReference(double weight, const Eigen::VectorXd& reference);
  // u₀ = g(q) at the node; the control must be the full joint torque (nu = nv).
  static ControlCost withGravityReference(const Model& model, double weight);

  bool usesControl() const override { return true; }
  bool needsGravityTorque() const override { return gravity_reference_; }

  // A new constant u₀. Throws std::invalid_argument on a size mismatch, a non-finite entry, or when
  // u₀ is the gravity torque.
  void setReference(const Eigen::VectorXd& reference);
  const Eigen::VectorXd& reference() const { return reference_; }

  // ∂r/∂u = I is constant: set here, once.
  std::unique_ptr<CostData> createData(const Model& model, int nu) const override;

  double calc(CostData& data, const NodeState& node) const override;
  void calcDiff(CostData& data, const NodeState& node, double scale, ActionData& out) const override;

 private:
  ControlCost(double weight, int size, bool gravity_reference)
      : Cost(gravity_reference ? "control(u0 = g(q))" : "control", weight, size), gravity_reference_(gravity_reference) {}

  bool gravity_reference_;
  Eigen::VectorXd reference_;  // nu, u₀ when constant
};

}  // namespace cfmpc

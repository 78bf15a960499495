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
  JointPostureCost(const Model& model, double weight, const Eigen::VectorXd& reference)
      : Cost("joint_posture", weight, model.nq()) {
    setReference(reference);
  }

  // q_ref [rad]; the size is checked against the model's nq (the residual size).
  void setReference(const Eigen::VectorXd& reference) {
    detail::requireSize(name(), "reference posture q_ref", reference.size(), residualSize());
    detail::requireFinite(name(), "reference posture q_ref", reference);
    reference_ = reference;
  }
  const Eigen::VectorXd& reference() const { return reference_; }

  // ∂r/∂q = I is constant: set here, once.
  std::unique_ptr<CostData> createData(const Model& model, int nu) const override {
    detail::requireSize(name(), "model velocity dimension", model.nv(), residualSize());
    auto data = Cost::createData(model, nu);
    data->residual_dq.setIdentity();
    return data;
  }

  double calc(CostData& data, const NodeState& node) const override {
    data.residual = node.q - reference_;
    data.value = weight() * data.residual.squaredNorm();
    return data.value;
  }

  void calcDiff(CostData& data, const NodeState& node, double scale, ActionData& out) const override {
    const Eigen::Index n = node.q.size();
    const double w = 2.0 * weight() * scale;
    out.Lx.head(n) += w * data.residual;
    out.Lxx.topLeftCorner(n, n).diagonal().array() += w;
  }

 private:
  Eigen::VectorXd reference_;  // q_ref
};

}  // namespace cfmpc

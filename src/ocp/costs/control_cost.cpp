// See cfmpc/ocp/costs/control_cost.hpp.

#include "cfmpc/ocp/costs/control_cost.hpp"

#include <limits>

namespace cfmpc {

ControlCost ControlCost::withConstantReference(double weight, const Eigen::VectorXd& reference) {
  ControlCost cost(weight, static_cast<int>(reference.size()), false);
  cost.setReference(reference);
  return cost;
}

ControlCost ControlCost::withGravityReference(const Model& model, double weight) {
  ControlCost cost(weight, model.nv(), true);
  cost.reference_.setZero(model.nv());
  return cost;
}

void ControlCost::setReference(const Eigen::VectorXd& reference) {
  if (gravity_reference_) detail::throwCostArgument(name(), "u₀ is the gravity torque g(q); it has no constant reference to set");
  detail::requireSize(name(), "reference control", reference.size(), residualSize());
  detail::requireFinite(name(), "reference control", reference);
  reference_ = reference;
}

std::unique_ptr<CostData> ControlCost::createData(const Model& model, int nu) const {
  detail::requireSize(name(), "control dimension", nu, residualSize());
  if (gravity_reference_) detail::requireSize(name(), "model velocity dimension (u₀ = g(q))", model.nv(), residualSize());
  auto data = Cost::createData(model, nu);
  data->residual_du.setIdentity();
  return data;
}

double ControlCost::calc(CostData& data, const NodeState& node) const {
  if (node.u == nullptr || (gravity_reference_ && node.gravity_torque == nullptr)) {
    data.residual.setConstant(std::numeric_limits<double>::quiet_NaN());
  } else if (gravity_reference_) {
    data.residual = *node.u - *node.gravity_torque;
    if (node.known_torque != nullptr) data.residual += *node.known_torque;  // u₀ = g(q) − d̂
  } else {
    data.residual = *node.u - reference_;
  }
  data.value = weight() * data.residual.squaredNorm();
  return data.value;
}

namespace {

// With u₀ = g(q) and n = 7 (the LWR), the Gauss–Newton q terms below as plain loops: Eigen's dynamic-size
// GEMV and GEMM spend more on dispatch and packing than on the flops at this size. Each sum is taken in
// the order of the Eigen kernel it replaces (the GEMV's two accumulators, even and odd k, the GEMM's
// one), so that the scenario figures stay bit for bit; RᵀR is symmetric term by term, so the lower
// triangle gives both.
void addGravityReferenceTermsOfSeven(const CostData& data, double w, ActionData& out) {
  constexpr int n = 7;
  const Eigen::MatrixXd& R = data.residual_dq;
  const Eigen::VectorXd& r = data.residual;
  for (int i = 0; i < n; ++i) {
    double even = 0.0, odd = 0.0;
    for (int k = 0; k + 1 < n; k += 2) {
      even += R(k, i) * r(k);
      odd += R(k + 1, i) * r(k + 1);
    }
    out.Lx(i) += w * ((even + odd) + R(n - 1, i) * r(n - 1));
  }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) out.Lxu(i, j) += w * R(j, i);
  for (int j = 0; j < n; ++j)
    for (int i = j; i < n; ++i) {
      double s = 0.0;
      for (int k = 0; k < n; ++k) s += R(k, i) * R(k, j);
      out.Lxx(i, j) += w * s;
      if (i != j) out.Lxx(j, i) += w * s;
    }
}

}  // namespace

void ControlCost::calcDiff(CostData& data, const NodeState& node, double scale, ActionData& out) const {
  const double w = 2.0 * weight() * scale;
  out.Lu += w * data.residual;
  out.Luu.diagonal().array() += w;
  if (!gravity_reference_) return;
  const Eigen::Index n = node.q.size();
  if (node.gravity_torque_dq == nullptr) {
    data.residual_dq.setConstant(std::numeric_limits<double>::quiet_NaN());
  } else {
    data.residual_dq = -*node.gravity_torque_dq;
  }
  if (n == 7) {
    addGravityReferenceTermsOfSeven(data, w, out);
    return;
  }
  out.Lx.head(n).noalias() += w * data.residual_dq.transpose() * data.residual;
  out.Lxu.topRows(n) += w * data.residual_dq.transpose();
  out.Lxx.topLeftCorner(n, n).noalias() += w * data.residual_dq.transpose() * data.residual_dq;
}

}  // namespace cfmpc

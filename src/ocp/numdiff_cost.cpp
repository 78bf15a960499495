// See cfmpc/ocp/numdiff_cost.hpp.

#include "cfmpc/ocp/numdiff_cost.hpp"

namespace cfmpc {

NumDiffCostData::NumDiffCostData(const Cost& cost, const Model& model, int nu)
    : CostData(cost.residualSize(), model.nv(), nu),
      workspace(model, cost.needsGravityTorque()),
      cost_data(cost.createData(model, nu)),
      scratch(model.nq() + model.nv(), nu),
      q(model.nq()),
      v(model.nv()),
      u(nu),
      residual_dz(cost.residualSize(), 2 * model.nv() + nu),
      gradient(2 * model.nv() + nu),
      base_gradient(2 * model.nv() + nu),
      perturbed_gradient(2 * model.nv() + nu),
      gradient_dz(2 * model.nv() + nu, 2 * model.nv() + nu) {
  residual_dz.setZero();
  gradient.setZero();
  base_gradient.setZero();
  perturbed_gradient.setZero();
  gradient_dz.setZero();
}

double NumDiffCost::calc(CostData& cost_data, const NodeState& node) const {
  auto& data = static_cast<NumDiffCostData&>(cost_data);
  data.value = cost_.calc(*data.cost_data, node);
  data.residual = data.cost_data->residual;
  return data.value;
}

void NumDiffCost::calcDiff(CostData& cost_data, const NodeState& node, double scale, ActionData& out) const {
  auto& data = static_cast<NumDiffCostData&>(cost_data);
  const Eigen::Index n = node.q.size(), nu = data.u.size();
  const Eigen::Index nz = node.u != nullptr ? 2 * n + nu : 2 * n;
  const double value = data.value;
  data.residual_dz.setZero();
  data.gradient.setZero();
  for (Eigen::Index i = 0; i < nz; ++i) {
    const double h = perturb(data, node, i);
    const double perturbed_value = cost_.calc(*data.cost_data, stateAt(data, node));
    data.residual_dz.col(i) = (data.cost_data->residual - data.residual) / h;
    data.gradient(i) = (perturbed_value - value) / h;
  }
  calc(data, node);  // leave the cost's data at the node, as after an analytic calcDiff
  data.residual_dq = data.residual_dz.leftCols(n);
  data.residual_dv = data.residual_dz.middleCols(n, n);
  if (node.u != nullptr) data.residual_du = data.residual_dz.rightCols(nu);

  const double w = 2.0 * cost_.weight() * scale;
  out.Lx += scale * data.gradient.head(2 * n);
  out.Lxx.noalias() += w * data.residual_dz.leftCols(2 * n).transpose() * data.residual_dz.leftCols(2 * n);
  if (node.u == nullptr) return;
  out.Lu += scale * data.gradient.tail(nu);
  out.Lxu.noalias() += w * data.residual_dz.leftCols(2 * n).transpose() * data.residual_dz.rightCols(nu);
  out.Luu.noalias() += w * data.residual_dz.rightCols(nu).transpose() * data.residual_dz.rightCols(nu);
}

void NumDiffCost::differentiateGradient(NumDiffCostData& data, const NodeState& node) const {
  const Eigen::Index n = node.q.size();
  const Eigen::Index nz = node.u != nullptr ? 2 * n + data.u.size() : 2 * n;
  analyticGradient(data, node, data.base_gradient);
  data.gradient_dz.setZero();
  for (Eigen::Index i = 0; i < nz; ++i) {
    const double h = perturb(data, node, i);
    const NodeState perturbed = stateAt(data, node, true);
    analyticGradient(data, perturbed, data.perturbed_gradient);
    data.gradient_dz.col(i).head(nz) = (data.perturbed_gradient - data.base_gradient).head(nz) / h;
  }
  calc(data, node);
}

double NumDiffCost::perturb(NumDiffCostData& data, const NodeState& node, Eigen::Index i) {
  const Eigen::Index n = node.q.size();
  data.q = node.q;
  data.v = node.v;
  if (node.u != nullptr) data.u = *node.u;
  double& z = i < n ? data.q(i) : i < 2 * n ? data.v(i - n) : data.u(i - 2 * n);
  const double h = step(z);
  const double before = z;
  z += h;
  return z - before;  // the step actually taken, after rounding
}

NodeState NumDiffCost::stateAt(NumDiffCostData& data, const NodeState& node, bool derivatives) const {
  data.workspace.evaluate(model_, contacts_, data.q, derivatives);
  return data.workspace.state(model_, data.q, data.v, node.u != nullptr ? &data.u : nullptr, node.known_torque);
}

void NumDiffCost::analyticGradient(NumDiffCostData& data, const NodeState& node, Eigen::VectorXd& gradient) const {
  const Eigen::Index n = node.q.size();
  data.scratch.Lx.setZero();
  data.scratch.Lu.setZero();
  data.scratch.Lxx.setZero();
  data.scratch.Lxu.setZero();
  data.scratch.Luu.setZero();
  cost_.calc(*data.cost_data, node);
  cost_.calcDiff(*data.cost_data, node, 1.0, data.scratch);
  gradient.head(2 * n) = data.scratch.Lx;
  gradient.tail(data.u.size()) = data.scratch.Lu;
}

}  // namespace cfmpc

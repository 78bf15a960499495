// See cfmpc/ocp/costs/joint_velocity_cost.hpp.

#include "cfmpc/ocp/costs/joint_velocity_cost.hpp"

namespace cfmpc {

std::unique_ptr<CostData> JointVelocityCost::createData(const Model& model, int nu) const {
  detail::requireSize(name(), "model velocity dimension", model.nv(), residualSize());
  auto data = Cost::createData(model, nu);
  data->residual_dv.setIdentity();
  return data;
}

double JointVelocityCost::calc(CostData& data, const NodeState& node) const {
  data.residual = node.v;
  data.value = weight() * data.residual.squaredNorm();
  return data.value;
}

void JointVelocityCost::calcDiff(CostData& data, const NodeState& node, double scale, ActionData& out) const {
  const Eigen::Index n = node.v.size();
  const double w = 2.0 * weight() * scale;
  out.Lx.segment(n, n) += w * data.residual;
  out.Lxx.bottomRightCorner(n, n).diagonal().array() += w;
}

}  // namespace cfmpc

// See cfmpc/ocp/costs/joint_posture_cost.hpp.

#include "cfmpc/ocp/costs/joint_posture_cost.hpp"

namespace cfmpc {

JointPostureCost::JointPostureCost(const Model& model, double weight, const Eigen::VectorXd& reference)
    : Cost("joint_posture", weight, model.nq()) {
  setReference(reference);
}

void JointPostureCost::setReference(const Eigen::VectorXd& reference) {
  detail::requireSize(name(), "reference posture q_ref", reference.size(), residualSize());
  detail::requireFinite(name(), "reference posture q_ref", reference);
  reference_ = reference;
}

std::unique_ptr<CostData> JointPostureCost::createData(const Model& model, int nu) const {
  detail::requireSize(name(), "model velocity dimension", model.nv(), residualSize());
  auto data = Cost::createData(model, nu);
  data->residual_dq.setIdentity();
  return data;
}

double JointPostureCost::calc(CostData& data, const NodeState& node) const {
  data.residual = node.q - reference_;
  data.value = weight() * data.residual.squaredNorm();
  return data.value;
}

void JointPostureCost::calcDiff(CostData& data, const NodeState& node, double scale, ActionData& out) const {
  const Eigen::Index n = node.q.size();
  const double w = 2.0 * weight() * scale;
  out.Lx.head(n) += w * data.residual;
  out.Lxx.topLeftCorner(n, n).diagonal().array() += w;
}

}  // namespace cfmpc

// See cfmpc/ocp/costs/frame_position_cost.hpp.

#include "cfmpc/ocp/costs/frame_position_cost.hpp"

namespace cfmpc {

FramePositionCost::FramePositionCost(const Model& model, double weight, const std::string& frame,
                                     const Eigen::Vector3d& reference)
    : Cost("frame_position(" + detail::endEffectorFrame(model, frame) + ")", weight, 3), frame_(model.frame(detail::costFrameIndex(name(), model, detail::endEffectorFrame(model, frame)))) {
  setReference(reference);
}

void FramePositionCost::setReference(const Eigen::Vector3d& reference) {
  detail::requireFinite(name(), "reference position", reference);
  reference_ = reference;
}

double FramePositionCost::calc(CostData& data, const NodeState& node) const {
  data.residual = pointPosition(node.kinematics, frame_.link, frame_.placement.translation) - reference_;
  data.value = weight() * data.residual.squaredNorm();
  return data.value;
}

void FramePositionCost::calcDiff(CostData& data, const NodeState& node, double scale, ActionData& out) const {
  const Eigen::Index n = node.q.size();
  const double w = 2.0 * weight() * scale;
  pointJacobian(node.kinematics, frame_.link, frame_.placement.translation, data.residual_dq);
  out.Lx.head(n).noalias() += w * data.residual_dq.transpose() * data.residual;
  out.Lxx.topLeftCorner(n, n).noalias() += w * data.residual_dq.transpose() * data.residual_dq;
}

}  // namespace cfmpc

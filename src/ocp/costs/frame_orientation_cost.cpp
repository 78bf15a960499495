// See cfmpc/ocp/costs/frame_orientation_cost.hpp.

#include "cfmpc/ocp/costs/frame_orientation_cost.hpp"

namespace cfmpc {

FrameOrientationCost::FrameOrientationCost(const Model& model, double weight, const std::string& frame,
                                           const Eigen::Matrix3d& reference)
    : Cost("frame_orientation(" + detail::endEffectorFrame(model, frame) + ")", weight, 3), frame_index_(detail::costFrameIndex(name(), model, detail::endEffectorFrame(model, frame))) {
  setReference(reference);
}

void FrameOrientationCost::setReference(const Eigen::Matrix3d& reference) {
  detail::requireFinite(name(), "reference rotation", reference);
  if (!isRotation(reference)) {
    const double defect = (reference.transpose() * reference - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    detail::throwCostArgument(name(), "reference is not a rotation: |RᵀR − I| = " + detail::formatNumber(defect) +
                                          ", det R = " + detail::formatNumber(reference.determinant()));
  }
  reference_ = reference;
}

double FrameOrientationCost::calc(CostData& data, const NodeState& node) const {
  const Eigen::Matrix3d frame_rotation = framePlacement(node.model, node.kinematics, frame_index_).rotation;
  data.residual = so3::log(frame_rotation.transpose() * reference_);
  data.value = weight() * data.residual.squaredNorm();
  return data.value;
}

void FrameOrientationCost::calcDiff(CostData& cost_data, const NodeState& node, double scale, ActionData& out) const {
  auto& data = static_cast<FrameOrientationCostData&>(cost_data);
  const Eigen::Index n = node.q.size();
  const double w = 2.0 * weight() * scale;
  frameJacobian(node.model, node.kinematics, frame_index_, data.frame_jacobian);
  const Eigen::Vector3d r = data.residual;
  const Eigen::Matrix3d dr_dtheta = -so3::inverseRightJacobian(r) * reference_.transpose();
  data.residual_dq.noalias() = dr_dtheta * data.frame_jacobian.bottomRows<3>();
  out.Lx.head(n).noalias() += w * data.residual_dq.transpose() * data.residual;
  out.Lxx.topLeftCorner(n, n).noalias() += w * data.residual_dq.transpose() * data.residual_dq;
}

}  // namespace cfmpc

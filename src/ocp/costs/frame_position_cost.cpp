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

namespace {

// With n = 7 (the LWR) the Gauss–Newton terms w Jᵀr and w JᵀJ as plain loops over the 3 x 7 J: Eigen's
// dynamic-size matrix-vector call and lazy product spend more on dispatch than on the flops. Each sum is
// taken as the Eigen kernel it replaces takes it, so that the scenario figures stay bit for bit: Jᵀr in
// the row-major GEMV's two lanes started from zero, added, then the third term; JᵀJ as the lazy
// product's coefficient (a packet of the first two products, summed, then the third). JᵀJ is symmetric
// term by term, so the lower triangle gives both (each entry of L_xx still receives its own addition).
void addGaussNewtonTermsOfSeven(const Eigen::MatrixXd& J, const Eigen::VectorXd& r, double w, ActionData& out) {
  constexpr int n = 7;
  const double* jacobian = J.data();  // column i of J at jacobian + 3 i
  const double r0 = r(0), r1 = r(1), r2 = r(2);
  double* Lx = out.Lx.data();
  for (int i = 0; i < n; ++i) {
    const double* Ji = jacobian + 3 * i;
    Lx[i] += w * (((0.0 + Ji[0] * r0) + (0.0 + Ji[1] * r1)) + Ji[2] * r2);
  }
  double* Lxx = out.Lxx.data();
  const Eigen::Index ld = out.Lxx.rows();
  for (int j = 0; j < n; ++j) {
    const double* Jj = jacobian + 3 * j;
    for (int i = j; i < n; ++i) {
      const double* Ji = jacobian + 3 * i;
      const double s = w * ((Ji[0] * Jj[0] + Ji[1] * Jj[1]) + Ji[2] * Jj[2]);
      Lxx[i + j * ld] += s;
      if (i != j) Lxx[j + i * ld] += s;
    }
  }
}

}  // namespace

void FramePositionCost::calcDiff(CostData& data, const NodeState& node, double scale, ActionData& out) const {
  const Eigen::Index n = node.q.size();
  const double w = 2.0 * weight() * scale;
  pointJacobian(node.kinematics, frame_.link, frame_.placement.translation, data.residual_dq);
  if (n == 7) {
    addGaussNewtonTermsOfSeven(data.residual_dq, data.residual, w, out);
    return;
  }
  out.Lx.head(n).noalias() += w * data.residual_dq.transpose() * data.residual;
  out.Lxx.topLeftCorner(n, n).noalias() += w * data.residual_dq.transpose() * data.residual_dq;
}

}  // namespace cfmpc

// See cfmpc/ocp/costs/state_limit_cost.hpp.

#include "cfmpc/ocp/costs/state_limit_cost.hpp"

#include <cmath>

namespace cfmpc {

StateLimitCost::StateLimitCost(const Model& model, double weight, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper)
    : Cost("state_limits", weight, model.nq() + model.nv()), model_name_(model.name()) {
  joint_names_.reserve(static_cast<size_t>(model.nv()));
  for (int k = 1; k <= model.nq(); ++k) joint_names_.push_back(model.joint(k).name);
  setLimits(lower, upper);
}

StateLimitCost StateLimitCost::fromModelLimits(const Model& model, double weight, double position_margin,
                                               double velocity_margin) {
  const std::string name = "state_limits";
  if (!(position_margin >= 0.0) || !std::isfinite(position_margin))
    detail::throwCostArgument(name, "position margin must be finite and ≥ 0, got " + detail::formatNumber(position_margin));
  if (!(velocity_margin >= 0.0 && velocity_margin < 1.0))
    detail::throwCostArgument(name, "velocity margin must be a fraction in [0, 1), got " + detail::formatNumber(velocity_margin));
  const Eigen::Index nq = model.nq(), nv = model.nv();
  Eigen::VectorXd lower(nq + nv), upper(nq + nv);
  lower.head(nq) = model.positionLower().array() + position_margin;
  upper.head(nq) = model.positionUpper().array() - position_margin;
  upper.tail(nv) = (1.0 - velocity_margin) * model.velocityLimit();
  lower.tail(nv) = -upper.tail(nv);
  return StateLimitCost(model, weight, lower, upper);
}

void StateLimitCost::setLimits(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  detail::requireSize(name(), "lower state limits (q, v)", lower.size(), residualSize());
  detail::requireSize(name(), "upper state limits (q, v)", upper.size(), residualSize());
  const Eigen::Index n = residualSize() / 2;
  for (Eigen::Index i = 0; i < residualSize(); ++i)
    if (std::isnan(lower(i)) || std::isnan(upper(i)) || lower(i) > upper(i))
      detail::throwCostArgument(name(), std::string(i < n ? "position" : "velocity") + " limits of joint '" +
                                            joint_names_[static_cast<size_t>(i % n)] + "' (model '" + model_name_ +
                                            "') are empty or NaN: [" + detail::formatNumber(lower(i)) + ", " +
                                            detail::formatNumber(upper(i)) + "]");
  lower_ = lower;
  upper_ = upper;
}

double StateLimitCost::calc(CostData& data, const NodeState& node) const {
  const Eigen::Index n = node.q.size();
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    const double x = i < n ? node.q(i) : node.v(i - n);
    // Written so that a NaN state gives a NaN residual rather than "inside".
    data.residual(i) = (x >= lower_(i) && x <= upper_(i)) ? 0.0 : x > upper_(i) ? x - upper_(i) : x - lower_(i);
  }
  data.value = weight() * data.residual.squaredNorm();
  return data.value;
}

void StateLimitCost::calcDiff(CostData& data, const NodeState& node, double scale, ActionData& out) const {
  const Eigen::Index n = node.q.size();
  const double w = 2.0 * weight() * scale;
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    const double active = data.residual(i) != 0.0 ? 1.0 : 0.0;
    if (i < n)
      data.residual_dq(i, i) = active;
    else
      data.residual_dv(i, i - n) = active;
    out.Lx(i) += w * data.residual(i);
    out.Lxx(i, i) += w * active;
  }
}

}  // namespace cfmpc

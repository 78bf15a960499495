#pragma once
// Penalty for the state constraints x ∈ 𝒳 of paper eq. (10e), which Box-FDDP cannot impose as hard
// constraints (§III-B): a steep quadratic outside [x_min, x_max], over x = (q, v):
//   l = c Σᵢ max(0, xᵢ − x_max,ᵢ)² + max(0, x_min,ᵢ − xᵢ)²,
//   rᵢ = xᵢ − x_max,ᵢ above, xᵢ − x_min,ᵢ below, 0 inside.
// Weight convention c‖r‖² (see joint_velocity_cost.hpp). The residual is piecewise linear, so the
// Hessian 2c diag(active) is exact on each piece; ±∞ bounds (continuous joints) never activate.

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "cfmpc/ocp/cost.hpp"
#include "cfmpc/ocp/costs/cost_checks.hpp"

namespace cfmpc {

class StateLimitCost : public Cost {
 public:
  // Bounds of size 2n over (q, v), ±∞ allowed. Throws std::invalid_argument on a size mismatch, a
  // NaN, or a lower bound above its upper bound.
  StateLimitCost(const Model& model, double weight, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper)
      : Cost("state_limits", weight, model.nq() + model.nv()), model_name_(model.name()) {
    joint_names_.reserve(static_cast<size_t>(model.nv()));
    for (int k = 1; k <= model.nq(); ++k) joint_names_.push_back(model.joint(k).name);
    setLimits(lower, upper);
  }

  // From the model: q within its position limits shrunk by position_margin [rad or m] at each end,
  // v within ±(1 − velocity_margin) × its velocity limits (velocity_margin a fraction in [0, 1)).
  // Infinite limits stay infinite. Throws std::invalid_argument on a bad margin or a joint whose
  // range the margin empties.
  static StateLimitCost fromModelLimits(const Model& model, double weight, double position_margin,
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

  void setLimits(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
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
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }

  double calc(CostData& data, const NodeState& node) const override {
    const Eigen::Index n = node.q.size();
    for (Eigen::Index i = 0; i < 2 * n; ++i) {
      const double x = i < n ? node.q(i) : node.v(i - n);
      // Written so that a NaN state gives a NaN residual rather than "inside".
      data.residual(i) = (x >= lower_(i) && x <= upper_(i)) ? 0.0 : x > upper_(i) ? x - upper_(i) : x - lower_(i);
    }
    data.value = weight() * data.residual.squaredNorm();
    return data.value;
  }

  void calcDiff(CostData& data, const NodeState& node, double scale, ActionData& out) const override {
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

 private:
  std::string model_name_;
  std::vector<std::string> joint_names_;  // n, for messages
  Eigen::VectorXd lower_, upper_;         // 2n, (q, v)
};

}  // namespace cfmpc

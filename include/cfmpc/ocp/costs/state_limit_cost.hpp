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
  StateLimitCost(const Model& model, double weight, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);

  // From the model: q within its position limits shrunk by position_margin [rad or m] at each end,
  // v within ±(1 − velocity_margin) × its velocity limits (velocity_margin a fraction in [0, 1)).
  // Infinite limits stay infinite. Throws std::invalid_argument on a bad margin or a joint whose
  // range the margin empties.
  static StateLimitCost fromModelLimits(const Model& model, double weight, double position_margin,
                                        double velocity_margin);

  // Throws like the constructor.
  void setLimits(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }

  double calc(CostData& data, const NodeState& node) const override;
  void calcDiff(CostData& data, const NodeState& node, double scale, ActionData& out) const override;

 private:
  std::string model_name_;
  std::vector<std::string> joint_names_;  // n, for messages
  Eigen::VectorXd lower_, upper_;         // 2n, (q, v)
};

}  // namespace cfmpc

#pragma once
// Contact-force barrier, paper eq. (16): for the node's active contacts i whose link γᵢ ∈ γ_set,
// a quadratic penalty on ‖λᵢ‖ once it exceeds b λ_max (0 < b < 1). Two forms:
//   Paper:                      l = c (‖λᵢ‖ − λ_max)²    if ‖λᵢ‖ > b λ_max, else 0;
//   ContinuouslyDifferentiable: l = c (‖λᵢ‖ − b λ_max)²  if ‖λᵢ‖ > b λ_max, else 0.
// The paper's form, kept exactly as published, jumps from 0 to c ((1 − b) λ_max)² at b λ_max, and
// inside (b λ_max, λ_max) its gradient pulls ‖λ‖ up, towards λ_max; only above λ_max does it push
// the force down. The C¹ form starts at zero with zero slope and pushes down everywhere it acts.
// Both are exactly zero, with zero derivatives, at and below b λ_max.
//
// Residual: one slot per moving link (row k−1 for link k), rᵢ = ‖λᵢ‖ − threshold where the barrier
// acts, 0 elsewhere. ∂rᵢ/∂q = (λᵢ/‖λᵢ‖)ᵀ ∂λᵢ/∂q; ‖λᵢ‖ > b λ_max > 0 wherever that is used, so the
// division is safe. Weight convention c‖r‖² (see joint_velocity_cost.hpp); Gauss–Newton Hessian
// 2c Σ (∂rᵢ/∂q)ᵀ(∂rᵢ/∂q), dropping the curvature of the norm and of r_c(q).

#include <cmath>
#include <memory>
#include <vector>

#include "cfmpc/ocp/cost.hpp"
#include "cfmpc/ocp/costs/cost_checks.hpp"
#include "cfmpc/ocp/costs/link_set.hpp"

namespace cfmpc {

enum class ForceBarrierForm {
  Paper,                       // c (‖λ‖ − λ_max)², eq. (16) as published
  ContinuouslyDifferentiable,  // c (‖λ‖ − b λ_max)²
};

class ContactForceBarrierCost : public Cost {
 public:
  // Throws std::invalid_argument on a link outside 1..n, λ_max ≤ 0 or not finite, b outside (0, 1).
  ContactForceBarrierCost(const Model& model, double weight, const std::vector<int>& links, double maximum_force,
                          double smoothing_scale, ForceBarrierForm form);

  void setLinks(const std::vector<int>& links) { links_.assign(links, name()); }
  // λ_max [N] and b; throws like the constructor.
  void setMaximumForce(double maximum_force, double smoothing_scale);
  const LinkSet& links() const { return links_; }
  double maximumForce() const { return maximum_force_; }
  double smoothingScale() const { return smoothing_scale_; }
  ForceBarrierForm form() const { return form_; }
  // Where the barrier starts acting, b λ_max, and what ‖λ‖ is compared with once it acts.
  double activationForce() const { return smoothing_scale_ * maximum_force_; }
  double threshold() const { return form_ == ForceBarrierForm::Paper ? maximum_force_ : activationForce(); }

  double calc(CostData& data, const NodeState& node) const override;
  void calcDiff(CostData& data, const NodeState& node, double scale, ActionData& out) const override;

 private:
  LinkSet links_;
  ForceBarrierForm form_;
  double maximum_force_ = 0.0;    // λ_max
  double smoothing_scale_ = 0.0;  // b
};

}  // namespace cfmpc

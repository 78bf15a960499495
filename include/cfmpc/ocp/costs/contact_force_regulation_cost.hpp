#pragma once
// Contact-force regulation, paper eq. (15):
//   l = Σ over the node's active contacts i whose link γᵢ ∈ γ_set of c_λ ‖A_d (λᵢ − λ_des)‖²,
// with λᵢ(q) = K (r_env − r_c(q)) the spring force of eq. (5) and ∂λᵢ/∂q = −K J (eq. 11), which the
// node state carries as force_dq. A_d selects the controlled directions (diag(1, 0, 0): x only).
// The residual has one 3-slot per moving link, rows 3(k−1)..3k−1 for link k, zero where the link
// has no contact or is outside γ_set: its layout does not change with the contacts.
// Weight convention c‖r‖² (see joint_velocity_cost.hpp). Gauss–Newton Hessian
// 2c Σ (A_d ∂λᵢ/∂q)ᵀ (A_d ∂λᵢ/∂q), exact for the spring's linear λ(r_c) but dropping r_c's curvature.

#include <memory>
#include <vector>

#include "cfmpc/ocp/cost.hpp"
#include "cfmpc/ocp/costs/cost_checks.hpp"
#include "cfmpc/ocp/costs/link_set.hpp"

namespace cfmpc {

class ContactForceRegulationCost : public Cost {
 public:
  // Throws std::invalid_argument on a link outside 1..n or a non-finite A_d or λ_des.
  ContactForceRegulationCost(const Model& model, double weight, const std::vector<int>& links,
                             const Eigen::Matrix3d& selection = Eigen::Matrix3d::Identity(),
                             const Eigen::Vector3d& desired_force = Eigen::Vector3d::Zero());

  void setLinks(const std::vector<int>& links) { links_.assign(links, name()); }
  void setSelection(const Eigen::Matrix3d& selection);          // A_d; throws if not finite
  void setDesiredForce(const Eigen::Vector3d& desired_force);  // λ_des [N], world frame; throws if not finite
  const LinkSet& links() const { return links_; }
  const Eigen::Matrix3d& selection() const { return selection_; }
  const Eigen::Vector3d& desiredForce() const { return desired_force_; }

  double calc(CostData& data, const NodeState& node) const override;
  void calcDiff(CostData& data, const NodeState& node, double scale, ActionData& out) const override;

 private:
  LinkSet links_;
  Eigen::Matrix3d selection_;      // A_d
  Eigen::Vector3d desired_force_;  // λ_des
};

}  // namespace cfmpc

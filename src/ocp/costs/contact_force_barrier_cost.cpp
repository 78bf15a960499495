// See cfmpc/ocp/costs/contact_force_barrier_cost.hpp.

#include "cfmpc/ocp/costs/contact_force_barrier_cost.hpp"

#include <cmath>

namespace cfmpc {

ContactForceBarrierCost::ContactForceBarrierCost(const Model& model, double weight, const std::vector<int>& links,
                                                 double maximum_force, double smoothing_scale, ForceBarrierForm form)
    : Cost("contact_force_barrier", weight, model.nq()), links_(model, links, name()), form_(form) {
  setMaximumForce(maximum_force, smoothing_scale);
}

void ContactForceBarrierCost::setMaximumForce(double maximum_force, double smoothing_scale) {
  if (!(maximum_force > 0.0) || !std::isfinite(maximum_force))
    detail::throwCostArgument(name(), "maximum force λ_max must be finite and > 0, got " + detail::formatNumber(maximum_force));
  if (!(smoothing_scale > 0.0 && smoothing_scale < 1.0))
    detail::throwCostArgument(name(), "scale b must lie in (0, 1), got " + detail::formatNumber(smoothing_scale));
  maximum_force_ = maximum_force;
  smoothing_scale_ = smoothing_scale;
}

double ContactForceBarrierCost::calc(CostData& data, const NodeState& node) const {
  data.residual.setZero();
  for (const ContactState& contact : node.contacts) {
    const int link = contact.contact->link;
    const double norm = contact.force.norm();
    if (links_.contains(link) && norm > activationForce()) data.residual(link - 1) = norm - threshold();
  }
  data.value = weight() * data.residual.squaredNorm();
  return data.value;
}

void ContactForceBarrierCost::calcDiff(CostData& data, const NodeState& node, double scale, ActionData& out) const {
  const Eigen::Index n = node.q.size();
  const double w = 2.0 * weight() * scale;
  data.residual_dq.setZero();
  for (const ContactState& contact : node.contacts) {
    const int link = contact.contact->link;
    const double norm = contact.force.norm();
    if (!links_.contains(link) || !(norm > activationForce())) continue;
    auto R = data.residual_dq.row(link - 1);
    R.noalias() = (contact.force / norm).transpose() * contact.force_dq;
    out.Lx.head(n).noalias() += (w * data.residual(link - 1)) * R.transpose();
    out.Lxx.topLeftCorner(n, n).noalias() += w * R.transpose() * R;
  }
}

}  // namespace cfmpc

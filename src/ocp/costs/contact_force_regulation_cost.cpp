// See cfmpc/ocp/costs/contact_force_regulation_cost.hpp.

#include "cfmpc/ocp/costs/contact_force_regulation_cost.hpp"

namespace cfmpc {

ContactForceRegulationCost::ContactForceRegulationCost(const Model& model, double weight, const std::vector<int>& links,
                                                       const Eigen::Matrix3d& selection,
                                                       const Eigen::Vector3d& desired_force)
    : Cost("contact_force_regulation", weight, 3 * model.nq()), links_(model, links, name()) {
  setSelection(selection);
  setDesiredForce(desired_force);
}

void ContactForceRegulationCost::setSelection(const Eigen::Matrix3d& selection) {
  detail::requireFinite(name(), "selection matrix A_d", selection);
  selection_ = selection;
}

void ContactForceRegulationCost::setDesiredForce(const Eigen::Vector3d& desired_force) {
  detail::requireFinite(name(), "desired force λ_des", desired_force);
  desired_force_ = desired_force;
}

double ContactForceRegulationCost::calc(CostData& data, const NodeState& node) const {
  data.residual.setZero();
  for (const ContactState& contact : node.contacts) {
    const int link = contact.contact->link;
    if (links_.contains(link))
      data.residual.segment<3>(3 * (link - 1)).noalias() = selection_ * (contact.force - desired_force_);
  }
  data.value = weight() * data.residual.squaredNorm();
  return data.value;
}

void ContactForceRegulationCost::calcDiff(CostData& data, const NodeState& node, double scale, ActionData& out) const {
  const Eigen::Index n = node.q.size();
  const double w = 2.0 * weight() * scale;
  data.residual_dq.setZero();
  for (const ContactState& contact : node.contacts) {
    const int link = contact.contact->link;
    if (!links_.contains(link)) continue;
    auto R = data.residual_dq.middleRows<3>(3 * (link - 1));
    R.noalias() = selection_ * contact.force_dq;
    out.Lx.head(n).noalias() += w * R.transpose() * data.residual.segment<3>(3 * (link - 1));
    out.Lxx.topLeftCorner(n, n).noalias() += w * R.transpose() * R;
  }
}

}  // namespace cfmpc

// See cfmpc/ocp/node_state.hpp.

#include "cfmpc/ocp/node_state.hpp"

namespace cfmpc {

NodeStateEvaluator::NodeStateEvaluator(const Model& model, bool with_gravity_torque)
    : kinematics(model), with_gravity_(with_gravity_torque) {
  contacts_.reserve(static_cast<size_t>(model.nq()));
  for (int i = 0; i < model.nq(); ++i) contacts_.emplace_back(model.nv());
}

void NodeStateEvaluator::evaluate(const Model& model, const ContactSet& contact_set,
                                  const Eigen::Ref<const Eigen::VectorXd>& q, bool derivatives) {
  forwardKinematics(model, kinematics, q);
  derivatives_ = false;
  gravity_dq_valid_ = false;
  num_contacts_ = 0;
  for (const SpringContact& c : contact_set.active()) {
    ContactState& s = contacts_[num_contacts_++];
    s.contact = &c;
    s.point_world = pointPosition(kinematics, c.link, c.point_in_link);
    s.force = c.force(s.point_world);
  }
  if (with_gravity_) gravityTorqueFromKinematics(model, kinematics);
  if (derivatives) differentiate(model);
}

void NodeStateEvaluator::differentiate(const Model& model) {
  for (size_t i = 0; i < num_contacts_; ++i) {
    ContactState& s = contacts_[i];
    pointJacobian(kinematics, s.contact->link, s.contact->point_in_link, s.jacobian);
    if (s.contact->frictional() || s.contact->slides) {
      s.force_dq.noalias() = s.contact->forceGradient(s.point_world) * s.jacobian;
    } else {
      s.force_dq.noalias() = -s.contact->stiffness * s.jacobian;
      if (s.contact->oneSided()) s.force_dq *= s.contact->forceSlope(s.point_world);
    }
  }
  if (with_gravity_) gravityTorqueDerivativesFromKinematics(model, kinematics);
  gravity_dq_valid_ = with_gravity_;
  derivatives_ = true;
}

}  // namespace cfmpc

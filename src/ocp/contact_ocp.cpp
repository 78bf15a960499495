// See cfmpc/ocp/contact_ocp.hpp.

#include "cfmpc/ocp/contact_ocp.hpp"

#include <stdexcept>

namespace cfmpc {

ContactOcp::ContactOcp(std::shared_ptr<const Model> model, const ContactOcpSettings& settings)
    : model_(std::move(model)), settings_(settings) {
  if (!model_) throw std::invalid_argument("ContactOcp: null model");
  settings_.end_effector_frame = detail::endEffectorFrame(*model_, settings_.end_effector_frame);
  if (settings_.horizon < 1)
    throw std::invalid_argument("ContactOcp: horizon T must be ≥ 1, got " + std::to_string(settings_.horizon));
  contacts_ = std::make_shared<ContactSet>(model_->nq());
  known_torque_ = std::make_shared<KnownJointTorque>(model_->nv());
  node_costs_.resize(static_cast<size_t>(settings_.horizon) + 1);
  std::vector<std::shared_ptr<const ActionModel>> running;
  for (int t = 0; t < settings_.horizon; ++t) {
    auto node = std::make_shared<ContactDynamicsAction>(model_, contacts_, settings_.time_step, NodeKind::Running,
                                                        settings_.integrator, known_torque_);
    addCosts(*node, node_costs_[static_cast<size_t>(t)], settings_.running, false);
    running.push_back(node);
  }
  auto terminal = std::make_shared<ContactDynamicsAction>(model_, contacts_, settings_.time_step, NodeKind::Terminal,
                                                          settings_.integrator, known_torque_);
  addCosts(*terminal, node_costs_.back(), settings_.terminal, true);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(model_->nq() + model_->nv());
  problem_ = std::make_unique<ShootingProblem>(x0, std::move(running), terminal);
}

void ContactOcp::addCosts(ContactDynamicsAction& node, NodeCosts& costs, const MotionWeights& weights,
                          bool terminal) {
  const Model& m = *model_;
  const std::string& frame = settings_.end_effector_frame;
  if (weights.position > 0.0) node.addCost(costs.position = std::make_shared<FramePositionCost>(m, weights.position, frame));
  if (weights.orientation > 0.0)
    node.addCost(costs.orientation = std::make_shared<FrameOrientationCost>(m, weights.orientation, frame));
  if (weights.velocity > 0.0) node.addCost(costs.velocity = std::make_shared<JointVelocityCost>(m, weights.velocity));
  if (weights.posture > 0.0)
    node.addCost(costs.posture = std::make_shared<JointPostureCost>(m, weights.posture, settings_.posture_reference));
  if (weights.state_limits > 0.0)
    node.addCost(costs.state_limits = std::make_shared<StateLimitCost>(StateLimitCost::fromModelLimits(
                     m, weights.state_limits, settings_.position_limit_margin, settings_.velocity_limit_margin)));
  if (!terminal && settings_.control_weight > 0.0) {
    costs.control = std::make_shared<ControlCost>(
        settings_.control_reference_is_gravity
            ? ControlCost::withGravityReference(m, settings_.control_weight)
            : ControlCost::withConstantReference(settings_.control_weight, Eigen::VectorXd::Zero(m.nv())));
    node.addCost(costs.control);
  }
  const ContactForceBarrierSettings& b = settings_.barrier;
  if (b.weight > 0.0 && (!terminal || b.on_terminal))
    node.addCost(costs.barrier = std::make_shared<ContactForceBarrierCost>(m, b.weight, b.links, b.maximum_force,
                                                                           b.smoothing_scale, b.form));
  const ContactForceRegulationSettings& r = settings_.regulation;
  if (r.weight > 0.0 && (!terminal || r.on_terminal))
    node.addCost(costs.regulation =
                     std::make_shared<ContactForceRegulationCost>(m, r.weight, r.links, r.selection, r.desired_force));
}

void ContactOcp::setPositionReference(int t, const Eigen::Vector3d& position) {
  if (auto& c = node_costs_[static_cast<size_t>(t)].position) c->setReference(position);
}
void ContactOcp::setOrientationReference(int t, const Eigen::Matrix3d& rotation) {
  if (auto& c = node_costs_[static_cast<size_t>(t)].orientation) c->setReference(rotation);
}
void ContactOcp::setDesiredContactForce(int t, const Eigen::Vector3d& force) {
  if (auto& c = node_costs_[static_cast<size_t>(t)].regulation) c->setDesiredForce(force);
}

}  // namespace cfmpc

// See cfmpc/ocp/contact_dynamics_action.hpp.

#include "cfmpc/ocp/contact_dynamics_action.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "cfmpc/dynamics/forward_dynamics.hpp"
#include "cfmpc/dynamics/forward_dynamics_derivatives.hpp"

namespace cfmpc {

ContactDynamicsData::ContactDynamicsData(const Model& model, int nu, bool with_gravity_torque)
    : ActionData(model.nq() + model.nv(), nu),
      node(model, with_gravity_torque),
      dynamics(model),
      contact_torque_dq(Eigen::MatrixXd::Zero(model.nv(), model.nv())),
      control(Eigen::VectorXd::Zero(nu)),
      torque(Eigen::VectorXd::Zero(model.nv())) {
  point_forces.reserve(static_cast<size_t>(model.nq()));
  euler.acceleration_dx = Eigen::MatrixXd::Zero(model.nv(), 2 * model.nv());
  euler.acceleration_du = Eigen::MatrixXd::Zero(model.nv(), nu);
}

ContactDynamicsAction::ContactDynamicsAction(std::shared_ptr<const Model> model,
                                             std::shared_ptr<const ContactSet> contacts, double time_step,
                                             NodeKind kind, EulerIntegrator integrator,
                                             std::shared_ptr<const KnownJointTorque> known_torque)
    : ActionModel(model ? model->nq() + model->nv() : 0, model ? model->nv() : 0),
      model_(std::move(model)),
      contacts_(std::move(contacts)),
      known_torque_(std::move(known_torque)),
      time_step_(time_step),
      kind_(kind),
      integrator_(integrator) {
  if (!model_ || !contacts_) throw std::invalid_argument("ContactDynamicsAction: null model or contact set");
  if (contacts_->numLinks() != model_->nq())
    throw std::invalid_argument("ContactDynamicsAction: contact set has " + std::to_string(contacts_->numLinks()) +
                                " link slots, model '" + model_->name() + "' has " + std::to_string(model_->nq()));
  if (known_torque_ && known_torque_->torque().size() != model_->nv())
    throw std::invalid_argument("ContactDynamicsAction: the known joint torque has size " +
                                std::to_string(known_torque_->torque().size()) + ", model '" + model_->name() +
                                "' has " + std::to_string(model_->nv()) + " joints");
  if (kind_ == NodeKind::Running && !(time_step_ > 0.0 && std::isfinite(time_step_)))
    throw std::invalid_argument("ContactDynamicsAction: time step must be positive and finite, got " +
                                std::to_string(time_step_));
  setControlLimits(-model_->effortLimit(), model_->effortLimit());
}

void ContactDynamicsAction::addCost(std::shared_ptr<Cost> cost) {
  if (!cost) throw std::invalid_argument("ContactDynamicsAction::addCost: null cost");
  if (kind_ == NodeKind::Terminal && cost->usesControl())
    throw std::invalid_argument("cost '" + cost->name() + "' depends on the control and cannot sit on a terminal node");
  costs_.push_back(std::move(cost));
}

bool ContactDynamicsAction::needsGravityTorque() const {
  for (const auto& c : costs_)
    if (c->needsGravityTorque()) return true;
  return false;
}

std::unique_ptr<ActionData> ContactDynamicsAction::createData() const {
  auto data = std::make_unique<ContactDynamicsData>(*model_, nu(), needsGravityTorque());
  for (const auto& c : costs_) data->costs.push_back(c->createData(*model_, nu()));
  return data;
}

double ContactDynamicsAction::sumCosts(ContactDynamicsData& d, const NodeState& node) const {
  double total = 0.0;
  for (size_t i = 0; i < costs_.size(); ++i) total += costs_[i]->calc(*d.costs[i], node);
  return total;
}

void ContactDynamicsAction::clearCostDerivatives(ContactDynamicsData& d) const {
  d.Lx.setZero();
  d.Lu.setZero();
  d.Lxx.setZero();
  d.Lxu.setZero();
  d.Luu.setZero();
}

void ContactDynamicsAction::calc(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x,
                                 const Eigen::Ref<const Eigen::VectorXd>& u) const {
  auto& d = static_cast<ContactDynamicsData&>(data);
  const int nq = model_->nq(), nv = model_->nv();
  const auto q = x.head(nq), v = x.tail(nv);
  d.node.evaluate(*model_, *contacts_, q, false);
  d.point_forces.clear();
  for (const ContactState& c : d.node.contacts())
    d.point_forces.push_back(PointForce{c.contact->link, c.contact->point_in_link, c.force});
  const Eigen::VectorXd* known = knownTorque();
  if (known) d.torque = u + *known;
  d.dynamics_ok = x.allFinite() && u.allFinite() &&
                  forwardDynamicsFromKinematics(*model_, d.dynamics, d.node.kinematics, v,
                                                known ? Eigen::Ref<const Eigen::VectorXd>(d.torque) : u,
                                                d.point_forces);
  if (!d.dynamics_ok) {
    d.xnext.setConstant(std::numeric_limits<double>::quiet_NaN());
    d.cost = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  const double dt = time_step_;
  if (integrator_ == EulerIntegrator::SemiImplicit) {
    d.xnext.tail(nv) = v + dt * d.dynamics.ddq;
    d.xnext.head(nq) = q + dt * d.xnext.tail(nv);
  } else {
    d.xnext.head(nq) = q + dt * v;
    d.xnext.tail(nv) = v + dt * d.dynamics.ddq;
  }
  d.control = u;
  d.cost = dt * sumCosts(d, d.node.state(*model_, q, v, &d.control, known));
  if (!std::isfinite(d.cost) || !d.xnext.allFinite()) d.cost = std::numeric_limits<double>::quiet_NaN();
}

void ContactDynamicsAction::calcDiff(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x,
                                     const Eigen::Ref<const Eigen::VectorXd>& u) const {
  auto& d = static_cast<ContactDynamicsData&>(data);
  if (!d.dynamics_ok) return;
  const int nq = model_->nq(), nv = model_->nv();
  const auto q = x.head(nq), v = x.tail(nv);
  d.node.differentiate(*model_);
  forwardDynamicsDerivatives(*model_, d.dynamics, q, v, d.point_forces);

  // A_x = (∂q̈/∂q, ∂q̈/∂v), the first with ∂λ/∂q; A_u = M⁻¹.
  auto a_q = d.euler.acceleration_dx.leftCols(nv);
  a_q = d.dynamics.ddq_dq;
  if (!d.node.contacts().empty()) {
    d.contact_torque_dq.setZero();
    for (const ContactState& c : d.node.contacts()) d.contact_torque_dq.noalias() += c.jacobian.transpose() * c.force_dq;
    a_q.noalias() += d.dynamics.Minv.lazyProduct(d.contact_torque_dq);
  }
  d.euler.acceleration_dx.rightCols(nv) = d.dynamics.ddq_dv;
  d.euler.acceleration_du = d.dynamics.Minv;

  const double dt = time_step_;
  d.euler.valid = true;
  d.euler.time_step = dt;
  d.euler.position_gain = integrator_ == EulerIntegrator::SemiImplicit ? dt * dt : 0.0;
  const auto a_v = d.euler.acceleration_dx.rightCols(nv);
  const auto& a_u = d.euler.acceleration_du;
  auto Fqq = d.Fx.topLeftCorner(nv, nv), Fqv = d.Fx.topRightCorner(nv, nv);
  auto Fvq = d.Fx.bottomLeftCorner(nv, nv), Fvv = d.Fx.bottomRightCorner(nv, nv);
  Fvq = dt * a_q;
  Fvv = dt * a_v;
  Fvv.diagonal().array() += 1.0;
  d.Fu.bottomRows(nv) = dt * a_u;
  if (integrator_ == EulerIntegrator::SemiImplicit) {
    // q⁺ = q + Δt v⁺: the q rows are Δt times the v rows plus (I, 0).
    Fqq = dt * Fvq;
    Fqq.diagonal().array() += 1.0;
    Fqv = dt * Fvv;
    d.Fu.topRows(nv) = dt * d.Fu.bottomRows(nv);
  } else {
    Fqq.setIdentity();
    Fqv.setIdentity();
    Fqv *= dt;
    d.Fu.topRows(nv).setZero();
  }

  clearCostDerivatives(d);
  d.control = u;
  const NodeState node = d.node.state(*model_, q, v, &d.control, knownTorque());
  for (size_t i = 0; i < costs_.size(); ++i) costs_[i]->calcDiff(*d.costs[i], node, dt, d);
}

void ContactDynamicsAction::calc(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x) const {
  auto& d = static_cast<ContactDynamicsData&>(data);
  const int nq = model_->nq(), nv = model_->nv();
  d.dynamics_ok = x.allFinite();
  if (!d.dynamics_ok) {
    d.cost = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  d.node.evaluate(*model_, *contacts_, x.head(nq), false);
  d.cost = sumCosts(d, d.node.state(*model_, x.head(nq), x.tail(nv), nullptr));
  if (!std::isfinite(d.cost)) d.cost = std::numeric_limits<double>::quiet_NaN();
}

void ContactDynamicsAction::calcDiff(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x) const {
  auto& d = static_cast<ContactDynamicsData&>(data);
  if (!d.dynamics_ok) return;
  const int nq = model_->nq(), nv = model_->nv();
  d.node.differentiate(*model_);
  clearCostDerivatives(d);
  const NodeState node = d.node.state(*model_, x.head(nq), x.tail(nv), nullptr);
  for (size_t i = 0; i < costs_.size(); ++i) costs_[i]->calcDiff(*d.costs[i], node, 1.0, d);
}

}  // namespace cfmpc

// See cfmpc/ocp/contact_dynamics_action.hpp.

#include "cfmpc/ocp/contact_dynamics_action.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "cfmpc/dynamics/forward_dynamics.hpp"
#include "cfmpc/dynamics/forward_dynamics_derivatives.hpp"

namespace cfmpc {

namespace {

// A_x = (∂q̈/∂q, ∂q̈/∂v), A_u = M⁻¹, and from them F_x, F_u (see the header), with n = N fixed (the
// LWR's 7: the copies unroll and vectorize) or Dynamic. With contacts, ∂q̈/∂q gains
// M⁻¹ Σ J_iᵀ ∂λ_i/∂q (d.contact_torque_dq), each sum in the order of k, as in the dynamic-size
// product before it: the scenario figures stay bit for bit.
template <int N>
void eulerStepDerivatives(const Data& dynamics, bool with_contacts, double dt, EulerIntegrator integrator,
                          ContactDynamicsData& d) {
  constexpr int NX = N == Eigen::Dynamic ? Eigen::Dynamic : 2 * N;
  using Square = Eigen::Matrix<double, N, N>;
  const Eigen::Index n = N == Eigen::Dynamic ? dynamics.n : N, nx = 2 * n;
  const Eigen::Map<const Square> a_v(dynamics.ddq_dv.data(), n, n), a_u(dynamics.Minv.data(), n, n);
  Eigen::Map<Eigen::Matrix<double, N, NX>> A_x(d.euler.acceleration_dx.data(), n, nx);
  auto a_q = A_x.template leftCols<N>(n);
  a_q = Eigen::Map<const Square>(dynamics.ddq_dq.data(), n, n);
  if (with_contacts) {
    const Eigen::Map<const Square> contact_torque_dq(d.contact_torque_dq.data(), n, n);
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = 0; i < n; ++i) {
        double s = 0.0;
        for (Eigen::Index k = 0; k < n; ++k) s += a_u(i, k) * contact_torque_dq(k, j);
        a_q(i, j) += s;
      }
  }
  A_x.template rightCols<N>(n) = a_v;
  Eigen::Map<Square>(d.euler.acceleration_du.data(), n, n) = a_u;
  d.euler.valid = true;
  d.euler.time_step = dt;
  d.euler.position_gain = integrator == EulerIntegrator::SemiImplicit ? dt * dt : 0.0;

  Eigen::Map<Eigen::Matrix<double, NX, NX>> Fx(d.Fx.data(), nx, nx);
  Eigen::Map<Eigen::Matrix<double, NX, N>> Fu(d.Fu.data(), nx, n);
  auto Fqq = Fx.template topLeftCorner<N, N>(n, n), Fqv = Fx.template topRightCorner<N, N>(n, n);
  auto Fvq = Fx.template bottomLeftCorner<N, N>(n, n), Fvv = Fx.template bottomRightCorner<N, N>(n, n);
  auto Fu_q = Fu.template topRows<N>(n), Fu_v = Fu.template bottomRows<N>(n);
  Fvq = dt * a_q;
  Fvv = dt * a_v;
  Fvv.diagonal().array() += 1.0;
  Fu_v = dt * a_u;
  if (integrator == EulerIntegrator::SemiImplicit) {
    // q⁺ = q + Δt v⁺: the q rows are Δt times the v rows plus (I, 0).
    Fqq = dt * Fvq;
    Fqq.diagonal().array() += 1.0;
    Fqv = dt * Fvv;
    Fu_q = dt * Fu_v;
  } else {
    Fqq.setIdentity();
    Fqv.setIdentity();
    Fqv *= dt;
    Fu_q.setZero();
  }
}

}  // namespace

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
  const bool with_contacts = !d.node.contacts().empty();
  if (with_contacts) {
    d.contact_torque_dq.setZero();
    for (const ContactState& c : d.node.contacts()) d.contact_torque_dq.noalias() += c.jacobian.transpose() * c.force_dq;
  }
  if (nv == 7) eulerStepDerivatives<7>(d.dynamics, with_contacts, time_step_, integrator_, d);
  else eulerStepDerivatives<Eigen::Dynamic>(d.dynamics, with_contacts, time_step_, integrator_, d);

  clearCostDerivatives(d);
  d.control = u;
  const NodeState node = d.node.state(*model_, q, v, &d.control, knownTorque());
  for (size_t i = 0; i < costs_.size(); ++i) costs_[i]->calcDiff(*d.costs[i], node, time_step_, d);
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

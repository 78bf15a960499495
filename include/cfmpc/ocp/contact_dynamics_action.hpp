#pragma once
// One node of the OCP (paper eq. 10): the contact-involved robot dynamics, discretized by an Euler
// step of Δt, and the sum of its costs.
//   λ_i = K_i (r_env,i − r_c,i(q))                          (5)
//   q̈ = FD(q, v, u + Σ J_i(q)ᵀ λ_i)                          (3)–(4)
//   semi-implicit Euler: v⁺ = v + Δt q̈, q⁺ = q + Δt v⁺      (Crocoddyl's "Euler")
//   explicit Euler:      q⁺ = q + Δt v,  v⁺ = v + Δt q̈      (the paper's eq. 10b read literally)
// Explicit Euler is the default: on the paper's two scenarios both meet every figure, and explicit
// serves the hybrid one better (hand phase 0.08 cm / 0.18 N RMSE with the hand at 9.6 N, against
// 0.13 cm / 0.33 N and 12.9 N semi-implicit; obstacle 13.51 N either way; README.md). The benchmark
// OCP keeps semi-implicit, the peer's choice, so that its timings compare.
// Derivatives: ∂q̈/∂q = ∂FD/∂q|_λ + M⁻¹ Σ J_iᵀ ∂λ_i/∂q with ∂λ_i/∂q = −K_i J_i (11); the first term
// already carries the change of J_iᵀ with q at fixed λ_i. ∂q̈/∂v = ∂FD/∂v, ∂q̈/∂u = M⁻¹.

#include <memory>
#include <vector>

#include "cfmpc/dynamics/forward_dynamics.hpp"
#include "cfmpc/dynamics/forward_dynamics_derivatives.hpp"
#include "cfmpc/ocp/action_model.hpp"
#include "cfmpc/ocp/contact_set.hpp"
#include "cfmpc/ocp/cost.hpp"
#include "cfmpc/ocp/node_state.hpp"

namespace cfmpc {

enum class EulerIntegrator { SemiImplicit, Explicit };
enum class NodeKind { Running, Terminal };

struct ContactDynamicsData : ActionData {
  ContactDynamicsData(const Model& model, int nu, bool with_gravity_torque)
      : ActionData(2 * model.nv(), nu),
        node(model, with_gravity_torque),
        dynamics(model),
        contact_torque_dq(Eigen::MatrixXd::Zero(model.nv(), model.nv())),
        control(Eigen::VectorXd::Zero(nu)) {
    point_forces.reserve(static_cast<size_t>(model.nq()));
    euler.acceleration_dx = Eigen::MatrixXd::Zero(model.nv(), 2 * model.nv());
    euler.acceleration_du = Eigen::MatrixXd::Zero(model.nv(), nu);
  }
  NodeWorkspace node;                     // kinematics, predicted contacts, g(q) for the costs
  Data dynamics;                          // forward dynamics and its derivatives
  std::vector<PointForce> point_forces;   // ≤ n, the predicted λ_i at their points
  std::vector<std::unique_ptr<CostData>> costs;
  Eigen::MatrixXd contact_torque_dq;      // n x n, Σ J_iᵀ ∂λ_i/∂q
  Eigen::VectorXd control;                // nu, u as the costs see it
  bool dynamics_ok = false;               // forward dynamics succeeded in the last calc
};

class ContactDynamicsAction : public ActionModel {
 public:
  // Throws std::invalid_argument if Δt is not positive and finite (running nodes) or a pointer is null.
  ContactDynamicsAction(std::shared_ptr<const Model> model, std::shared_ptr<const ContactSet> contacts,
                        double time_step, NodeKind kind = NodeKind::Running,
                        EulerIntegrator integrator = EulerIntegrator::Explicit);

  // Configuration time: adds a cost term (a terminal node refuses costs on the control).
  void addCost(std::shared_ptr<Cost> cost);
  const std::vector<std::shared_ptr<Cost>>& costs() const { return costs_; }

  const Model& model() const { return *model_; }
  const ContactSet& contacts() const { return *contacts_; }
  double timeStep() const { return time_step_; }
  NodeKind kind() const { return kind_; }
  EulerIntegrator integrator() const { return integrator_; }

  std::unique_ptr<ActionData> createData() const override;
  void calc(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x,
            const Eigen::Ref<const Eigen::VectorXd>& u) const override;
  void calcDiff(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::VectorXd>& u) const override;
  void calc(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x) const override;
  void calcDiff(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x) const override;

 private:
  bool needsGravityTorque() const;
  double sumCosts(ContactDynamicsData& d, const NodeState& node) const;
  void clearCostDerivatives(ContactDynamicsData& d) const;

  std::shared_ptr<const Model> model_;
  std::shared_ptr<const ContactSet> contacts_;
  double time_step_;
  NodeKind kind_;
  EulerIntegrator integrator_;
  std::vector<std::shared_ptr<Cost>> costs_;
};

inline ContactDynamicsAction::ContactDynamicsAction(std::shared_ptr<const Model> model,
                                                    std::shared_ptr<const ContactSet> contacts, double time_step,
                                                    NodeKind kind, EulerIntegrator integrator)
    : ActionModel(model ? 2 * model->nv() : 0, model ? model->nv() : 0),
      model_(std::move(model)),
      contacts_(std::move(contacts)),
      time_step_(time_step),
      kind_(kind),
      integrator_(integrator) {
  if (!model_ || !contacts_) throw std::invalid_argument("ContactDynamicsAction: null model or contact set");
  if (contacts_->numLinks() != model_->nq())
    throw std::invalid_argument("ContactDynamicsAction: contact set has " + std::to_string(contacts_->numLinks()) +
                                " link slots, model '" + model_->name() + "' has " + std::to_string(model_->nq()));
  if (kind_ == NodeKind::Running && !(time_step_ > 0.0 && std::isfinite(time_step_)))
    throw std::invalid_argument("ContactDynamicsAction: time step must be positive and finite, got " +
                                std::to_string(time_step_));
  setControlLimits(-model_->effortLimit(), model_->effortLimit());
}

inline void ContactDynamicsAction::addCost(std::shared_ptr<Cost> cost) {
  if (!cost) throw std::invalid_argument("ContactDynamicsAction::addCost: null cost");
  if (kind_ == NodeKind::Terminal && cost->usesControl())
    throw std::invalid_argument("cost '" + cost->name() + "' depends on the control and cannot sit on a terminal node");
  costs_.push_back(std::move(cost));
}

inline bool ContactDynamicsAction::needsGravityTorque() const {
  for (const auto& c : costs_)
    if (c->needsGravityTorque()) return true;
  return false;
}

inline std::unique_ptr<ActionData> ContactDynamicsAction::createData() const {
  auto data = std::make_unique<ContactDynamicsData>(*model_, nu(), needsGravityTorque());
  for (const auto& c : costs_) data->costs.push_back(c->createData(*model_, nu()));
  return data;
}

inline double ContactDynamicsAction::sumCosts(ContactDynamicsData& d, const NodeState& node) const {
  double total = 0.0;
  for (size_t i = 0; i < costs_.size(); ++i) total += costs_[i]->calc(*d.costs[i], node);
  return total;
}

inline void ContactDynamicsAction::clearCostDerivatives(ContactDynamicsData& d) const {
  d.Lx.setZero();
  d.Lu.setZero();
  d.Lxx.setZero();
  d.Lxu.setZero();
  d.Luu.setZero();
}

inline void ContactDynamicsAction::calc(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x,
                                        const Eigen::Ref<const Eigen::VectorXd>& u) const {
  auto& d = static_cast<ContactDynamicsData&>(data);
  const int n = model_->nv();
  const auto q = x.head(n), v = x.tail(n);
  d.node.evaluate(*model_, *contacts_, q, false);
  d.point_forces.clear();
  for (const ContactState& c : d.node.contacts())
    d.point_forces.push_back(PointForce{c.contact->link, c.contact->point_in_link, c.force});
  d.dynamics_ok = x.allFinite() && u.allFinite() && forwardDynamics(*model_, d.dynamics, q, v, u, d.point_forces);
  if (!d.dynamics_ok) {
    d.xnext.setConstant(std::numeric_limits<double>::quiet_NaN());
    d.cost = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  const double dt = time_step_;
  if (integrator_ == EulerIntegrator::SemiImplicit) {
    d.xnext.tail(n) = v + dt * d.dynamics.ddq;
    d.xnext.head(n) = q + dt * d.xnext.tail(n);
  } else {
    d.xnext.head(n) = q + dt * v;
    d.xnext.tail(n) = v + dt * d.dynamics.ddq;
  }
  d.control = u;
  d.cost = dt * sumCosts(d, d.node.state(*model_, q, v, &d.control));
  if (!std::isfinite(d.cost) || !d.xnext.allFinite()) d.cost = std::numeric_limits<double>::quiet_NaN();
}

inline void ContactDynamicsAction::calcDiff(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x,
                                            const Eigen::Ref<const Eigen::VectorXd>& u) const {
  auto& d = static_cast<ContactDynamicsData&>(data);
  if (!d.dynamics_ok) return;
  const int n = model_->nv();
  const auto q = x.head(n), v = x.tail(n);
  d.node.differentiate(*model_);
  forwardDynamicsDerivatives(*model_, d.dynamics, q, v, d.point_forces);

  // A_x = (∂q̈/∂q, ∂q̈/∂v), the first with ∂λ/∂q; A_u = M⁻¹.
  auto a_q = d.euler.acceleration_dx.leftCols(n);
  a_q = d.dynamics.ddq_dq;
  if (!d.node.contacts().empty()) {
    d.contact_torque_dq.setZero();
    for (const ContactState& c : d.node.contacts()) d.contact_torque_dq.noalias() += c.jacobian.transpose() * c.force_dq;
    a_q.noalias() += d.dynamics.Minv.lazyProduct(d.contact_torque_dq);
  }
  d.euler.acceleration_dx.rightCols(n) = d.dynamics.ddq_dv;
  d.euler.acceleration_du = d.dynamics.Minv;

  const double dt = time_step_;
  d.euler.valid = true;
  d.euler.time_step = dt;
  d.euler.position_gain = integrator_ == EulerIntegrator::SemiImplicit ? dt * dt : 0.0;
  const auto a_v = d.euler.acceleration_dx.rightCols(n);
  const auto& a_u = d.euler.acceleration_du;
  auto Fqq = d.Fx.topLeftCorner(n, n), Fqv = d.Fx.topRightCorner(n, n);
  auto Fvq = d.Fx.bottomLeftCorner(n, n), Fvv = d.Fx.bottomRightCorner(n, n);
  Fvq = dt * a_q;
  Fvv = dt * a_v;
  Fvv.diagonal().array() += 1.0;
  d.Fu.bottomRows(n) = dt * a_u;
  if (integrator_ == EulerIntegrator::SemiImplicit) {
    // q⁺ = q + Δt v⁺: the q rows are Δt times the v rows plus (I, 0).
    Fqq = dt * Fvq;
    Fqq.diagonal().array() += 1.0;
    Fqv = dt * Fvv;
    d.Fu.topRows(n) = dt * d.Fu.bottomRows(n);
  } else {
    Fqq.setIdentity();
    Fqv.setIdentity();
    Fqv *= dt;
    d.Fu.topRows(n).setZero();
  }

  clearCostDerivatives(d);
  d.control = u;
  const NodeState node = d.node.state(*model_, q, v, &d.control);
  for (size_t i = 0; i < costs_.size(); ++i) costs_[i]->calcDiff(*d.costs[i], node, dt, d);
}

inline void ContactDynamicsAction::calc(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x) const {
  auto& d = static_cast<ContactDynamicsData&>(data);
  const int n = model_->nv();
  d.dynamics_ok = x.allFinite();
  if (!d.dynamics_ok) {
    d.cost = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  d.node.evaluate(*model_, *contacts_, x.head(n), false);
  d.cost = sumCosts(d, d.node.state(*model_, x.head(n), x.tail(n), nullptr));
  if (!std::isfinite(d.cost)) d.cost = std::numeric_limits<double>::quiet_NaN();
}

inline void ContactDynamicsAction::calcDiff(ActionData& data, const Eigen::Ref<const Eigen::VectorXd>& x) const {
  auto& d = static_cast<ContactDynamicsData&>(data);
  if (!d.dynamics_ok) return;
  const int n = model_->nv();
  d.node.differentiate(*model_);
  clearCostDerivatives(d);
  const NodeState node = d.node.state(*model_, x.head(n), x.tail(n), nullptr);
  for (size_t i = 0; i < costs_.size(); ++i) costs_[i]->calcDiff(*d.costs[i], node, 1.0, d);
}

}  // namespace cfmpc

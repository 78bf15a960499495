#pragma once
// One node of the OCP (paper eq. 10): the contact-involved robot dynamics, discretized by an Euler
// step of Δt, and the sum of its costs.
//   λ_i = K_i (r_env,i − r_c,i(q))                          (5)
//   q̈ = FD(q, v, u + d̂ + Σ J_i(q)ᵀ λ_i)                     (3)–(4), d̂ the known joint torque if any
//   semi-implicit Euler: v⁺ = v + Δt q̈, q⁺ = q + Δt v⁺      (Crocoddyl's "Euler")
//   explicit Euler:      q⁺ = q + Δt v,  v⁺ = v + Δt q̈      (the paper's eq. 10b read literally)
// Explicit Euler, eq. (10b) as the paper writes it, is the default. The benchmark OCP keeps
// semi-implicit, the peer's choice, so that its timings compare.
// Derivatives: ∂q̈/∂q = ∂FD/∂q|_λ + M⁻¹ Σ J_iᵀ ∂λ_i/∂q with ∂λ_i/∂q = −K_i J_i (11); the first term
// already carries the change of J_iᵀ with q at fixed λ_i. ∂q̈/∂v = ∂FD/∂v, ∂q̈/∂u = M⁻¹.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "cfmpc/core/action_model.hpp"
#include "cfmpc/dynamics/point_force.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"
#include "cfmpc/ocp/contact_set.hpp"
#include "cfmpc/ocp/cost.hpp"
#include "cfmpc/ocp/known_joint_torque.hpp"
#include "cfmpc/ocp/node_state.hpp"

namespace cfmpc {

enum class EulerIntegrator { SemiImplicit, Explicit };
enum class NodeKind { Running, Terminal };

struct ContactDynamicsData : ActionData {
  ContactDynamicsData(const Model& model, int nu, bool with_gravity_torque);
  NodeStateEvaluator node;                // kinematics, predicted contacts, g(q) for the costs
  Data dynamics;                          // forward dynamics and its derivatives
  std::vector<PointForce> point_forces;   // ≤ n, the predicted λ_i at their points
  std::vector<std::unique_ptr<CostData>> costs;
  Eigen::MatrixXd contact_torque_dq;      // n x n, Σ J_iᵀ ∂λ_i/∂q
  Eigen::VectorXd control;                // nu, u as the costs see it
  Eigen::VectorXd torque;                 // nv, u + d̂ when a known joint torque is active
  bool dynamics_ok = false;               // forward dynamics succeeded in the last calc
};

class ContactDynamicsAction : public ActionModel {
 public:
  // Throws std::invalid_argument if Δt is not positive and finite (running nodes) or the model or
  // contact set is null. `known_torque` may be null: no known joint torque.
  ContactDynamicsAction(std::shared_ptr<const Model> model, std::shared_ptr<const ContactSet> contacts,
                        double time_step, NodeKind kind = NodeKind::Running,
                        EulerIntegrator integrator = EulerIntegrator::Explicit,
                        std::shared_ptr<const KnownJointTorque> known_torque = nullptr);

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
  const Eigen::VectorXd* knownTorque() const { return known_torque_ ? known_torque_->ifActive() : nullptr; }
  double sumCosts(ContactDynamicsData& d, const NodeState& node) const;
  void clearCostDerivatives(ContactDynamicsData& d) const;

  std::shared_ptr<const Model> model_;
  std::shared_ptr<const ContactSet> contacts_;
  std::shared_ptr<const KnownJointTorque> known_torque_;  // may be null
  double time_step_;
  NodeKind kind_;
  EulerIntegrator integrator_;
  std::vector<std::shared_ptr<Cost>> costs_;
};

}  // namespace cfmpc

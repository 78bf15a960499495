#pragma once
// The OCP of paper eq. (10) as a whole: T running nodes and a terminal node of the contact Euler
// action model over one shared contact set, with the cost terms of §III-C (eqs. 12–16) on each node.
// Built once from settings (all buffers sized then); between solves only the initial state, the
// references of each node and the contact set change, none of which allocates.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "cfmpc/core/shooting_problem.hpp"
#include "cfmpc/model/model.hpp"
#include "cfmpc/ocp/contact_dynamics_action.hpp"
#include "cfmpc/ocp/contact_set.hpp"
#include "cfmpc/ocp/known_joint_torque.hpp"
#include "cfmpc/ocp/costs/contact_force_barrier_cost.hpp"
#include "cfmpc/ocp/costs/contact_force_regulation_cost.hpp"
#include "cfmpc/ocp/costs/control_cost.hpp"
#include "cfmpc/ocp/costs/frame_orientation_cost.hpp"
#include "cfmpc/ocp/costs/frame_position_cost.hpp"
#include "cfmpc/ocp/costs/joint_posture_cost.hpp"
#include "cfmpc/ocp/costs/joint_velocity_cost.hpp"
#include "cfmpc/ocp/costs/state_limit_cost.hpp"

namespace cfmpc {

// Weights c_• of l = c‖r‖² (paper eqs. 12–16). A zero weight leaves the term out of the problem.
struct MotionWeights {
  double position = 0.0;     // c_p, end-effector position
  double orientation = 0.0;  // c_r, end-effector orientation (SO(3) log)
  double velocity = 0.0;     // c_v, joint velocity
  double state_limits = 0.0;  // steep quadratic outside the joint and velocity limits
  double posture = 0.0;       // c_q, ‖q − q_ref‖²: not in the paper (joint_posture_cost.hpp)
};

struct ContactForceBarrierSettings {
  double weight = 0.0;              // c_λ; 0 disables
  std::vector<int> links;           // γ_set
  double maximum_force = 15.0;      // λ_max [N]
  double smoothing_scale = 0.9;     // b
  ForceBarrierForm form = ForceBarrierForm::ContinuouslyDifferentiable;
  bool on_terminal = true;          // l_f = l_m + l_c (eq. 13) includes the contact costs
};

struct ContactForceRegulationSettings {
  double weight = 0.0;                                   // c_λ; 0 disables
  std::vector<int> links;                                // γ_set
  Eigen::Matrix3d selection = Eigen::Matrix3d::Identity();  // A_d
  Eigen::Vector3d desired_force = Eigen::Vector3d::Zero();  // λ_des [N], world frame
  bool on_terminal = true;
};

struct ContactOcpSettings {
  int horizon = 5;              // T
  double time_step = 0.025;     // Δt [s]
  EulerIntegrator integrator = EulerIntegrator::Explicit;  // see ContactDynamicsAction
  std::string end_effector_frame;  // f of eq. (14); empty: the model's tip frame (Model::tipFrameIndex)
  MotionWeights running;
  MotionWeights terminal;
  double control_weight = 0.0;  // c_u of c_u‖u − u₀‖²
  bool control_reference_is_gravity = true;  // u₀ = g(q); else u₀ = 0
  double position_limit_margin = 0.0;  // [rad] inside the URDF limits
  double velocity_limit_margin = 0.0;  // fraction of the velocity limits
  Eigen::VectorXd posture_reference;   // q_ref [rad] of the posture term; nq entries if it is weighted
  ContactForceBarrierSettings barrier;
  ContactForceRegulationSettings regulation;
};

// The costs of one node, kept for changing their references.
struct NodeCosts {
  std::shared_ptr<FramePositionCost> position;
  std::shared_ptr<FrameOrientationCost> orientation;
  std::shared_ptr<JointVelocityCost> velocity;
  std::shared_ptr<JointPostureCost> posture;
  std::shared_ptr<ControlCost> control;
  std::shared_ptr<StateLimitCost> state_limits;
  std::shared_ptr<ContactForceBarrierCost> barrier;
  std::shared_ptr<ContactForceRegulationCost> regulation;
};

class ContactOcp {
 public:
  // Throws std::invalid_argument naming the setting on a bad horizon, time step, frame, weight or
  // link set.
  ContactOcp(std::shared_ptr<const Model> model, const ContactOcpSettings& settings);

  const Model& model() const { return *model_; }
  const ContactOcpSettings& settings() const { return settings_; }
  ShootingProblem& problem() { return *problem_; }
  ContactSet& contacts() { return *contacts_; }
  const ContactSet& contacts() const { return *contacts_; }
  // The joint torque the model does not explain, d̂ (offset-free MPC), shared by every node.
  KnownJointTorque& knownJointTorque() { return *known_torque_; }
  const KnownJointTorque& knownJointTorque() const { return *known_torque_; }
  int horizon() const { return settings_.horizon; }

  // Node t = 0..T (T: terminal). Costs a node does not have are null.
  NodeCosts& nodeCosts(int t) { return node_costs_.at(static_cast<size_t>(t)); }

  // References of node t; no allocation. Nodes without the matching cost ignore the call.
  void setPositionReference(int t, const Eigen::Vector3d& position);
  void setOrientationReference(int t, const Eigen::Matrix3d& rotation);
  void setDesiredContactForce(int t, const Eigen::Vector3d& force);

 private:
  void addCosts(ContactDynamicsAction& node, NodeCosts& costs, const MotionWeights& weights, bool terminal);

  std::shared_ptr<const Model> model_;
  ContactOcpSettings settings_;
  std::shared_ptr<ContactSet> contacts_;
  std::shared_ptr<KnownJointTorque> known_torque_;
  std::vector<NodeCosts> node_costs_;  // T + 1
  std::unique_ptr<ShootingProblem> problem_;
};

}  // namespace cfmpc

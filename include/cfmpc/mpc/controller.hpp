#pragma once
// The contact-feedback MPC (paper Fig. 5, §III): at every update, the measured state x̃ and the
// contact feedback {(link, r̃, λ̃)} become the OCP's initial state and spring contacts (θ_i = h(r̃_i,
// λ̃_i), eqs. 6–9); the references are laid over the horizon; Box-FDDP, warm-started from the last
// solution (ControllerSettings::warm_start), solves it; the first control u₀ (with its feedback
// gain K₀ and state x₀) is the command.
//
// Real time: everything is sized at construction; update() allocates nothing and throws nothing.
// Faults (a non-finite or implausible state, a failed solve, unusable references) return a status
// and the safe command: gravity compensation at the last accepted configuration, clamped to the
// torque limits; the next update after one starts cold.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "cfmpc/messages/contact_feedback.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"
#include "cfmpc/mpc/contact_stiffness_estimator.hpp"
#include "cfmpc/mpc/reference_trajectory.hpp"
#include "cfmpc/ocp/contact_feedback_check.hpp"
#include "cfmpc/ocp/contact_ocp.hpp"
#include "cfmpc/solver/box_fddp.hpp"
#include "cfmpc/solver/solver_status.hpp"
#include "cfmpc/span.hpp"

namespace cfmpc {

// How the last solution becomes the next update's guess (its first state is always x̃).
enum class WarmStart {
  // Moved forward by the time elapsed since it was computed, as a fraction of a node, by linear
  // interpolation between nodes: the scenarios' choice (README.md, "Concepts").
  Interpolated,
  // As it was: the MPC protocol of docs/benchmark-ocp.md, on which it is also the
  // closer guess (its first stopping criterion is the smaller one, benchmarks/README.md).
  PreviousSolution,
};

// How contact feedback becomes the OCP's springs beyond the paper's eqs. (6)–(9), for contacts stiffer
// than the model (docs/notes/rigid-contacts.md). The defaults are the paper's.
struct ContactModelSettings {
  // k_env s [N] > 0: one-sided springs (spring_contact.hpp) that push and never pull, so that a
  // predicted motion away from the contact frees the link; 0: the paper's spring.
  double smoothing_force = 0.0;
  // [s] a link's spring outlives its last accepted feedback by this long (one-sided only): a link
  // that bounces off a rigid object and comes back meets the object where it was, instead of a
  // plan that knows nothing of it. 0: a link without feedback is free (the paper).
  double persistence = 0.0;
  // k of each spring estimated online from its feedback (contact_stiffness_estimator.hpp) instead
  // of k_env, between k_env and the stiffest a node can carry, k_max = m_eff (ω_max/Δt)² with
  // ω_max Δt = `maximum_step_frequency` and m_eff = 1/(nᵀ J M⁻¹ Jᵀ n) at x̃: on a rigid object the
  // force loop's gain per update is about 1/(ω_max Δt)². `prior_force` ε [N]: the force variation
  // that the prior k_env is worth.
  bool estimate_stiffness = false;
  double prior_force = 5.0;
  double maximum_step_frequency = 1.3;
  // Friction at the contact (not in the paper; the friction form of spring_contact.hpp). A contact whose
  // point moves along the surface faster than `sliding_speed` [m/s] (by the measured q, q̇) slides:
  // its kinetic friction keeps the measured share of the normal force. One that does not sticks, with
  // tangential stiffness k_t = `tangential_stiffness_ratio` k about its stick point, sliding smoothly
  // at the cone μ λ_n. The true μ is as unknown as the stiffness: the cone's μ is the larger of the
  // prior `friction_coefficient` μ₀ and the fed-back |λ̃_t| / λ̃_n over `maximum_stick_ratio` (a stuck
  // contact holds at least what it holds now). A μ₀ above the truth predicts, for a contact at rest
  // that then moves, a friction the command fights until it slides. The spring's normal is the link's
  // surface normal at r̃ (its collision shapes), since λ̃ leans off the normal by as much as friction
  // holds; λ̃'s direction where the link has no shapes or λ̃ is more than 60° off that normal (no
  // friction of a robot's cover holds that much: the point is on an edge the shapes round off).
  // Needs one-sided springs. μ₀ = 0: normal-only springs, the paper's.
  double friction_coefficient = 0.0;
  double tangential_stiffness_ratio = 1.0;
  double maximum_stick_ratio = 0.9;
  double sliding_speed = 0.001;
};

struct ControllerSettings {
  ContactOcpSettings ocp;
  BoxFddpSettings solver;                // max_iterations is the per-update budget
  double environment_stiffness = 3500.0;  // k_env [N/m] of every spring built from feedback (§IV-A.2)
  ContactModelSettings contact_model;
  ContactFeedbackLimits feedback_limits;
  bool use_contact_feedback = true;      // false: the OCP ignores contacts (the paper's comparison)
  WarmStart warm_start = WarmStart::Interpolated;
  // τ_f [s] of a first-order low-pass on the direction of each link's fed-back force, which orients
  // its spring (eq. 6); 0: none, each estimate as it comes (the paper). Not in the paper. The noise
  // of a force estimate tilts its direction from one estimate to the next, and a tilted spring is a
  // torque about the flange axis that the wrist's small inertia, with the little damping a node of
  // Δt can command, turns into a fast spin (docs/notes/soak.md has the figures). The magnitude |λ̃|
  // and the point r̃ pass as measured: a lag on the magnitude slows the force loop that the barrier
  // and the regulation close, and one on the point drags the spring across the link when the
  // contact moves (docs/notes/soak.md). A link's filter restarts from the measurement when its
  // contact appears.
  double force_direction_time_constant = 0.0;
  // A finite x̃ that no arm can be in is a sensor or bus fault, not a state to solve from (its
  // solution would become the next warm start): q more than `position_margin` [rad] outside the
  // model's limits, or |v| above `velocity_factor` times the velocity limit, gives StateOutOfRange.
  double position_margin = 0.5;
  double velocity_factor = 3.0;
};

enum class ControllerStatus {
  Ok,                // solved; the command is u₀ of the solution
  FeedbackRejected,  // solved, but some feedback was rejected (see Command::feedback_status)
  NonFiniteState,    // x̃ had NaN/Inf (or the wrong size), or t was not finite: safe command
  StateOutOfRange,   // x̃ finite but implausible (ControllerSettings::position_margin, velocity_factor): safe command
  InvalidReference,  // a reference was non-finite or not a rotation: safe command
  SolverFailed,      // the solve ended without a usable iterate: safe command (stays last: kControllerStatusCount)
};

// The number of ControllerStatus values, for counts indexed by status.
constexpr int kControllerStatusCount = static_cast<int>(ControllerStatus::SolverFailed) + 1;

const char* toString(ControllerStatus status);

struct Command {
  explicit Command(int nv)
      : torque(Eigen::VectorXd::Zero(nv)),
        feedback_gain(Eigen::MatrixXd::Zero(nv, 2 * nv)),
        state(Eigen::VectorXd::Zero(2 * nv)),
        feedback_status(static_cast<size_t>(nv) + 1, ContactFeedbackStatus::Accepted) {}
  Eigen::VectorXd torque;         // n, u₀ within the torque limits
  Eigen::MatrixXd feedback_gain;  // n x 2n, K₀: u = u₀ + K₀ (x − x₀) between updates; zero on faults
  Eigen::VectorXd state;          // 2n, x₀ of the solution
  ControllerStatus status = ControllerStatus::Ok;
  SolverStatus solver_status = SolverStatus::MaxIterations;
  int iterations = 0;
  double cost = 0.0;
  double solve_time = 0.0;        // [s] wall time of update()
  int active_contacts = 0;        // springs in the OCP
  int rejected_feedback = 0;
  std::vector<ContactFeedbackStatus> feedback_status;  // n+1, per link; [0]: UnknownLink if some feedback named no link 1..n
};

// u = u₀ + K₀ (x − x₀), clamped to the effort limits (clampToEffortLimits): the OCP's own policy over
// its first node, the command between updates. A non-finite x gives u₀, clamped. The one
// implementation of the policy (Controller::computePolicyTorque, RealTimeRunner::control).
// `state_error` (nq + nv) is scratch for x − x₀ and `torque` (nv) the result; no allocation, no throw.
void computePolicyTorque(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& feedforward_torque,
                         const Eigen::Ref<const Eigen::MatrixXd>& feedback_gain,
                         const Eigen::Ref<const Eigen::VectorXd>& solution_state,
                         const Eigen::Ref<const Eigen::VectorXd>& state, Eigen::Ref<Eigen::VectorXd> state_error,
                         Eigen::Ref<Eigen::VectorXd> torque) noexcept;

class Controller {
 public:
  // Throws std::invalid_argument on bad settings (see ContactOcp, BoxFddpSettings) or null pointers.
  // The controller predicts with a copy of `model`.
  Controller(std::shared_ptr<const Model> model, const ControllerSettings& settings,
             std::shared_ptr<const ReferenceTrajectory> references);

  // One MPC update at time t [s] from the measured state x̃ = (q, v) and the feedback available now
  // (at most one per link: a second one for the same link is rejected as a duplicate).
  const Command& update(double t, const Eigen::Ref<const Eigen::VectorXd>& measured_state, Span<ContactFeedback> feedback) noexcept;
  // The same, offset-free: the OCP predicts with the joint torque `known_torque` d̂ [N m] (nv) added
  // to the command over the whole horizon (ocp/known_joint_torque.hpp), the torque its model does
  // not explain (estimation/disturbance_estimator.hpp), and the safe command is g(q) − d̂, clamped.
  // A d̂ of another size or not finite is a faulty measurement: NonFiniteState.
  const Command& update(double t, const Eigen::Ref<const Eigen::VectorXd>& measured_state, Span<ContactFeedback> feedback,
                        const Eigen::Ref<const Eigen::VectorXd>& known_torque) noexcept;

  // u = u₀ + K₀ (x − x₀) of `command`, clamped to the torque limits: the command between updates
  // (the free computePolicyTorque above). `torque` is resized to nv if it has another size. It uses
  // the controller's scratch: call it from the thread that calls update().
  void computePolicyTorque(const Command& command, const Eigen::Ref<const Eigen::VectorXd>& state,
                           Eigen::VectorXd& torque) const;

  // An identified inertia for moving link k, a payload at the flange say (the controller's own copy
  // of the model; the caller's is untouched): the OCP, the control reference and the safe command
  // predict with it from the next update on. Returns false, and changes nothing, on a bad link or
  // inertia (Model::setLinkInertia). No allocation.
  bool setLinkInertia(int link, const Inertia& inertia) noexcept { return model_->setLinkInertia(link, inertia); }

  const Command& lastCommand() const { return command_; }
  const ContactOcp& ocp() const { return *ocp_; }
  const BoxFddp& solver() const { return *solver_; }
  const Model& model() const { return *model_; }
  const ControllerSettings& settings() const { return settings_; }

 private:
  const Command& solve(double t, const Eigen::Ref<const Eigen::VectorXd>& measured_state, Span<ContactFeedback> feedback,
                       const Eigen::Ref<const Eigen::VectorXd>* known_torque) noexcept;
  void safeCommand(ControllerStatus status);
  bool plausible(const Eigen::Ref<const Eigen::VectorXd>& measured_state) const;
  bool setReferences(double t);
  // `velocity`: the measured q̇ (nv), which tells a sliding contact from a stuck one.
  void ingestFeedback(double t, Span<ContactFeedback> feedback, const Eigen::Ref<const Eigen::VectorXd>& velocity);
  ContactFeedback filtered(double t, const ContactFeedback& feedback);
  // k of the spring: k_env, or estimated along `normal` (unit, world) when estimate_stiffness.
  double springStiffness(const ContactFeedback& feedback, const Eigen::Vector3d& normal, bool running);
  double effectiveMass(int link, const Eigen::Vector3d& point_in_link, const Eigen::Vector3d& normal);
  // The direction the normal force of `feedback` acts in on its link (ContactModelSettings::friction_coefficient);
  // `point_velocity`: the world velocity of the link's point at r̃, by the measured q̇.
  Eigen::Vector3d contactNormal(const ContactFeedback& feedback, const Eigen::Vector3d& point_velocity) const;
  Eigen::Vector3d slidingNormal(const Eigen::Vector3d& force, const Eigen::Vector3d& point_velocity) const;
  SpringContact buildSpring(const ContactFeedback& measured, bool running, const Eigen::Ref<const Eigen::VectorXd>& velocity);
  void prepareWarmStart(double t);

  std::shared_ptr<Model> model_;  // the controller's own copy: setLinkInertia changes it
  ControllerSettings settings_;
  std::shared_ptr<const ReferenceTrajectory> references_;
  std::unique_ptr<ContactOcp> ocp_;
  std::unique_ptr<BoxFddp> solver_;
  Data data_;                          // kinematics at x̃ and gravity torques
  Command command_;
  std::vector<Eigen::VectorXd> xs_guess_, us_guess_;  // T+1 x (nq + nv), T x nv
  Eigen::VectorXd last_accepted_q_;    // nq
  mutable Eigen::VectorXd state_error_;  // nq + nv, scratch of computePolicyTorque: x − x₀
  std::vector<char> link_has_feedback_;  // n+1
  // The force-direction low-pass per link (n+1; [0] unused): its state (world, the low-passed unit
  // vector λ̃/|λ̃|) and when it last ran; it has one while the link has a spring.
  std::vector<Eigen::Vector3d> filtered_direction_;
  std::vector<double> filtered_at_;
  std::vector<double> felt_at_;  // n+1 [s], when each link's spring was last built from feedback
  std::vector<ContactStiffnessEstimator> stiffness_;  // n+1, per link ([0] unused)
  bool mass_factor_current_ = false;                  // data_.mass_matrix_factor is that of M(q̃)
  Eigen::Matrix<double, 3, Eigen::Dynamic> point_jacobian_;  // 3 x n, scratch of effectiveMass
  Eigen::VectorXd joint_normal_;                      // n, scratch: L⁻¹ Jᵀ n
  Eigen::VectorXd previous_q_;                        // n, q̃ of the update before this one
  Data previous_data_;                                // kinematics at previous_q_
  bool has_solution_ = false;
  bool has_accepted_state_ = false;
  double last_update_time_ = 0.0;
};

}  // namespace cfmpc

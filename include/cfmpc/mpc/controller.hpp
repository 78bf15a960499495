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
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/dynamics/detail/cholesky.hpp"
#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/mpc/contact_stiffness_estimator.hpp"
#include "cfmpc/mpc/reference_trajectory.hpp"
#include "cfmpc/ocp/contact_feedback.hpp"
#include "cfmpc/ocp/contact_ocp.hpp"
#include "cfmpc/solver/box_fddp.hpp"

namespace cfmpc {

// How the last solution becomes the next update's guess (its first state is always x̃).
enum class WarmStart {
  // Moved forward by the time elapsed since it was computed, as a fraction of a node, by linear
  // interpolation between nodes: the scenarios' choice (README.md, "Concepts").
  Interpolated,
  // As it was: the MPC protocol of ../shared/reference/benchmark-ocp.md, on which it is also the
  // closer guess (first stopping criterion 4 to 60 times smaller, benchmarks/README.md).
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
  // its spring (eq. 6); 0: none, each estimate as it comes (the paper). Not in the paper. MCP-EP's
  // two-contact force error (2 N RMSE at 0.6 kHz) tilts the flange's 20 N by ~3° per estimate: a
  // torque jitter of ~0.05 N m about the flange axis, which the wrist's 1.4e-4 kg m² and the damping a
  // 25 ms node can command (~I/Δt) turn into ±4 rad/s (docs/notes/soak.md). The magnitude |λ̃| and
  // the point r̃ pass as measured: a lag on the magnitude slows the force loop that the barrier and
  // the regulation close, and one on the point drags the spring across the link when the contact
  // moves (both made the soak's presses harder). A link's filter restarts from the measurement when
  // its contact appears.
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
  SolverFailed,      // the solve ended without a usable iterate: safe command (stays last: status counts are sized by it)
};

inline const char* toString(ControllerStatus status) {
  switch (status) {
    case ControllerStatus::Ok: return "ok";
    case ControllerStatus::FeedbackRejected: return "feedback rejected";
    case ControllerStatus::NonFiniteState: return "non-finite state";
    case ControllerStatus::StateOutOfRange: return "state out of range";
    case ControllerStatus::InvalidReference: return "invalid reference";
    case ControllerStatus::SolverFailed: return "solver failed";
  }
  return "unknown";
}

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

class Controller {
 public:
  // Throws std::invalid_argument on bad settings (see ContactOcp, BoxFddpSettings) or null pointers.
  Controller(std::shared_ptr<const Model> model, const ControllerSettings& settings,
             std::shared_ptr<const ReferenceTrajectory> references);

  // One MPC update at time t [s] from the measured state x̃ = (q, v) and the feedback available now
  // (at most one per link: a second one for the same link is rejected as a duplicate).
  const Command& update(double t, const Eigen::Ref<const Eigen::VectorXd>& measured_state, Span<ContactFeedback> feedback);

  // u = u₀ + K₀ (x − x₀), clamped to the torque limits: the command between updates.
  void feedbackPolicy(const Command& command, const Eigen::Ref<const Eigen::VectorXd>& state, Eigen::VectorXd& torque);

  const Command& lastCommand() const { return command_; }
  const ContactOcp& ocp() const { return *ocp_; }
  const BoxFddp& solver() const { return *solver_; }
  const Model& model() const { return *model_; }
  const ControllerSettings& settings() const { return settings_; }

 private:
  void safeCommand(ControllerStatus status);
  bool plausible(const Eigen::Ref<const Eigen::VectorXd>& measured_state) const;
  bool setReferences(double t);
  void ingestFeedback(double t, Span<ContactFeedback> feedback);
  ContactFeedback filtered(double t, const ContactFeedback& feedback);
  double springStiffness(const ContactFeedback& feedback, bool running);
  double effectiveMass(int link, const Eigen::Vector3d& point_in_link, const Eigen::Vector3d& normal);
  void prepareWarmStart(double t);

  std::shared_ptr<const Model> model_;
  ControllerSettings settings_;
  std::shared_ptr<const ReferenceTrajectory> references_;
  std::unique_ptr<ContactOcp> ocp_;
  std::unique_ptr<BoxFddp> solver_;
  Data data_;                          // kinematics at x̃ and gravity torques
  Command command_;
  std::vector<Eigen::VectorXd> xs_guess_, us_guess_;  // T+1 x 2n, T x n
  Eigen::VectorXd last_accepted_q_;      // n
  Eigen::VectorXd state_error_;        // 2n, x − x₀ in the feedback policy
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

inline Controller::Controller(std::shared_ptr<const Model> model, const ControllerSettings& settings,
                              std::shared_ptr<const ReferenceTrajectory> references)
    : model_(std::move(model)),
      settings_(settings),
      references_(std::move(references)),
      data_(model_ ? *model_ : throw std::invalid_argument("Controller: null model")),
      command_(model_->nv()),
      last_accepted_q_(Eigen::VectorXd::Zero(model_->nq())),
      state_error_(Eigen::VectorXd::Zero(2 * model_->nv())),
      link_has_feedback_(static_cast<size_t>(model_->nq()) + 1, 0),
      filtered_direction_(static_cast<size_t>(model_->nq()) + 1, Eigen::Vector3d::UnitZ()),
      filtered_at_(static_cast<size_t>(model_->nq()) + 1, 0.0),
      felt_at_(static_cast<size_t>(model_->nq()) + 1, 0.0),
      stiffness_(static_cast<size_t>(model_->nq()) + 1),
      point_jacobian_(3, model_->nv()),
      joint_normal_(model_->nv()),
      previous_q_(Eigen::VectorXd::Zero(model_->nq())),
      previous_data_(*model_) {
  if (!references_) throw std::invalid_argument("Controller: null reference trajectory");
  if (!(settings_.position_margin >= 0.0))
    throw std::invalid_argument("Controller: position_margin must be >= 0 rad (inf: no check), got " +
                                std::to_string(settings_.position_margin));
  if (!(settings_.velocity_factor > 0.0))
    throw std::invalid_argument("Controller: velocity_factor must be > 0 (inf: no check), got " +
                                std::to_string(settings_.velocity_factor));
  if (!(settings_.force_direction_time_constant >= 0.0) || !std::isfinite(settings_.force_direction_time_constant))
    throw std::invalid_argument("Controller: force_direction_time_constant must be finite and >= 0 s (0: no filter), got " +
                                std::to_string(settings_.force_direction_time_constant));
  if (!(settings_.environment_stiffness > 0.0) || !std::isfinite(settings_.environment_stiffness))
    throw std::invalid_argument("Controller: environment stiffness k_env must be positive and finite, got " +
                                std::to_string(settings_.environment_stiffness));
  const ContactModelSettings& cm = settings_.contact_model;
  if (!(cm.smoothing_force >= 0.0) || !std::isfinite(cm.smoothing_force))
    throw std::invalid_argument("Controller: contact_model.smoothing_force must be finite and >= 0 N (0: the paper's spring), got " +
                                std::to_string(cm.smoothing_force));
  if (!(cm.persistence >= 0.0) || !std::isfinite(cm.persistence))
    throw std::invalid_argument("Controller: contact_model.persistence must be finite and >= 0 s, got " +
                                std::to_string(cm.persistence));
  if (cm.persistence > 0.0 && cm.smoothing_force == 0.0)
    throw std::invalid_argument("Controller: contact_model.persistence = " + std::to_string(cm.persistence) +
                                " s needs one-sided springs (contact_model.smoothing_force > 0): the paper's spring would "
                                "pull back a link that has left its contact");
  if (!(cm.prior_force > 0.0) || !std::isfinite(cm.prior_force))
    throw std::invalid_argument("Controller: contact_model.prior_force must be finite and > 0 N, got " +
                                std::to_string(cm.prior_force));
  if (!(cm.maximum_step_frequency > 0.0) || !std::isfinite(cm.maximum_step_frequency))
    throw std::invalid_argument("Controller: contact_model.maximum_step_frequency must be finite and > 0, got " +
                                std::to_string(cm.maximum_step_frequency));
  ocp_ = std::make_unique<ContactOcp>(model_, settings_.ocp);
  solver_ = std::make_unique<BoxFddp>(ocp_->problem(), settings_.solver);
  const int n = model_->nv();
  xs_guess_.assign(static_cast<size_t>(ocp_->horizon()) + 1, Eigen::VectorXd::Zero(2 * n));
  us_guess_.assign(static_cast<size_t>(ocp_->horizon()), Eigen::VectorXd::Zero(n));
}

inline void Controller::safeCommand(ControllerStatus status) {
  gravityTorque(*model_, data_, last_accepted_q_);
  command_.torque = data_.gravity_torque.cwiseMax(-model_->effortLimit()).cwiseMin(model_->effortLimit());
  command_.feedback_gain.setZero();
  command_.state.head(model_->nq()) = last_accepted_q_;
  command_.state.tail(model_->nv()).setZero();
  command_.status = status;
  has_solution_ = false;  // the next good update starts cold
}

inline bool Controller::setReferences(double t) {
  const double dt = ocp_->settings().time_step;
  for (int k = 0; k <= ocp_->horizon(); ++k) {
    const Reference r = references_->at(t + k * dt);
    if (!r.position.allFinite() || !r.contact_force.allFinite() || !r.orientation.allFinite() ||
        !(r.orientation.transpose() * r.orientation).isIdentity(1e-9) || r.orientation.determinant() < 0.0)
      return false;
    ocp_->setPositionReference(k, r.position);
    ocp_->setOrientationReference(k, r.orientation);
    ocp_->setDesiredContactForce(k, r.contact_force);
  }
  return true;
}

inline ContactFeedback Controller::filtered(double t, const ContactFeedback& feedback) {
  const double tau = settings_.force_direction_time_constant;
  if (tau == 0.0) return feedback;  // the paper: each estimate as it comes
  const auto link = static_cast<size_t>(feedback.link);
  const double magnitude = feedback.force.norm();  // ≥ minimum_force > 0: the feedback was accepted
  const Eigen::Vector3d direction = feedback.force / magnitude;
  Eigen::Vector3d& mean = filtered_direction_[link];
  // The filter lives as long as the link's spring: a link without one (a new contact, or one that
  // was freed) starts from this measurement. α = 1 − e^(−Δt/τ_f) is the exact discretization of
  // the low-pass for feedback held over Δt. The state is the low-passed unit vector, not
  // renormalized, so that a turning force turns it.
  const bool running = ocp_->contacts().isActive(feedback.link);
  const double alpha = running ? 1.0 - std::exp(-std::max(0.0, t - filtered_at_[link]) / tau) : 1.0;
  mean += alpha * (direction - mean);
  double length = mean.norm();
  // A mean shorter than ½ is of directions that disagree (a reversal, say): restart from this one.
  if (length < 0.5) {
    mean = direction;
    length = 1.0;
  }
  filtered_at_[link] = t;
  ContactFeedback out = feedback;
  out.force = (magnitude / length) * mean;
  return out;
}

inline double Controller::effectiveMass(int link, const Eigen::Vector3d& point_in_link, const Eigen::Vector3d& normal) {
  if (!mass_factor_current_) {
    crba(*model_, data_, last_accepted_q_);
    mass_factor_current_ = detail::choleskyFactor(data_.M, data_.mass_matrix_factor);
    if (!mass_factor_current_) return 0.0;  // M(q̃) not positive definite: no bound beyond k_env
  }
  // 1/m_eff = nᵀ J M⁻¹ Jᵀ n = ‖L⁻¹ Jᵀ n‖².
  pointJacobian(data_, link, point_in_link, point_jacobian_);
  joint_normal_.noalias() = point_jacobian_.transpose() * normal;
  detail::choleskyForwardSolveInPlace(data_.mass_matrix_factor, joint_normal_);
  return 1.0 / joint_normal_.squaredNorm();
}

inline double Controller::springStiffness(const ContactFeedback& feedback, bool running) {
  const double k_env = settings_.environment_stiffness;
  const ContactModelSettings& cm = settings_.contact_model;
  if (!cm.estimate_stiffness) return k_env;
  ContactStiffnessEstimator& e = stiffness_[static_cast<size_t>(feedback.link)];
  const Transform& placement = data_.link_placement[static_cast<size_t>(feedback.link)];
  if (!running) {
    // The episode's first sample says where the point was, and that it felt nothing, at the last
    // update: an impact, whose force appears at once, is known as stiff from its first report on.
    e.restart(placement.inverse().act(feedback.point), feedback.force.normalized());
    forwardKinematics(*model_, previous_data_, previous_q_);
    e.add(pointPosition(previous_data_, feedback.link, e.anchor()), Eigen::Vector3d::Zero());
  }
  e.add(pointPosition(data_, feedback.link, e.anchor()), feedback.force);
  const double omega = cm.maximum_step_frequency / ocp_->settings().time_step;
  const double highest = std::max(k_env, effectiveMass(feedback.link, e.anchor(), e.normal()) * omega * omega);
  return e.stiffness(k_env, cm.prior_force, k_env, highest);
}

inline void Controller::ingestFeedback(double t, Span<ContactFeedback> feedback) {
  ContactSet& set = ocp_->contacts();
  const int n = model_->nq();
  std::fill(command_.feedback_status.begin(), command_.feedback_status.end(), ContactFeedbackStatus::Accepted);
  command_.rejected_feedback = 0;
  // Links that sent nothing are free once their spring's persistence has run out (at once in the
  // paper); a link whose feedback is rejected keeps its last spring, since a faulty estimate says
  // nothing about whether the contact has ended.
  std::fill(link_has_feedback_.begin(), link_has_feedback_.end(), 0);
  mass_factor_current_ = false;
  for (const ContactFeedback& f : feedback) {
    ContactFeedbackStatus status = checkContactFeedback(*model_, data_, f, settings_.feedback_limits);
    if (status == ContactFeedbackStatus::UnknownLink) {
      // No link to file it under: slot 0, unused otherwise, says that some feedback named none.
      command_.feedback_status[0] = ContactFeedbackStatus::UnknownLink;
      ++command_.rejected_feedback;
      continue;
    }
    const auto link = static_cast<size_t>(f.link);
    if (link_has_feedback_[link]) status = ContactFeedbackStatus::DuplicateLink;
    link_has_feedback_[link] = 1;
    command_.feedback_status[link] = status;
    if (status == ContactFeedbackStatus::DuplicateLink) {
      ++command_.rejected_feedback;
      continue;
    }
    if (status == ContactFeedbackStatus::Accepted) {
      if (settings_.use_contact_feedback) {
        const bool running = set.isActive(f.link);
        const ContactFeedback measured = filtered(t, f);
        set.set(SpringContact::fromFeedback(measured, data_.link_placement[link], springStiffness(measured, running),
                                            settings_.contact_model.smoothing_force));
        felt_at_[link] = t;
      }
    } else if (status == ContactFeedbackStatus::BelowForceThreshold) {
      // Too weak to orient a spring: as if none was felt; a persisting spring stays (the loop below).
      if (settings_.contact_model.persistence == 0.0) set.clear(f.link);
    } else {
      ++command_.rejected_feedback;
    }
  }
  const double persistence = settings_.contact_model.persistence;
  for (int link = 1; link <= n; ++link) {
    const auto l = static_cast<size_t>(link);
    const bool felt = link_has_feedback_[l] && command_.feedback_status[l] != ContactFeedbackStatus::BelowForceThreshold;
    // Time that went back (a restart) ends a persistence as well.
    const double since = t - felt_at_[l];
    if (!felt && !(persistence > 0.0 && since >= 0.0 && since <= persistence)) set.clear(link);
  }
  command_.active_contacts = set.size();
}

inline void Controller::prepareWarmStart(double t) {
  const int T = ocp_->horizon();
  const int n = model_->nq();
  if (!has_solution_) {
    // Cold start: hold the measured state, gravity compensation as the control.
    gravityTorque(*model_, data_, xs_guess_[0].head(n));
    for (int k = 1; k <= T; ++k) xs_guess_[static_cast<size_t>(k)] = xs_guess_[0];
    for (int k = 0; k < T; ++k)
      us_guess_[static_cast<size_t>(k)] = data_.gravity_torque.cwiseMax(-model_->effortLimit()).cwiseMin(model_->effortLimit());
    return;
  }
  // Interpolated: moved forward by the elapsed time as a fraction of a node (1 ms of 25 ms between
  // updates); PreviousSolution, or no time elapsed: copied as it is. The last node has no successor
  // and keeps its value.
  const double fraction = settings_.warm_start == WarmStart::PreviousSolution
                              ? 0.0
                              : std::clamp((t - last_update_time_) / ocp_->settings().time_step, 0.0, 1.0);
  const auto moveForward = [fraction](const std::vector<Eigen::VectorXd>& from, std::vector<Eigen::VectorXd>& to,
                                      size_t first) {
    for (size_t K = first; K < from.size(); ++K) {
      if (fraction > 0.0 && K + 1 < from.size())
        to[K] = (1.0 - fraction) * from[K] + fraction * from[K + 1];
      else
        to[K] = from[K];
    }
  };
  moveForward(solver_->xs(), xs_guess_, 1);  // xs_guess_[0] is x̃
  moveForward(solver_->us(), us_guess_, 0);
}

inline bool Controller::plausible(const Eigen::Ref<const Eigen::VectorXd>& measured_state) const {
  const int n = model_->nq();
  const auto q = measured_state.head(n).array();
  const auto v = measured_state.tail(n).array();
  // Infinite limits (continuous joints, no velocity limit) pass whatever the margin.
  return (q >= model_->positionLower().array() - settings_.position_margin).all() &&
         (q <= model_->positionUpper().array() + settings_.position_margin).all() &&
         (v.abs() <= settings_.velocity_factor * model_->velocityLimit().array()).all();
}

inline const Command& Controller::update(double t, const Eigen::Ref<const Eigen::VectorXd>& measured_state,
                                         Span<ContactFeedback> feedback) {
  const auto start = std::chrono::steady_clock::now();
  const int n = model_->nq();
  const auto finish = [&](ControllerStatus status) -> const Command& {
    if (status != ControllerStatus::Ok && status != ControllerStatus::FeedbackRejected) safeCommand(status);
    command_.status = status;
    command_.solve_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return command_;
  };
  // Zero until a solve runs, so that a fault returned before the solve does not report the last
  // solve's iterations (solver_status and cost, which have no "not run" value, stay the last solve's).
  command_.iterations = 0;
  if (measured_state.size() != 2 * n || !measured_state.allFinite() || !std::isfinite(t))
    return finish(ControllerStatus::NonFiniteState);
  if (!plausible(measured_state)) return finish(ControllerStatus::StateOutOfRange);
  if (has_accepted_state_) previous_q_ = last_accepted_q_;
  else previous_q_ = measured_state.head(n);
  has_accepted_state_ = true;
  last_accepted_q_ = measured_state.head(n);
  forwardKinematics(*model_, data_, measured_state.head(n));
  ingestFeedback(t, feedback);
  if (!setReferences(t)) return finish(ControllerStatus::InvalidReference);

  ocp_->problem().setInitialState(measured_state);
  xs_guess_[0] = measured_state;
  prepareWarmStart(t);
  const BoxFddpResult& result = solver_->solve(xs_guess_, us_guess_);
  command_.solver_status = result.status;
  command_.iterations = result.iterations;
  command_.cost = result.cost;
  const bool usable = (result.status == SolverStatus::Converged || result.status == SolverStatus::MaxIterations ||
                       result.status == SolverStatus::TimeBudget) &&
                      solver_->us()[0].allFinite() && solver_->feedbackGains()[0].allFinite();
  if (!usable) return finish(ControllerStatus::SolverFailed);
  command_.torque = solver_->us()[0].cwiseMax(-model_->effortLimit()).cwiseMin(model_->effortLimit());
  command_.feedback_gain = solver_->feedbackGains()[0];
  command_.state = solver_->xs()[0];
  has_solution_ = true;
  last_update_time_ = t;
  return finish(command_.rejected_feedback > 0 ? ControllerStatus::FeedbackRejected : ControllerStatus::Ok);
}

inline void Controller::feedbackPolicy(const Command& command, const Eigen::Ref<const Eigen::VectorXd>& state,
                                       Eigen::VectorXd& torque) {
  torque = command.torque;
  if (state.allFinite()) {
    state_error_ = state - command.state;
    torque.noalias() += command.feedback_gain * state_error_;
  }
  torque = torque.cwiseMax(-model_->effortLimit()).cwiseMin(model_->effortLimit());
}

}  // namespace cfmpc

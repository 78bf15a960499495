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

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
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

struct ControllerSettings {
  ContactOcpSettings ocp;
  BoxFddpSettings solver;                // max_iterations is the per-update budget
  double environment_stiffness = 3500.0;  // k_env [N/m] of every spring built from feedback (§IV-A.2)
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
  bool has_solution_ = false;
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
      filtered_at_(static_cast<size_t>(model_->nq()) + 1, 0.0) {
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

inline void Controller::ingestFeedback(double t, Span<ContactFeedback> feedback) {
  ContactSet& set = ocp_->contacts();
  const int n = model_->nq();
  std::fill(command_.feedback_status.begin(), command_.feedback_status.end(), ContactFeedbackStatus::Accepted);
  command_.rejected_feedback = 0;
  // Links that sent nothing are free; a link whose feedback is rejected keeps its last spring, since a
  // faulty estimate says nothing about whether the contact has ended.
  std::fill(link_has_feedback_.begin(), link_has_feedback_.end(), 0);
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
      if (settings_.use_contact_feedback)
        set.set(SpringContact::fromFeedback(filtered(t, f), data_.link_placement[link], settings_.environment_stiffness));
    } else if (status == ContactFeedbackStatus::BelowForceThreshold) {
      set.clear(f.link);
    } else {
      ++command_.rejected_feedback;
    }
  }
  for (int link = 1; link <= n; ++link)
    if (!link_has_feedback_[static_cast<size_t>(link)]) set.clear(link);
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

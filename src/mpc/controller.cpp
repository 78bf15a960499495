// See cfmpc/mpc/controller.hpp.

#include "cfmpc/mpc/controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/dynamics/cholesky.hpp"
#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/spatial/rotation.hpp"
#include "cfmpc/model/effort_limits.hpp"

namespace cfmpc {

void computePolicyTorque(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& feedforward_torque,
                         const Eigen::Ref<const Eigen::MatrixXd>& feedback_gain,
                         const Eigen::Ref<const Eigen::VectorXd>& solution_state,
                         const Eigen::Ref<const Eigen::VectorXd>& state, Eigen::Ref<Eigen::VectorXd> state_error,
                         Eigen::Ref<Eigen::VectorXd> torque) noexcept {
  torque = feedforward_torque;
  if (state.allFinite()) {
    state_error = state - solution_state;
    torque.noalias() += feedback_gain * state_error;
  }
  clampToEffortLimits(model, torque, torque);
}

Controller::Controller(std::shared_ptr<const Model> model, const ControllerSettings& settings,
                       std::shared_ptr<const ReferenceTrajectory> references)
    : model_(model ? std::make_shared<Model>(*model) : nullptr),
      settings_(settings),
      references_(std::move(references)),
      data_(model_ ? *model_ : throw std::invalid_argument("Controller: null model")),
      command_(model_->nv()),
      last_accepted_q_(Eigen::VectorXd::Zero(model_->nq())),
      state_error_(Eigen::VectorXd::Zero(model_->nq() + model_->nv())),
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
  if (!(cm.friction_coefficient >= 0.0) || !std::isfinite(cm.friction_coefficient))
    throw std::invalid_argument("Controller: contact_model.friction_coefficient must be finite and >= 0 (0: normal-only springs), got " +
                                std::to_string(cm.friction_coefficient));
  if (cm.friction_coefficient > 0.0 && cm.smoothing_force == 0.0)
    throw std::invalid_argument("Controller: contact_model.friction_coefficient = " + std::to_string(cm.friction_coefficient) +
                                " needs one-sided springs (contact_model.smoothing_force > 0): the friction cone μ λ_n needs a "
                                "normal force that stays positive");
  if (!(cm.tangential_stiffness_ratio > 0.0) || !std::isfinite(cm.tangential_stiffness_ratio))
    throw std::invalid_argument("Controller: contact_model.tangential_stiffness_ratio must be finite and > 0, got " +
                                std::to_string(cm.tangential_stiffness_ratio));
  if (!(cm.sliding_speed >= 0.0) || !std::isfinite(cm.sliding_speed))
    throw std::invalid_argument("Controller: contact_model.sliding_speed must be finite and >= 0 m/s, got " +
                                std::to_string(cm.sliding_speed));
  if (!(cm.maximum_stick_ratio > 0.0 && cm.maximum_stick_ratio < 1.0))
    throw std::invalid_argument("Controller: contact_model.maximum_stick_ratio must be in (0, 1), got " +
                                std::to_string(cm.maximum_stick_ratio));
  ocp_ = std::make_unique<ContactOcp>(model_, settings_.ocp);
  solver_ = std::make_unique<BoxFddp>(ocp_->problem(), settings_.solver);
  xs_guess_.assign(static_cast<size_t>(ocp_->horizon()) + 1, Eigen::VectorXd::Zero(model_->nq() + model_->nv()));
  us_guess_.assign(static_cast<size_t>(ocp_->horizon()), Eigen::VectorXd::Zero(model_->nv()));
}

void Controller::safeCommand(ControllerStatus status) {
  gravityTorque(*model_, data_, last_accepted_q_);
  if (const Eigen::VectorXd* known = ocp_->knownJointTorque().ifActive()) data_.gravity_torque -= *known;
  clampToEffortLimits(*model_, data_.gravity_torque, command_.torque);
  command_.feedback_gain.setZero();
  command_.state.head(model_->nq()) = last_accepted_q_;
  command_.state.tail(model_->nv()).setZero();
  command_.status = status;
  has_solution_ = false;  // the next good update starts cold
}

bool Controller::setReferences(double t) {
  const double dt = ocp_->settings().time_step;
  for (int k = 0; k <= ocp_->horizon(); ++k) {
    const Reference r = references_->at(t + k * dt);
    if (!r.position.allFinite() || !r.contact_force.allFinite() || !isRotation(r.orientation))
      return false;
    ocp_->setPositionReference(k, r.position);
    ocp_->setOrientationReference(k, r.orientation);
    ocp_->setDesiredContactForce(k, r.contact_force);
  }
  return true;
}

ContactFeedback Controller::filtered(double t, const ContactFeedback& feedback) {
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

double Controller::effectiveMass(int link, const Eigen::Vector3d& point_in_link, const Eigen::Vector3d& normal) {
  if (!mass_factor_current_) {
    crba(*model_, data_, last_accepted_q_);
    mass_factor_current_ = choleskyFactor(data_.M, data_.mass_matrix_factor);
    if (!mass_factor_current_) return 0.0;  // M(q̃) not positive definite: no bound beyond k_env
  }
  // 1/m_eff = nᵀ J M⁻¹ Jᵀ n = ‖L⁻¹ Jᵀ n‖².
  pointJacobian(data_, link, point_in_link, point_jacobian_);
  joint_normal_.noalias() = point_jacobian_.transpose() * normal;
  choleskyForwardSolveInPlace(data_.mass_matrix_factor, joint_normal_);
  return 1.0 / joint_normal_.squaredNorm();
}

double Controller::springStiffness(const ContactFeedback& feedback, const Eigen::Vector3d& normal, bool running) {
  const double k_env = settings_.environment_stiffness;
  const ContactModelSettings& cm = settings_.contact_model;
  if (!cm.estimate_stiffness) return k_env;
  ContactStiffnessEstimator& e = stiffness_[static_cast<size_t>(feedback.link)];
  const Transform& placement = data_.link_placement[static_cast<size_t>(feedback.link)];
  if (!running) {
    // The episode's first sample says where the point was, and that it felt nothing, at the last
    // update: an impact, whose force appears at once, is known as stiff from its first report on.
    e.restart(placement.inverse().act(feedback.point), normal);
    forwardKinematics(*model_, previous_data_, previous_q_);
    e.add(pointPosition(previous_data_, feedback.link, e.anchor()), Eigen::Vector3d::Zero());
  }
  e.add(pointPosition(data_, feedback.link, e.anchor()), feedback.force);
  const double omega = cm.maximum_step_frequency / ocp_->settings().time_step;
  const double highest = std::max(k_env, effectiveMass(feedback.link, e.anchor(), e.normal()) * omega * omega);
  return e.stiffness(k_env, cm.prior_force, k_env, highest);
}

// Friction's 60° (ContactModelSettings::friction_coefficient): cos 60°.
constexpr double kMinimumNormalShare = 0.5;
// The surface normal at r̃ is that of a smooth patch only if it holds around r̃: at probes this far
// [m] along the surface it turns by less than 30° (cos 30°). At an edge of the link's shapes (a
// flange's rim) the nearest face flips with the estimate's millimetres of noise, and the force says
// more about the normal than the geometry does.
constexpr double kEdgeProbeDistance = 0.005;
constexpr double kMinimumSmoothNormalShare = 0.866;

// Where the link's shapes cannot tell the normal, a sliding point can: it moves in the surface's plane
// and kinetic friction opposes that motion (Coulomb: λ̃ = λ_n (n − μ v̂)), so n is λ̃ less its part
// along v̂. λ̃ along the motion is no kinetic friction (a moving surface, a push): then λ̃'s direction.
Eigen::Vector3d Controller::slidingNormal(const Eigen::Vector3d& force, const Eigen::Vector3d& point_velocity) const {
  const Eigen::Vector3d along_force = force.normalized();
  const double speed = point_velocity.norm();
  if (speed <= settings_.contact_model.sliding_speed) return along_force;
  const Eigen::Vector3d motion = point_velocity / speed;
  if (along_force.dot(motion) >= 0.0) return along_force;
  const Eigen::Vector3d normal = (along_force - along_force.dot(motion) * motion).normalized();
  return normal.dot(along_force) >= kMinimumNormalShare ? normal : along_force;
}

Eigen::Vector3d Controller::contactNormal(const ContactFeedback& feedback, const Eigen::Vector3d& point_velocity) const {
  const Eigen::Vector3d along_force = feedback.force.normalized();
  const std::vector<CollisionShape>& shapes = model_->link(feedback.link).collision_shapes;
  if (shapes.empty()) return slidingNormal(feedback.force, point_velocity);
  const Transform& placement = data_.link_placement[static_cast<size_t>(feedback.link)];
  const SurfacePoint surface = nearestUnionSurfacePoint(shapes, placement.inverse().act(feedback.point));
  const Eigen::Vector3d tangent = surface.outward_normal.unitOrthogonal();
  const Eigen::Vector3d bitangent = surface.outward_normal.cross(tangent);
  const Eigen::Vector3d probes[] = {tangent, -tangent, bitangent, -bitangent};
  for (const Eigen::Vector3d& probe : probes) {
    const SurfacePoint near = nearestUnionSurfacePoint(shapes, surface.point + kEdgeProbeDistance * probe);
    if (near.outward_normal.dot(surface.outward_normal) < kMinimumSmoothNormalShare)
      return slidingNormal(feedback.force, point_velocity);
  }
  const Eigen::Vector3d inward = -(placement.rotation * surface.outward_normal);
  return inward.dot(along_force) >= kMinimumNormalShare ? inward : slidingNormal(feedback.force, point_velocity);
}

SpringContact Controller::buildSpring(const ContactFeedback& measured, bool running,
                                        const Eigen::Ref<const Eigen::VectorXd>& velocity) {
  const ContactModelSettings& cm = settings_.contact_model;
  const Transform& placement = data_.link_placement[static_cast<size_t>(measured.link)];
  if (cm.friction_coefficient == 0.0)
    return SpringContact::fromFeedback(measured, placement, springStiffness(measured, measured.force.normalized(), running),
                                       cm.smoothing_force);
  pointJacobian(data_, measured.link, placement.inverse().act(measured.point), point_jacobian_);
  const Eigen::Vector3d point_velocity = point_jacobian_ * velocity;
  const Eigen::Vector3d normal = contactNormal(measured, point_velocity);
  const double k = springStiffness(measured, normal, running);
  if ((point_velocity - normal.dot(point_velocity) * normal).norm() > cm.sliding_speed)
    return SpringContact::sliding(measured, placement, normal, k, cm.smoothing_force);
  return SpringContact::withFriction(measured, placement, normal, k, cm.smoothing_force, cm.tangential_stiffness_ratio * k,
                                     cm.friction_coefficient, cm.maximum_stick_ratio);
}

void Controller::ingestFeedback(double t, Span<ContactFeedback> feedback, const Eigen::Ref<const Eigen::VectorXd>& velocity) {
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
        set.set(buildSpring(measured, running, velocity));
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

void Controller::prepareWarmStart(double t) {
  const int T = ocp_->horizon();
  if (!has_solution_) {
    // Cold start: hold the measured state, gravity compensation as the control.
    gravityTorque(*model_, data_, xs_guess_[0].head(model_->nq()));
    for (int k = 1; k <= T; ++k) xs_guess_[static_cast<size_t>(k)] = xs_guess_[0];
    for (int k = 0; k < T; ++k) clampToEffortLimits(*model_, data_.gravity_torque, us_guess_[static_cast<size_t>(k)]);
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

bool Controller::plausible(const Eigen::Ref<const Eigen::VectorXd>& measured_state) const {
  const auto q = measured_state.head(model_->nq()).array();
  const auto v = measured_state.tail(model_->nv()).array();
  // Infinite limits (continuous joints, no velocity limit) pass whatever the margin.
  return (q >= model_->positionLower().array() - settings_.position_margin).all() &&
         (q <= model_->positionUpper().array() + settings_.position_margin).all() &&
         (v.abs() <= settings_.velocity_factor * model_->velocityLimit().array()).all();
}

const Command& Controller::update(double t, const Eigen::Ref<const Eigen::VectorXd>& measured_state,
                                  Span<ContactFeedback> feedback) noexcept {
  return solve(t, measured_state, feedback, nullptr);
}

const Command& Controller::update(double t, const Eigen::Ref<const Eigen::VectorXd>& measured_state,
                                  Span<ContactFeedback> feedback,
                                  const Eigen::Ref<const Eigen::VectorXd>& known_torque) noexcept {
  return solve(t, measured_state, feedback, &known_torque);
}

const Command& Controller::solve(double t, const Eigen::Ref<const Eigen::VectorXd>& measured_state,
                                 Span<ContactFeedback> feedback,
                                 const Eigen::Ref<const Eigen::VectorXd>* known_torque) noexcept {
  const auto start = std::chrono::steady_clock::now();
  const int nq = model_->nq();
  const auto finish = [&](ControllerStatus status) -> const Command& {
    if (status != ControllerStatus::Ok && status != ControllerStatus::FeedbackRejected) safeCommand(status);
    command_.status = status;
    command_.solve_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return command_;
  };
  // Zero until a solve runs, so that a fault returned before the solve does not report the last
  // solve's iterations (solver_status and cost, which have no "not run" value, stay the last solve's).
  command_.iterations = 0;
  if (measured_state.size() != nq + model_->nv() || !measured_state.allFinite() || !std::isfinite(t))
    return finish(ControllerStatus::NonFiniteState);
  if (known_torque == nullptr) {
    ocp_->knownJointTorque().clear();
  } else if (!ocp_->knownJointTorque().set(*known_torque)) {
    return finish(ControllerStatus::NonFiniteState);
  }
  if (!plausible(measured_state)) return finish(ControllerStatus::StateOutOfRange);
  if (has_accepted_state_) previous_q_ = last_accepted_q_;
  else previous_q_ = measured_state.head(nq);
  has_accepted_state_ = true;
  last_accepted_q_ = measured_state.head(nq);
  forwardKinematics(*model_, data_, measured_state.head(nq));
  ingestFeedback(t, feedback, measured_state.tail(model_->nv()));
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
  clampToEffortLimits(*model_, solver_->us()[0], command_.torque);
  command_.feedback_gain = solver_->feedbackGains()[0];
  command_.state = solver_->xs()[0];
  has_solution_ = true;
  last_update_time_ = t;
  return finish(command_.rejected_feedback > 0 ? ControllerStatus::FeedbackRejected : ControllerStatus::Ok);
}

void Controller::computePolicyTorque(const Command& command, const Eigen::Ref<const Eigen::VectorXd>& state,
                                     Eigen::VectorXd& torque) const {
  torque.resize(command.torque.size());
  cfmpc::computePolicyTorque(*model_, command.torque, command.feedback_gain, command.state, state, state_error_, torque);
}

const char* toString(ControllerStatus status) {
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

}  // namespace cfmpc

// See cfmpc/estimation/proprioceptive_contact_estimator.hpp.

#include "cfmpc/estimation/proprioceptive_contact_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cfmpc/dynamics/kinematics.hpp"

namespace cfmpc {

namespace {

void require(bool ok, const char* setting, double value, const char* expected) {
  if (!ok)
    throw std::invalid_argument(std::string("ProprioceptiveContactEstimatorSettings.") + setting + " = " +
                                std::to_string(value) + ", expected " + expected);
}

}  // namespace

ProprioceptiveContactEstimator::ProprioceptiveContactEstimator(const Model& model,
                                                               const ProprioceptiveContactEstimatorSettings& settings)
    : settings_(settings), model_(model), data_(model_) {
  const ProprioceptiveContactEstimatorSettings& s = settings_;
  const auto nonNegative = [](double x) { return std::isfinite(x) && x >= 0.0; };
  require(nonNegative(s.position_noise), "position_noise", s.position_noise, "finite and >= 0 rad");
  require(nonNegative(s.velocity_noise), "velocity_noise", s.velocity_noise, "finite and >= 0 rad/s");
  require(nonNegative(s.torque_noise), "torque_noise", s.torque_noise, "finite and >= 0 N m");
  require(nonNegative(s.residual_floor), "residual_floor", s.residual_floor, "finite and >= 0 N m");
  require(!(s.residual_floor == 0.0 && s.velocity_noise == 0.0 && s.torque_noise == 0.0), "residual_floor", 0.0,
          "> 0 N m when the sensors have no noise (the residual's σ would be 0)");
  if (s.base_sensor) {
    require(nonNegative(s.base_force_noise), "base_force_noise", s.base_force_noise, "finite and >= 0 N");
    require(nonNegative(s.base_moment_noise), "base_moment_noise", s.base_moment_noise, "finite and >= 0 N m");
    require(nonNegative(s.base_force_floor), "base_force_floor", s.base_force_floor, "finite and >= 0 N");
    require(nonNegative(s.base_moment_floor), "base_moment_floor", s.base_moment_floor, "finite and >= 0 N m");
    require(!(s.base_force_floor == 0.0 && s.base_force_noise == 0.0), "base_force_floor", 0.0,
            "> 0 N when the base sensor has no noise (the base force's σ could be 0)");
    require(!(s.base_moment_floor == 0.0 && s.base_moment_noise == 0.0), "base_moment_floor", 0.0,
            "> 0 N m when the base sensor has no noise (the base moment's σ could be 0)");
  }
  // A load-data determination's estimate, where its torque is significant at one of its poses, is
  // the observers' model: the payload's inertia as well as its weight, the same model the controller
  // is handed (the tare then has only the remaining offset to take).
  Model observed = model;
  if (!s.gravity.links.empty() && !s.gravity.calibration.empty()) {
    GravityParameterEstimator calibration(model, s.gravity);
    bool calibrated = false;
    for (const GravitySample& sample : s.gravity.calibration) calibrated |= calibration.significantAt(sample.q, 3.0);
    if (calibrated) setIdentifiedInertias(model, s.gravity, calibration.parameters(), observed);
  }
  observer_ = std::make_unique<MomentumObserver>(observed, s.observer);
  if (s.base_sensor) base_observer_ = std::make_unique<BaseWrenchObserver>(observed, s.observer);
  // After the observer, which has checked its gain and period.
  const double shortest = s.observerSettleTime() + s.observer.sample_period;
  require(std::isfinite(s.tare_time) && (s.tare_time == 0.0 || s.tare_time >= shortest), "tare_time", s.tare_time,
          ("0 or >= 5/observer.gain + one sample period = " + std::to_string(shortest) + " s").c_str());
  localizer_ = std::make_unique<ContactParticleFilter>(model, s.localizer);
  if (!s.gravity.links.empty() && s.gravity.calibration.empty())
    gravity_ = std::make_unique<GravityParameterEstimator>(model, s.gravity);
  const int nq = model.nq(), nv = model.nv();
  q_ = tare_q_ = Eigen::VectorXd::Zero(nq);
  residual_sigma_ = tare_ = corrected_ = Eigen::VectorXd::Zero(nv);
  gravity_at_tare_ = gravity_error_ = Eigen::VectorXd::Zero(nv);
  base_rows_.joint_coupling = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, nv);
  inertia_factor_ = Eigen::LLT<Eigen::MatrixXd>(nv);
  reset();
}

void ProprioceptiveContactEstimator::reset() {
  observing_ = false;
  tared_ = false;
  localized_ = false;
  contact_count_ = 0;
  localizer_->reset();
}

Span<ContactFeedback> ProprioceptiveContactEstimator::contacts() const {
  return contact_count_ > 0 ? localizer_->contacts() : Span<ContactFeedback>();
}

Vector6d ProprioceptiveContactEstimator::weightError(const Eigen::VectorXd& q) noexcept {
  // The weight of the identified errors (Δm_k, Δh_k in link k's frame): (Σ Δm_k g; Σ (p_k Δm_k + R_k Δh_k) × g).
  forwardKinematics(model_, data_, q);
  const Eigen::VectorXd& phi = gravity_->parameters();
  double mass = 0.0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < settings_.gravity.links.size(); ++i) {
    const Transform& placement = data_.link_placement[static_cast<size_t>(settings_.gravity.links[i])];
    const double dm = phi(static_cast<Eigen::Index>(4 * i));
    mass += dm;
    first_moment += dm * placement.translation + placement.rotation * phi.segment<3>(static_cast<Eigen::Index>(4 * i + 1));
  }
  Vector6d out;
  out.head<3>() = mass * model_.gravity();
  out.tail<3>() = first_moment.cross(model_.gravity());
  return out;
}

bool ProprioceptiveContactEstimator::observe(const ArmSensorReadings& r) noexcept {
  const ProprioceptiveContactEstimatorSettings& s = settings_;
  if (r.q.size() != model_.nq() || r.v.size() != model_.nv() || r.joint_torque.size() != model_.nv()) return false;
  if (!r.q.allFinite() || !r.v.allFinite() || !r.joint_torque.allFinite() || !std::isfinite(r.time)) return false;
  if (base_observer_ && (r.base_wrench == nullptr || !r.base_wrench->allFinite())) return false;
  q_ = r.q;
  if (observing_) {
    observer_->update(r.q, r.v, r.joint_torque);
    if (base_observer_) base_observer_->update(r.q, r.v, *r.base_wrench);
  } else {
    observer_->reset(r.q, r.v);  // sizes and values checked: it cannot throw here
    if (base_observer_) base_observer_->reset(r.q, r.v);
    observing_ = true;
    observing_since_ = r.time;
    tare_.setZero();
    base_tare_.setZero();
    tare_q_.setZero();
    gravity_at_tare_.setZero();
    weight_error_at_tare_.setZero();
    if (gravity_) gravity_->reset();
    gravity_significant_ = false;
    tare_samples_ = 0;
    tared_ = s.tare_time == 0.0;
  }
  if (tared_) return true;
  const double since = r.time - observing_since_, tolerance = 1e-9 * std::max(1.0, std::abs(r.time));
  if (since >= s.observerSettleTime() - tolerance) {  // the running mean of the settled residual
    const double samples = static_cast<double>(++tare_samples_);
    tare_ += (observer_->residual() - tare_) / samples;
    if (base_observer_) base_tare_ += (base_observer_->residual() - base_tare_) / samples;
    tare_q_ += (q_ - tare_q_) / samples;
    if (gravity_) {
      gravity_error_ = -observer_->residual();  // at rest: r = −(g_true − g)
      gravity_->add(q_, gravity_error_);
    }
  }
  tared_ = since >= s.tare_time - tolerance && tare_samples_ > 0;
  if (tared_ && gravity_) {
    // Taken out only where the tare found an error beyond 3 standard deviations, so that a model
    // without one estimates as it does without the identification.
    const Eigen::VectorXd& phi = gravity_->parameters();
    const Eigen::VectorXd& sigma = gravity_->standardDeviations();
    gravity_significant_ = (phi.array().abs() > 3.0 * sigma.array()).any();
    gravity_at_tare_ = gravity_->gravityError(tare_q_);
    if (base_observer_) weight_error_at_tare_ = weightError(tare_q_);
  }
  return true;
}

Span<ContactFeedback> ProprioceptiveContactEstimator::localize(double time) noexcept {
  const double elapsed = localized_ ? time - last_localized_ : 0.0;
  localized_ = true;
  last_localized_ = time;
  contact_count_ = 0;
  if (!observing_ || !tared_) return contacts();
  const ProprioceptiveContactEstimatorSettings& s = settings_;
  const double gain = s.observer.gain, step = gain * s.observer.sample_period;
  const Eigen::MatrixXd& inertia = observer_->inertia();
  for (Eigen::Index i = 0; i < residual_sigma_.size(); ++i) {
    const double velocity = gain * s.velocity_noise * inertia.row(i).norm();
    residual_sigma_(i) = std::sqrt(velocity * velocity * 2.0 / (2.0 - step) +
                                   s.torque_noise * s.torque_noise * step / (2.0 - step) +
                                   s.residual_floor * s.residual_floor);
  }
  corrected_ = observer_->residual() - tare_;
  if (gravity_significant_) corrected_ += gravity_->gravityError(q_) - gravity_at_tare_;
  if (!base_observer_) {
    localizer_->update(q_, corrected_, elapsed, residual_sigma_);
  } else {
    // The base rows less P τ̂_ext with P = A M⁻¹ (contact_particle_filter.hpp): the velocity noise
    // K A δv in Ŵ_ext is then P K M δv taken out, and what is left of b is the base sensor's own
    // noise, the joint torque sensors' through P, and the floors.
    inertia_factor_.compute(inertia);
    base_rows_.joint_coupling.transpose() = inertia_factor_.solve(base_observer_->momentumMatrix().transpose());
    // τ̂_ext's own error, its torque sensors' noise and its floor, enters b through P as well.
    const double joint = s.torque_noise * s.torque_noise * step / (2.0 - step);
    for (int a = 0; a < 6; ++a) {
      const double noise = a < 3 ? s.base_force_noise : s.base_moment_noise, floor = a < 3 ? s.base_force_floor : s.base_moment_floor;
      double coupled = 0.0;
      for (Eigen::Index j = 0; j < residual_sigma_.size(); ++j) {
        const double p = base_rows_.joint_coupling(a, j);
            coupled += p * p * joint;
      }
      wrench_sigma_(a) = std::sqrt(noise * noise * step / (2.0 - step) + coupled + floor * floor);
    }
    corrected_wrench_ = base_observer_->residual() - base_tare_;
    // r_b tends to W_ext + ΔW_g (the true weight less the model's): its change since the tare out.
    if (gravity_significant_) corrected_wrench_ -= weightError(q_) - weight_error_at_tare_;
    base_rows_.wrench = corrected_wrench_;
    base_rows_.sigma = wrench_sigma_;
    localizer_->update(q_, corrected_, elapsed, residual_sigma_, base_rows_);
  }
  contact_count_ = static_cast<Eigen::Index>(localizer_->contacts().size());
  return contacts();
}

}  // namespace cfmpc

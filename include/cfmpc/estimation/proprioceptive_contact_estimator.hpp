#pragma once
// Where the arm is touched and how hard, from what a robot's own sensors read (paper Fig. 5: the
// joint torque sensors τ_J and the base force/torque sensor W_b, at 1 kHz): the contact estimator a
// robot runs in its control loop, sensor readings in, the controller's ContactFeedback out.
//
//   estimator.observe(readings);                         // every sample period: the observers, the tare
//   Span<ContactFeedback> f = estimator.localize(time);  // at the localizer's rate (or both: update())
//
// Inside, in order:
//  - the momentum observer for τ̂_ext (momentum_observer.hpp) and, with the base sensor, the one for
//    the external wrench at the base Ŵ_ext (base_wrench_observer.hpp), every sample;
//  - the tare: the arm is taken to be free of contact for tare_time after the first reading. The
//    residuals' mean over it, once the observers have settled (5/K_O), is what the model gets wrong
//    at rest (Δg(q) of masses it does not know, the sensors' offsets, the base link's and the
//    sensor plate's weight as the model has them). It is subtracted from then on, as an F/T sensor
//    is zeroed, and no contact is reported before it ends. Its own error, of noise correlated over
//    1/K_O, falls as 1/√tare_time and stays in the residual as a bias
//    (docs/notes/proprioceptive-feedback.md);
//  - optionally the gravity identification of some links during the tare (gravity_parameter_estimator.hpp):
//    the tare holds the model's error at the tare's configuration only; as the arm moves, an unknown
//    payload's weight would be taken for a contact. Identified, the change of the gravity error since
//    the tare is taken out of τ̂_ext and Ŵ_ext too, where the tare found one beyond 3 standard
//    deviations. With gravity.calibration (a load-data determination's samples) the tare identifies
//    nothing: the calibration's estimate, where significant at one of its poses, is the observers' model;
//  - the noise model: each residual is weighed by the σ the sensors' noise gives it through its
//    observer, with a floor added in quadrature for what the model does not know. Velocity noise σ_v
//    enters a joint's residual as K_O ‖M_i‖ σ_v √(2/(2 − K_O Δ)) (a differenced white noise through
//    the lag a = 1 − K_O Δ has variance 2/(1 + a) of its input's); a sensor's own noise σ enters as
//    σ √(K_O Δ/(2 − K_O Δ)). The same velocity error enters Ŵ_ext as K_O A δv (A the momentum
//    matrix), so the base rows handed to the localizer are b = Ŵ_ext − A M⁻¹ τ̂_ext, from which it
//    cancels: their σ is the base sensor's own, the joint torque sensors' and the joints' floor
//    through A M⁻¹, and the base floor;
//  - the contact particle filter (contact_particle_filter.hpp) on the tared residuals and q.
//
// It knows no simulator: a robot feeds it its readings; cfmpc's plants are fed through
// sim/ContactFeedbackChannel, which adds the sensors' noise to the truth. Sized once; observe() and
// localize() allocate nothing and throw nothing.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <memory>

#include "cfmpc/estimation/base_wrench_observer.hpp"
#include "cfmpc/estimation/contact_particle_filter.hpp"
#include "cfmpc/estimation/gravity_parameter_estimator.hpp"
#include "cfmpc/estimation/momentum_observer.hpp"
#include "cfmpc/messages/contact_feedback.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"
#include "cfmpc/span.hpp"

namespace cfmpc {

// What the robot's sensors read at one sample.
struct ArmSensorReadings {
  double time;                                     // [s], non-decreasing, a sample period apart
  Eigen::Ref<const Eigen::VectorXd> q;             // nq [rad], the encoders
  Eigen::Ref<const Eigen::VectorXd> v;             // nv [rad/s], the robot's joint velocity signal
  Eigen::Ref<const Eigen::VectorXd> joint_torque;  // nv [N m], link side, the mean over the period just ended
  // The base sensor's reading, the wrench the arm exerts on its mount (force [N]; moment [N m] about
  // the base origin, base frame), the mean over the period just ended; nullptr without one.
  const Vector6d* base_wrench = nullptr;
};

struct ProprioceptiveContactEstimatorSettings {
  MomentumObserverSettings observer;  // both observers' K_O; sample_period: the time between observe() calls
  ContactParticleFilterSettings localizer;  // its residual_noise is not used (the noise model below is)
  // The sensors' noise (σ, white), as the noise model weighs it. This project's assumptions, not
  // published figures: an LWR's encoders resolve well below 1e-5 rad; its velocity is a filtered
  // difference; its joint torque sensors are taken as 0.05 N m.
  double position_noise = 1e-5;  // σ [rad]
  double velocity_noise = 1e-3;  // σ [rad/s]
  double torque_noise = 0.05;    // σ [N m]
  double residual_floor = 0.1;   // [N m], added in quadrature to each joint's residual σ
  // The base sensor: whether the estimator uses it, its noise (the ATI Omega160's resolution, see
  // docs/notes/proprioceptive-feedback.md) and the floors for what the model does not know.
  bool base_sensor = false;
  double base_force_noise = 0.25;    // σ [N]
  double base_moment_noise = 0.025;  // σ [N m]
  double base_force_floor = 0.2;     // [N]
  double base_moment_floor = 0.05;   // [N m]
  double tare_time = 1.0;            // [s]; 0: no tare
  // The links whose mass and first moment the tare identifies (links empty: none); see above.
  GravityParameterSettings gravity;

  // [s], the observers' settling time, 5/K_O (e^-5 of a step left): the tare averages the readings
  // after it, so a tare_time other than 0 must exceed it by one sample period.
  double observerSettleTime() const { return 5.0 / observer.gain; }
};

class ProprioceptiveContactEstimator {
 public:
  // Throws std::invalid_argument naming a bad setting (a noise not finite and ≥ 0, a tare shorter
  // than the observers' settling, the observers' and the localizer's own checks).
  ProprioceptiveContactEstimator(const Model& model, const ProprioceptiveContactEstimatorSettings& settings);

  // Forgets everything: the next observe() starts the observers and the tare.
  void reset();
  // One sample (every sample_period). Readings of the wrong size, not finite, or without the base
  // wrench when base_sensor is set are refused (false): nothing changes, and the observers integrate
  // the next accepted sample over a single period. No allocation, no throw.
  bool observe(const ArmSensorReadings& readings) noexcept;
  // A localizer run on the latest accepted sample at `time` [s] (non-decreasing); the contacts found,
  // one per link (none before the tare ends). No allocation, no throw.
  Span<ContactFeedback> localize(double time) noexcept;
  // observe() then localize(): the loop of a robot whose localizer runs at its sample rate.
  Span<ContactFeedback> update(const ArmSensorReadings& readings) noexcept {
    observe(readings);
    return localize(readings.time);
  }

  Span<ContactFeedback> contacts() const;  // the latest localize()'s
  bool tared() const { return tared_; }
  const MomentumObserver& observer() const { return *observer_; }
  const BaseWrenchObserver* baseObserver() const { return base_observer_.get(); }  // nullptr without the base sensor
  // The tares subtracted (while they are being taken, the means so far).
  const Eigen::VectorXd& tare() const { return tare_; }
  const Vector6d& baseTare() const { return base_tare_; }
  // What the latest localize() ran on: τ̂_ext and Ŵ_ext, tared and gravity-corrected.
  const Eigen::VectorXd& externalTorque() const { return corrected_; }
  const Vector6d& externalWrench() const { return corrected_wrench_; }
  // The σ the noise model gave the localizer's rows at that run: τ̂_ext's, and the base rows'
  // b = Ŵ_ext − P τ̂_ext (contact_particle_filter.hpp), whose values baseRows() holds.
  const Eigen::VectorXd& torqueSigma() const { return residual_sigma_; }
  const Vector6d& wrenchSigma() const { return wrench_sigma_; }
  const BaseWrenchRows& baseRows() const { return base_rows_; }
  const ContactParticleFilter& localizer() const { return *localizer_; }
  const GravityParameterEstimator* gravity() const { return gravity_.get(); }  // the tare's identification, or nullptr
  const ProprioceptiveContactEstimatorSettings& settings() const { return settings_; }

 private:
  // ΔW_g(q) of the identified parameters: the base's weight error, as τ's is gravity_->gravityError(q).
  Vector6d weightError(const Eigen::VectorXd& q) noexcept;

  ProprioceptiveContactEstimatorSettings settings_;
  Model model_;
  Data data_;  // for weightError
  std::unique_ptr<MomentumObserver> observer_;
  std::unique_ptr<BaseWrenchObserver> base_observer_;
  std::unique_ptr<ContactParticleFilter> localizer_;
  std::unique_ptr<GravityParameterEstimator> gravity_;
  Eigen::VectorXd q_;                        // nq, the latest accepted q
  Eigen::VectorXd residual_sigma_;           // nv [N m]
  Vector6d wrench_sigma_ = Vector6d::Ones();  // [N; N m], of the base rows b = Ŵ_ext − P τ̂_ext
  BaseWrenchRows base_rows_;                  // the localizer's base rows, P = A M⁻¹ (6 x nv)
  Eigen::LLT<Eigen::MatrixXd> inertia_factor_;  // of M, sized once
  bool observing_ = false;                   // the observers have started
  double observing_since_ = 0.0;             // [s], their first reading
  int tare_samples_ = 0;
  bool tared_ = false;
  Eigen::VectorXd tare_, corrected_;         // nv [N m]
  Vector6d base_tare_ = Vector6d::Zero(), corrected_wrench_ = Vector6d::Zero();
  Eigen::VectorXd tare_q_;                   // nq, the mean q over the tare
  Eigen::VectorXd gravity_at_tare_;          // nv, ê(q_tare)
  Vector6d weight_error_at_tare_ = Vector6d::Zero();
  Eigen::VectorXd gravity_error_;            // nv, scratch
  bool gravity_significant_ = false;
  bool localized_ = false;                   // localize() has run since the start
  double last_localized_ = 0.0;              // [s]
  Eigen::Index contact_count_ = 0;
};

}  // namespace cfmpc

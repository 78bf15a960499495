#pragma once
// The joint torque the controller's model does not explain, for offset-free MPC: the OCP predicts
// with u + d̂ (ocp/known_joint_torque.hpp) instead of trusting its model to the last newton-metre.
//
// A momentum observer (momentum_observer.hpp) driven by the torque the drives were commanded, not
// by joint torque sensors, has the residual r = τ_ext + (model − truth)(q, q̇, q̈): every torque between
// the command and the motion that the model leaves out — the links' weights, a payload, joint
// friction, rotor inertia. Less what the fed-back contacts explain, Σ Jᵢᵀ λ̃ᵢ, the rest is the model's
// error. It is split in two:
//  - a structured part, the gravity error Y(q) Δφ̂ of identified link masses and first moments
//    (gravity_parameter_estimator.hpp), which follows the configuration;
//  - a remainder, the rest low-passed with time constant τ_d: what no gravity model holds (friction,
//    damping, a mass error outside the identified links), as a constant over the horizon.
//     d̂(q) = −Y(q) Δφ̂ + d_rem.
// At a contact's onset the contact force reaches r before its feedback arrives (the estimator's
// latency), and a contact the feedback never names looks like a model error. The estimate must not
// take a contact's force for the model's, or the MPC would push against it instead of limiting it.
// So it learns only while the arm is free and the residual is one the model could have:
//  - during the tare (the first `tare_time` after reset, when the arm is taken to be free, as the
//    proprioceptive channel's tare does): always;
//  - after it, only while no contact has been fed back for `contact_hold` seconds, and while the
//    unexplained residual r − Σ Jᵀλ̃ − d̂ stays within `surprise` on every joint: a contact that
//    arrives unannounced jumps past it, and until its feedback explains it the estimate holds.
// Held, d̂ is still the structured part at the current q. Joint friction loss (Coulomb friction,
// sign(q̇) F) flips with the direction of motion: the remainder, a low-pass, carries its mean over
// τ_d, not its sign.
//
// Sized once; update() allocates nothing and throws nothing.

#include <Eigen/Core>
#include <memory>

#include "cfmpc/estimation/gravity_parameter_estimator.hpp"
#include "cfmpc/estimation/momentum_observer.hpp"
#include "cfmpc/messages/contact_feedback.hpp"
#include "cfmpc/model/data.hpp"
#include "cfmpc/model/model.hpp"
#include "cfmpc/span.hpp"

namespace cfmpc {

struct DisturbanceEstimatorSettings {
  MomentumObserverSettings observer;  // its sample_period is the time between update() calls
  // The links whose masses and first moments are identified online ({n}: a payload at the flange);
  // empty: no structured part. gravity.memory is the online estimate's memory.
  GravityParameterSettings gravity;
  double remainder_time_constant = 1.0;  // τ_d [s] of the remainder's low-pass; 0: no remainder
  double tare_time = 1.0;       // [s] after reset, learning whatever the residual (the arm is free)
  double contact_hold = 0.5;    // [s] no learning this long after any fed-back contact
  double surprise = 2.0;        // [N m] an unexplained residual beyond it on any joint: no learning
  int gravity_decimation = 10;  // the gravity estimate takes every this many samples
};

class DisturbanceEstimator {
 public:
  // Throws std::invalid_argument naming a bad setting.
  DisturbanceEstimator(const Model& model, const DisturbanceEstimatorSettings& settings);

  // Starts at (q, v), time `time`, with nothing learned. Throws std::invalid_argument on a bad state.
  void reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v, double time);

  // One control period: the measured q, v at `time`, the torque the drives were commanded over the
  // period that ended then, and the contact feedback available now. Returns d̂ (nv) [N m] at q. A
  // non-finite input changes nothing (ok() false). No allocation.
  const Eigen::VectorXd& update(double time, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::VectorXd>& v,
                                const Eigen::Ref<const Eigen::VectorXd>& applied_torque,
                                Span<ContactFeedback> feedback) noexcept;

  const Eigen::VectorXd& disturbance() const { return disturbance_; }  // d̂ [N m], nv
  const Eigen::VectorXd& remainder() const { return remainder_; }      // d_rem [N m], nv
  const Eigen::VectorXd& unexplained() const { return unexplained_; }  // r − Σ Jᵀλ̃ − d̂ [N m], nv
  bool learning() const { return learning_; }  // whether the last update learned
  bool ok() const { return ok_; }
  const MomentumObserver& observer() const { return observer_; }
  // The gravity estimate, or null without a structured part.
  const GravityParameterEstimator* gravity() const { return gravity_.get(); }
  const DisturbanceEstimatorSettings& settings() const { return settings_; }

 private:
  Model model_;
  DisturbanceEstimatorSettings settings_;
  MomentumObserver observer_;
  std::unique_ptr<GravityParameterEstimator> gravity_;
  Data data_;                            // kinematics at q, for the feedback's Jᵀ λ̃
  Eigen::Matrix<double, 3, Eigen::Dynamic> jacobian_;  // 3 x nv, scratch
  Eigen::VectorXd explained_;            // nv [N m], r − Σ Jᵀλ̃: the model's error as the residual sees it
  Eigen::VectorXd gravity_error_;        // nv [N m], the sample the gravity estimate takes
  Eigen::VectorXd remainder_;            // nv [N m], d_rem
  Eigen::VectorXd disturbance_;          // nv [N m], d̂
  Eigen::VectorXd unexplained_;          // nv [N m]
  double start_time_ = 0.0, last_time_ = 0.0, last_contact_time_ = -1e300, gravity_time_ = 0.0;
  int samples_since_gravity_ = 0;
  bool learning_ = false, ok_ = true, started_ = false;
};

}  // namespace cfmpc

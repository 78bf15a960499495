#pragma once
// The joint torque the controller's model does not explain, for offset-free MPC: the OCP predicts
// with u + d̂ (ocp/known_joint_torque.hpp) instead of trusting its model to the last newton-metre.
//
// A momentum observer (momentum_observer.hpp) driven by the joint torque sensors' link-side torque
// τ_J has the residual r = τ_ext + (model − truth) of the links alone: their weights and a payload,
// their inertia; not the joints' friction, damping or rotor inertia, which act before τ_J is
// measured. Less what the fed-back contacts explain, Σ Jᵢᵀ λ̃ᵢ, the rest is the links' model error
// e. Two parts of it are estimated:
//  - the gravity error Y(q) Δφ̂ of identified link masses and first moments
//    (gravity_parameter_estimator.hpp), which follows the configuration;
//  - optionally a remainder, the rest low-passed with time constant τ_d, held constant over the
//    horizon. Off by default: it takes whatever the feedback does not explain, a contact the
//    estimator misses included.
//     d̂(q) = −Y(q) Δφ̂ + d_rem.
// At a contact's onset the contact force reaches r before its feedback arrives (the estimator's
// latency), and a contact the feedback never names looks like a model error. The estimate must not
// take a contact's force for the model's, or the MPC would push against it instead of limiting it.
// So it learns only while nothing has just changed:
//  - during the tare (the first `tare_time` after reset, when the arm is taken to be at rest and free,
//    as the proprioceptive channel's tare does): always, after the observer's own transient;
//  - after it, only while the arm is free of fed-back contact (or, with learn_in_contact, its
//    contacts are explained by feedback that measures them), nearly at rest (learning_speed), the
//    links in fed-back contact have not changed for `contact_hold` seconds, and none of the
//    unexplained residual z = r − Σ Jᵀλ̃ − d̂ has jumped within that time: a jump is z more than
//    `surprise` away from its own 0.1 s low-pass on any joint. A model error changes with the
//    configuration, smoothly; a contact arrives at once, and its feedback after it. An unannounced
//    push that stays is taken as the model's after contact_hold, and only as far as the identified
//    parameters' prior lets it be.
// Held, d̂ is still the gravity error at the current q.
//
// What is handed on, from the end of the tare (from the start, where settings.gravity.calibration
// holds a load-data determination's samples): all the identified parameters, where the gravity
// error they predict at q exceeds `significance` times its standard deviation on some joint,
// low-passed (output_time_constant); on the payload link, where its mass is positive and its center
// within the prior's reach, as a point mass for the controller's model (payload(), Controller::
// setLinkInertia: the OCP then predicts the payload's inertia as well as its weight, and its weight
// with the derivative the plan needs); the rest as the known joint torque d̂ = −Y(q) Δφ_rest (+ the
// remainder), low-passed too. A model without error hands on nothing at all. The joints' own friction, damping
// and rotor inertia act on the motor's side of τ_J, unseen here; they are the joint torque
// feedback's (joint_torque_feedback.hpp), which takes them out of the command.
//
// Sized once; update() allocates nothing and throws nothing.

#include <Eigen/Core>
#include <cstdint>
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
  double remainder_time_constant = 0.0;  // τ_d [s] of the remainder's low-pass; 0: no remainder
  // [s] after reset, learning whatever the residual (the arm is free); d̂ is handed on only after it,
  // when the estimate has seen the arm long enough to tell the parameters apart.
  double tare_time = 1.0;
  double contact_hold = 0.5;    // [s] no learning this long after the fed-back contacts change or z jumps
  double surprise = 1.0;        // [N m] a jump of the unexplained residual beyond it on any joint
  int gravity_decimation = 10;  // the gravity estimate takes every this many samples
  // τ_o [s] of a low-pass on what is handed to the controller. The OCP holds d̂ constant over its
  // horizon, so d̂ must not follow the configuration faster than the plan can: the gravity error of a
  // first moment on the wrist's own link changes with q₇ like a spring of |h g| ≈ 0.5 N m/rad on
  // 1.4e-4 kg m², a 60 rad/s mode that a 25 ms node cannot see, and evaluated at each q̃ it closes
  // that spring around the joint. 0: none.
  double output_time_constant = 0.1;
  double significance = 3.0;  // [σ] the parameters are handed on where their torque is beyond this many
  // [rad/s] learning only while every joint is slower: the residual of a moving arm also holds the
  // inertia the model misses, (M − M_true) q̈ and its Coriolis terms, which no gravity parameter
  // explains; nearly at rest it is the weight alone.
  double learning_speed = 0.1;
  // Whether a fed-back contact may teach the estimate, its force taken as known. Only where the
  // feedback measures the force (a force sensor, an estimator of its own sensors): feedback estimated
  // from the same joint torques explains them by construction, and its error would be learned as the
  // model's (the proprioceptive channel's does).
  bool learn_in_contact = false;
  // Whether the estimate learns after the tare at all. Feedback estimated from the joint torques
  // alone can miss a contact (a push it cannot see), which then looks like free motion with a model
  // error; with such feedback only the tare teaches (the scenario loader sets this off for
  // feedback.mode: proprioceptive unless the file says otherwise).
  bool learn_after_tare = true;
};

class DisturbanceEstimator {
 public:
  // Throws std::invalid_argument naming a bad setting.
  DisturbanceEstimator(const Model& model, const DisturbanceEstimatorSettings& settings);

  // Starts at (q, v), time `time`, with nothing learned. Throws std::invalid_argument on a bad state.
  void reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v, double time);

  // One control period: the measured q, v at `time`, the link-side joint torque τ_J over the period
  // that ended then (the joint torque sensors'), and the contact feedback available now. Returns the
  // d̂ handed on (nv) [N m]. A non-finite input changes nothing (ok() false). No allocation.
  const Eigen::VectorXd& update(double time, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::VectorXd>& v,
                                const Eigen::Ref<const Eigen::VectorXd>& joint_torque,
                                Span<ContactFeedback> feedback) noexcept;

  // d̂ [N m], nv, as handed on: without the payload's part (payload()), low-passed (τ_o).
  const Eigen::VectorXd& disturbance() const { return output_; }
  // The estimate's whole −Y(q) Δφ̂ + d_rem at the last q, before the payload is taken out or the low-pass.
  const Eigen::VectorXd& estimate() const { return disturbance_; }
  // The payload for the controller's model: the payload link's handed-on mass and center (link
  // frame), mass 0 while there is none (before the tare ends, or not significant, or no payload link).
  const PayloadEstimate& payload() const { return payload_; }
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
  Eigen::VectorXd disturbance_;          // nv [N m], d̂(q)
  Eigen::VectorXd output_;               // nv [N m], d̂ low-passed
  Eigen::VectorXd handed_;               // p, the parameters handed on
  Eigen::VectorXd rest_;                 // p, handed_ less the payload's part, scratch
  PayloadEstimate payload_;
  Eigen::Index payload_at_ = -1;         // the payload link's first parameter, or −1
  Eigen::VectorXd unexplained_;          // nv [N m], z
  Eigen::VectorXd unexplained_mean_;     // nv [N m], z low-passed over 0.1 s
  double start_time_ = 0.0, last_time_ = 0.0, last_contact_change_ = -1e300, last_jump_time_ = -1e300;
  std::uint32_t contact_links_ = 0;       // bit k: link k had feedback at the last update
  double gravity_time_ = 0.0;
  int samples_since_gravity_ = 0;
  bool learning_ = false, ok_ = true;
  bool handed_on_ = false;                // whether anything was handed on since reset
};

}  // namespace cfmpc

#pragma once
// The contact feedback the controller gets (paper §II-B, Fig. 5): the true contacts as a contact
// estimator such as MCP-EP would report them — sampled at its own rate, delivered after a latency,
// with Gaussian errors on the point and the force — and held between deliveries, since the MPC runs
// on the latest data available.
//
// Defaults are MCP-EP's published figures: with one contact it runs at 2.2 kHz and its errors have
// an RMSE of 0.16 cm (point) and 0.01 N (force); with two, 0.6 kHz and 1.08 cm / 2.00 N. An RMSE is
// that of the 3-vector error, so each axis gets σ = RMSE / √3. The default latency is one run of
// the estimator: the estimate of a measurement is ready when the run that started with it ends.
// With no contact the estimator runs at its single-contact rate. Ground-truth mode hands the true
// contacts on unchanged, every control period.
//
// Proprioceptive mode does not look at the true contacts: it is fed what the arm's own sensors read
// each period (JointSensing: q, q̇ and the link-side joint torque, to which it adds the sensors'
// noise), runs a momentum observer on them every period for τ̂_ext (estimation/momentum_observer.hpp)
// and, at its own rate once the tare is taken, the contact particle filter
// (estimation/contact_particle_filter.hpp) on the latest τ̂_ext less the tare and q; the filter's
// contacts are delivered after the latency, as above.
//
// Timing. The truth is known at each update(time) — once per control period. An estimator run
// starting at t_k measures the truth of the latest update at or before t_k; the next run starts at
// t_k + 1/rate (the rate for the number of contacts it measured); its estimate is delivered at
// t_k + latency, and never before the previous run's (the estimator delivers in order).

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "cfmpc/estimation/contact_particle_filter.hpp"
#include "cfmpc/estimation/gravity_parameter_estimator.hpp"
#include "cfmpc/estimation/momentum_observer.hpp"
#include "cfmpc/messages/contact_feedback.hpp"
#include "cfmpc/messages/true_contact.hpp"
#include "cfmpc/model/model.hpp"
#include "cfmpc/span.hpp"

namespace cfmpc {

// How the imitated contact estimator performs: how often it runs, how late its estimates arrive and
// how far off they are (the defaults: MCP-EP with one contact).
struct ContactEstimatorPerformance {
  double rate = 2200.0;            // [Hz], estimator runs per second
  double latency = 1.0 / 2200.0;   // [s], from a measurement to the delivery of its estimate
  double point_rmse = 0.0016;      // [m], RMSE of the contact point's 3-vector error
  double force_rmse = 0.01;        // [N], RMSE of the force's 3-vector error
};

enum class FeedbackMode {
  GroundTruth,     // the true contacts
  Estimator,       // the true contacts as MCP-EP's published figures would report them
  Proprioceptive,  // estimated from the joint sensors alone
};

// The arm's own sensors and the estimator run on them (FeedbackMode::Proprioceptive). The sensor
// noise is Gaussian and white, σ per joint; the defaults are assumptions of this project (an LWR's
// encoders resolve well below 1e-5 rad; its velocity is a filtered difference; its joint torque
// sensors are taken as 0.05 N m), not published figures.
//
// The localizer weighs each joint's residual by the σ the sensors' noise gives it through the
// observer (the velocity noise enters as K_O M σ_v, the torque noise as σ_τ √(K_O Δ / (2 − K_O Δ)),
// from M at the sensed q at each run), with residual_floor added in quadrature for what the model
// does not know; localizer.residual_noise is not used. It runs on τ̂_ext less the tare (tare_time).
struct ProprioceptiveFeedbackSettings {
  MomentumObserverSettings observer;        // its sample_period is the channel's update_period
  ContactParticleFilterSettings localizer;
  double rate = 1000.0;          // [Hz], localizer runs per second
  double latency = 1e-3;         // [s], from the measurement a run starts with to its delivery
  double position_noise = 1e-5;  // σ [rad]
  double velocity_noise = 1e-3;  // σ [rad/s]
  double torque_noise = 0.05;    // σ [N m]
  double residual_floor = 0.1;   // [N m], added in quadrature to each joint's residual σ
  // [s] The tare: the arm is taken to be free of contact for this long after the first reading.
  // The residual's mean over it, once the observer has settled (5/K_O), is what the model gets
  // wrong at rest (Δg(q) of the masses it does not know, the torque sensors' offsets). It is
  // subtracted from τ̂_ext from then on, as an F/T sensor is zeroed, and no contact is reported
  // before the tare ends. 0: no tare. The mean's own error, of noise correlated over 1/K_O, falls
  // as 1/√tare_time and stays in τ̂_ext as a bias, so the tare must be long enough for that bias to
  // stay below what moves a tool's point (docs/notes/proprioceptive-feedback.md).
  double tare_time = 1.0;
  // The links whose mass and first moment the tare identifies besides (gravity_parameter_estimator.hpp;
  // links empty: none). The tare's mean holds what the model gets wrong at the tare's configuration
  // only; as the arm moves, an unknown payload's weight would be taken for a contact. Identified, the
  // change of the model's gravity error since the tare, ê(q) − ê(q_tare), is taken out of τ̂_ext too,
  // where the tare found an error beyond 3 standard deviations. With gravity.calibration (a load-data
  // determination's samples) the tare identifies nothing: the calibration's estimate, where its torque
  // is beyond 3 σ at one of its poses, is the observer's model (setIdentifiedInertias).
  GravityParameterSettings gravity;

  // [s], the momentum observer's settling time, 5/K_O (e^-5 of a step left): the tare averages the
  // readings after it, so a tare_time other than 0 must exceed it by one update period.
  double observerSettleTime() const { return 5.0 / observer.gain; }
};

// What the arm's joint sensors would read at one instant, without their noise (the plant's truth).
struct JointSensing {
  const Eigen::VectorXd& q;             // nq [rad]
  const Eigen::VectorXd& v;             // nv [rad/s]
  const Eigen::VectorXd& joint_torque;  // nv [N m], link side, the mean over the period just ended (PlantReport)
};

struct ContactFeedbackChannelSettings {
  FeedbackMode mode = FeedbackMode::Estimator;
  ContactEstimatorPerformance single_contact{2200.0, 1.0 / 2200.0, 0.0016, 0.01};   // MCP-EP, one contact
  ContactEstimatorPerformance multiple_contacts{600.0, 1.0 / 600.0, 0.0108, 2.00};  // MCP-EP, two contacts
  ProprioceptiveFeedbackSettings proprioceptive;
  double update_period = 1e-3;  // [s], how often update() is called: sizes the delivery queue
  std::uint64_t seed = 1;       // of the noise
};

class ContactFeedbackChannel {
 public:
  // For the robot `model` (its moving links 1..n can touch). Throws std::invalid_argument naming a
  // bad setting.
  ContactFeedbackChannel(const Model& model, const ContactFeedbackChannelSettings& settings = {});
  // Without a model: any mode but Proprioceptive (which throws).
  ContactFeedbackChannel(int n, const ContactFeedbackChannelSettings& settings = {});

  // Forgets everything; the first estimator run starts at `time`.
  void reset(double time);
  // The true contacts and the joint sensors at `time` (non-decreasing between calls; the first call
  // after reset() starts the observer). No allocation.
  void update(double time, Span<TrueContact> truth, const JointSensing& joints) noexcept;
  // The same without joint sensors: in Proprioceptive mode nothing is measured and the feedback
  // held.
  void update(double time, Span<TrueContact> truth) noexcept;

  // The latest delivered feedback, one entry per link in contact (empty before the first delivery).
  Span<ContactFeedback> feedback() const {
    return Span<ContactFeedback>(delivered_.contacts.data(), static_cast<size_t>(delivered_.count));
  }
  bool inContact(int link) const {
    return link >= 1 && link <= n_ && delivered_in_contact_[static_cast<size_t>(link)];
  }
  double measuredAt() const { return delivered_.measured_at; }  // [s], time of the delivered measurement
  std::int64_t deliveries() const { return deliveries_; }
  const ContactFeedbackChannelSettings& settings() const { return settings_; }
  // Proprioceptive mode: τ̂_ext at the latest update [N m], and the localizer (else nullptr).
  const MomentumObserver* observer() const { return observer_.get(); }
  // Proprioceptive mode: the tare subtracted from τ̂_ext [N m] (nv; while it is being taken, the mean
  // so far).
  const Eigen::VectorXd& tare() const { return tare_; }
  const ContactParticleFilter* localizer() const { return localizer_.get(); }
  // Proprioceptive mode with gravity links: the tare's identification (else nullptr).
  const GravityParameterEstimator* gravity() const { return gravity_.get(); }

 private:
  struct Sample {
    double measured_at = -std::numeric_limits<double>::infinity();  // [s]
    double deliver_at = -std::numeric_limits<double>::infinity();   // [s]
    int count = 0;                                                  // contacts in use
    std::vector<ContactFeedback> contacts;                          // n slots
  };

  ContactFeedbackChannel(int n, const ContactFeedbackChannelSettings& settings, const Model* model);
  Sample& enqueue(double tick, double latency);
  void measure(double tick);
  void estimate(Sample& sample, double tick);
  void advance(double time, Span<TrueContact> truth, const JointSensing* joints);
  void sense(double time, const JointSensing& joints);
  void deliver(const Sample& sample);

  int n_;
  ContactFeedbackChannelSettings settings_;
  Sample truth_;                  // the latest update's true contacts (no noise)
  Sample delivered_;              // what the controller sees
  std::vector<char> delivered_in_contact_;  // n+1, per link
  std::vector<Sample> queue_;     // ring buffer of estimates in flight
  size_t queue_head_ = 0, queue_size_ = 0;
  double next_run_ = 0.0;         // [s], start of the next estimator run
  double last_delivery_ = -std::numeric_limits<double>::infinity();  // [s]
  std::int64_t deliveries_ = 0;
  std::mt19937_64 random_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  // Proprioceptive mode.
  std::unique_ptr<MomentumObserver> observer_;
  std::unique_ptr<ContactParticleFilter> localizer_;
  Eigen::VectorXd sensed_q_, sensed_v_, sensed_torque_;  // nq, nv, nv: the latest readings with noise
  Eigen::VectorXd residual_sigma_;                       // nv [N m], the residual's σ per joint
  bool sensing_ = false;                                 // the observer has started
  double sensing_since_ = 0.0;                           // [s], its first reading
  Eigen::VectorXd tare_, corrected_;                     // nv [N m]: the tare, τ̂_ext less the tare
  std::unique_ptr<GravityParameterEstimator> gravity_;   // the tare's identification, or null
  Eigen::VectorXd tare_q_;                               // nq [rad], the mean sensed q over the tare
  Eigen::VectorXd gravity_at_tare_;                      // nv [N m], ê(q_tare)
  Eigen::VectorXd gravity_error_;                        // nv [N m], scratch: a sample's −r
  bool gravity_significant_ = false;                     // the tare found a gravity error
  int tare_samples_ = 0;                                 // readings in the tare so far
  bool tared_ = false;                                   // the tare is taken: the localizer runs
  double last_estimate_ = 0.0;                           // [s], the localizer's previous run
};

}  // namespace cfmpc

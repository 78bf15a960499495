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
// each period (JointSensing: q, q̇, the link-side joint torque and the base sensor's wrench, to which
// it adds the sensors' noise), hands the readings to a ProprioceptiveContactEstimator every period
// (estimation/proprioceptive_contact_estimator.hpp: the observers and the tare) and runs its localizer
// at its own rate; the contacts are delivered after the latency, as above.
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

#include "cfmpc/estimation/proprioceptive_contact_estimator.hpp"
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

// The arm's own sensors and the estimator run on them (FeedbackMode::Proprioceptive): the estimator's
// settings (estimation/proprioceptive_contact_estimator.hpp), whose noise figures are also the
// noise the channel adds to the plant's readings (Gaussian, white), and how the channel runs it.
// The base sensor besides has a constant offset, drawn anew at each reset() (σ per axis), which the
// tare takes out.
struct ProprioceptiveFeedbackSettings : ProprioceptiveContactEstimatorSettings {
  double rate = 1000.0;   // [Hz], localizer runs per second
  double latency = 1e-3;  // [s], from the measurement a run starts with to its delivery
  double base_force_offset = 2.0;    // σ [N] of the base sensor's offset: this project's assumption
  double base_moment_offset = 0.2;   // σ [N m]
};

// What the arm's sensors would read at one instant, without their noise (the plant's truth).
struct JointSensing {
  const Eigen::VectorXd& q;             // nq [rad]
  const Eigen::VectorXd& v;             // nv [rad/s]
  const Eigen::VectorXd& joint_torque;  // nv [N m], link side, the mean over the period just ended (PlantReport)
  // The base force/torque sensor's reading over that period (PlantReport::base_wrench), or nullptr.
  const Vector6d* base_wrench = nullptr;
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
  // Proprioceptive mode: the estimator (else nullptr), and its parts.
  const ProprioceptiveContactEstimator* estimator() const { return estimator_.get(); }
  const MomentumObserver* observer() const { return estimator_ ? &estimator_->observer() : nullptr; }
  // The tare subtracted from τ̂_ext [N m] (nv; while it is being taken, the mean so far; empty in the
  // other modes).
  const Eigen::VectorXd& tare() const { return estimator_ ? estimator_->tare() : no_tare_; }
  const ContactParticleFilter* localizer() const { return estimator_ ? &estimator_->localizer() : nullptr; }
  // With gravity links: the tare's identification (else nullptr).
  const GravityParameterEstimator* gravity() const { return estimator_ ? estimator_->gravity() : nullptr; }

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
  std::unique_ptr<ProprioceptiveContactEstimator> estimator_;
  Eigen::VectorXd sensed_q_, sensed_v_, sensed_torque_;  // nq, nv, nv: the latest readings with noise
  Vector6d sensed_wrench_ = Vector6d::Zero();            // the base sensor's, with noise and offset
  Vector6d base_offset_ = Vector6d::Zero();              // the base sensor's offset since reset()
  std::mt19937_64 offset_random_;                        // its own draws: the joints' noise stays as it was
  Eigen::VectorXd no_tare_;                              // empty
};

}  // namespace cfmpc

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
// Timing. The truth is known at each update(time) — once per control period. An estimator run
// starting at t_k measures the truth of the latest update at or before t_k; the next run starts at
// t_k + 1/rate (the rate for the number of contacts it measured); its estimate is delivered at
// t_k + latency, and never before the previous run's (the estimator delivers in order).

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "cfmpc/messages/contact_feedback.hpp"
#include "cfmpc/sim/plant.hpp"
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

enum class FeedbackMode { GroundTruth, Estimator };

struct ContactFeedbackChannelSettings {
  FeedbackMode mode = FeedbackMode::Estimator;
  ContactEstimatorPerformance single_contact{2200.0, 1.0 / 2200.0, 0.0016, 0.01};   // MCP-EP, one contact
  ContactEstimatorPerformance multiple_contacts{600.0, 1.0 / 600.0, 0.0108, 2.00};  // MCP-EP, two contacts
  double update_period = 1e-3;  // [s], how often update() is called: sizes the delivery queue
  std::uint64_t seed = 1;       // of the noise
};

class ContactFeedbackChannel {
 public:
  // n: the number of links that can touch (the robot's moving links, 1..n). Throws
  // std::invalid_argument naming a bad setting.
  ContactFeedbackChannel(int n, const ContactFeedbackChannelSettings& settings = {});

  // Forgets everything; the first estimator run starts at `time`.
  void reset(double time);
  // The true contacts at `time` (non-decreasing between calls). No allocation.
  void update(double time, Span<TrueContact> truth);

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

 private:
  struct Sample {
    double measured_at = -std::numeric_limits<double>::infinity();  // [s]
    double deliver_at = -std::numeric_limits<double>::infinity();   // [s]
    int count = 0;                                                  // contacts in use
    std::vector<ContactFeedback> contacts;                          // n slots
  };

  void measure(double tick);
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
};

}  // namespace cfmpc

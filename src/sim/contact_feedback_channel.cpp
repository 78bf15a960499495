// See cfmpc/sim/contact_feedback_channel.hpp.

#include "cfmpc/sim/contact_feedback_channel.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cfmpc {

ContactFeedbackChannel::ContactFeedbackChannel(int n, const ContactFeedbackChannelSettings& settings)
    : n_(n), settings_(settings), delivered_in_contact_(static_cast<size_t>(n + 1), 0), random_(settings.seed) {
  if (n < 1) throw std::invalid_argument("ContactFeedbackChannel: n = " + std::to_string(n) + ", expected >= 1 link");
  const auto check = [](const ContactEstimatorPerformance& f, const char* which) {
    const auto fail = [&](const char* what, double value, const char* expected) {
      throw std::invalid_argument(std::string("ContactFeedbackChannelSettings.") + which + "." + what + " = " +
                                  std::to_string(value) + ", expected " + expected);
    };
    if (!(std::isfinite(f.rate) && f.rate > 0.0)) fail("rate", f.rate, "finite and > 0 Hz");
    if (!(std::isfinite(f.latency) && f.latency >= 0.0)) fail("latency", f.latency, "finite and >= 0 s");
    if (!(std::isfinite(f.point_rmse) && f.point_rmse >= 0.0)) fail("point_rmse", f.point_rmse, "finite and >= 0 m");
    if (!(std::isfinite(f.force_rmse) && f.force_rmse >= 0.0)) fail("force_rmse", f.force_rmse, "finite and >= 0 N");
  };
  check(settings_.single_contact, "single_contact");
  check(settings_.multiple_contacts, "multiple_contacts");
  if (!(std::isfinite(settings_.update_period) && settings_.update_period > 0.0))
    throw std::invalid_argument("ContactFeedbackChannelSettings.update_period = " + std::to_string(settings_.update_period) +
                                ", expected finite and > 0 s");
  const auto slots = [&](Sample& s) { s.contacts.assign(static_cast<size_t>(n), ContactFeedback{}); };
  slots(truth_);
  slots(delivered_);
  // In flight at once: the runs within the longest latency plus those of one update period.
  const double fastest = std::max(settings_.single_contact.rate, settings_.multiple_contacts.rate);
  const double longest = std::max(settings_.single_contact.latency, settings_.multiple_contacts.latency);
  queue_.resize(static_cast<size_t>(std::ceil((longest + settings_.update_period) * fastest)) + 2);
  for (Sample& s : queue_) slots(s);
  reset(0.0);
}

void ContactFeedbackChannel::reset(double time) {
  truth_.count = 0;
  truth_.measured_at = time;
  delivered_.count = 0;
  delivered_.measured_at = -std::numeric_limits<double>::infinity();
  std::fill(delivered_in_contact_.begin(), delivered_in_contact_.end(), 0);
  queue_head_ = queue_size_ = 0;
  next_run_ = time;
  last_delivery_ = -std::numeric_limits<double>::infinity();
  deliveries_ = 0;
  random_.seed(settings_.seed);
  normal_.reset();
}

void ContactFeedbackChannel::measure(double tick) {
  const ContactEstimatorPerformance& estimator = truth_.count >= 2 ? settings_.multiple_contacts : settings_.single_contact;
  if (queue_size_ == queue_.size()) {  // cannot happen with updates every update_period; drop the oldest
    queue_head_ = (queue_head_ + 1) % queue_.size();
    --queue_size_;
  }
  Sample& s = queue_[(queue_head_ + queue_size_++) % queue_.size()];
  s.measured_at = tick;
  s.deliver_at = std::max(tick + estimator.latency, last_delivery_);
  last_delivery_ = s.deliver_at;
  s.count = truth_.count;
  const double point_sigma = estimator.point_rmse / std::sqrt(3.0), force_sigma = estimator.force_rmse / std::sqrt(3.0);
  for (int i = 0; i < truth_.count; ++i) {
    const ContactFeedback& t = truth_.contacts[static_cast<size_t>(i)];
    ContactFeedback& e = s.contacts[static_cast<size_t>(i)];
    e.link = t.link;
    for (int a = 0; a < 3; ++a) e.point(a) = t.point(a) + point_sigma * normal_(random_);
    for (int a = 0; a < 3; ++a) e.force(a) = t.force(a) + force_sigma * normal_(random_);
  }
  next_run_ = tick + 1.0 / estimator.rate;
}

void ContactFeedbackChannel::deliver(const Sample& sample) {
  std::fill(delivered_in_contact_.begin(), delivered_in_contact_.end(), 0);
  delivered_.measured_at = sample.measured_at;
  delivered_.count = sample.count;
  for (int i = 0; i < sample.count; ++i) {
    delivered_.contacts[static_cast<size_t>(i)] = sample.contacts[static_cast<size_t>(i)];
    delivered_in_contact_[static_cast<size_t>(sample.contacts[static_cast<size_t>(i)].link)] = 1;
  }
  ++deliveries_;
}

void ContactFeedbackChannel::update(double time, Span<TrueContact> truth) {
  // Run starts are sums of periods; a tolerance keeps one landing on an update time from slipping.
  const double tolerance = 1e-9 * std::max(1.0, std::abs(time));
  if (settings_.mode == FeedbackMode::Estimator)
    while (next_run_ < time - tolerance) measure(next_run_);  // these runs saw the previous truth
  truth_.measured_at = time;
  truth_.count = 0;
  for (const TrueContact& c : truth) {
    if (truth_.count == n_) break;
    ContactFeedback& f = truth_.contacts[static_cast<size_t>(truth_.count++)];
    f.link = c.link;
    f.point = c.point;
    f.force = c.force;
  }
  if (settings_.mode == FeedbackMode::GroundTruth) {
    deliver(truth_);
    return;
  }
  while (next_run_ <= time + tolerance) measure(next_run_);
  while (queue_size_ > 0 && queue_[queue_head_].deliver_at <= time + tolerance) {
    deliver(queue_[queue_head_]);
    queue_head_ = (queue_head_ + 1) % queue_.size();
    --queue_size_;
  }
}

}  // namespace cfmpc

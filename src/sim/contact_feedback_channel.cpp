// See cfmpc/sim/contact_feedback_channel.hpp.

#include "cfmpc/sim/contact_feedback_channel.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cfmpc {

ContactFeedbackChannel::ContactFeedbackChannel(const Model& model, const ContactFeedbackChannelSettings& settings)
    : ContactFeedbackChannel(model.numLinks() - 1, settings, &model) {}

ContactFeedbackChannel::ContactFeedbackChannel(int n, const ContactFeedbackChannelSettings& settings)
    : ContactFeedbackChannel(n, settings, nullptr) {}

ContactFeedbackChannel::ContactFeedbackChannel(int n, const ContactFeedbackChannelSettings& settings, const Model* model)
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
  const bool proprioceptive = settings_.mode == FeedbackMode::Proprioceptive;
  if (proprioceptive) {
    if (model == nullptr)
      throw std::invalid_argument("ContactFeedbackChannel: feedback mode proprioceptive needs the robot's model "
                                  "(the constructor with a Model)");
    const ProprioceptiveFeedbackSettings& p = settings_.proprioceptive;
    const auto fail = [](const char* what, double value, const char* expected) {
      throw std::invalid_argument(std::string("ContactFeedbackChannelSettings.proprioceptive.") + what + " = " +
                                  std::to_string(value) + ", expected " + expected);
    };
    if (!(std::isfinite(p.rate) && p.rate > 0.0)) fail("rate", p.rate, "finite and > 0 Hz");
    if (!(std::isfinite(p.latency) && p.latency >= 0.0)) fail("latency", p.latency, "finite and >= 0 s");
    if (!(std::isfinite(p.position_noise) && p.position_noise >= 0.0)) fail("position_noise", p.position_noise, "finite and >= 0 rad");
    if (!(std::isfinite(p.velocity_noise) && p.velocity_noise >= 0.0)) fail("velocity_noise", p.velocity_noise, "finite and >= 0 rad/s");
    if (!(std::isfinite(p.torque_noise) && p.torque_noise >= 0.0)) fail("torque_noise", p.torque_noise, "finite and >= 0 N m");
    if (!(std::isfinite(p.residual_floor) && p.residual_floor >= 0.0)) fail("residual_floor", p.residual_floor, "finite and >= 0 N m");
    if (p.residual_floor == 0.0 && p.velocity_noise == 0.0 && p.torque_noise == 0.0)
      fail("residual_floor", 0.0, "> 0 N m when the sensors have no noise (the residual's σ would be 0)");
    if (p.base_sensor) {
      if (!(std::isfinite(p.base_force_noise) && p.base_force_noise >= 0.0)) fail("base_force_noise", p.base_force_noise, "finite and >= 0 N");
      if (!(std::isfinite(p.base_moment_noise) && p.base_moment_noise >= 0.0)) fail("base_moment_noise", p.base_moment_noise, "finite and >= 0 N m");
      if (!(std::isfinite(p.base_force_offset) && p.base_force_offset >= 0.0)) fail("base_force_offset", p.base_force_offset, "finite and >= 0 N");
      if (!(std::isfinite(p.base_moment_offset) && p.base_moment_offset >= 0.0))
        fail("base_moment_offset", p.base_moment_offset, "finite and >= 0 N m");
    }
    ProprioceptiveContactEstimatorSettings estimator = p;
    estimator.observer.sample_period = settings_.update_period;
    // The tare's bound, before the estimator's own check, in this struct's names.
    MomentumObserver check(*model, estimator.observer);
    const double shortest = p.observerSettleTime() + settings_.update_period;
    if (!(std::isfinite(p.tare_time) && (p.tare_time == 0.0 || p.tare_time >= shortest)))
      fail("tare_time", p.tare_time, ("0 or >= 5/observer.gain + one update period = " + std::to_string(shortest) + " s").c_str());
    estimator_ = std::make_unique<ProprioceptiveContactEstimator>(*model, estimator);
    sensed_q_ = Eigen::VectorXd::Zero(model->nq());
    sensed_v_ = Eigen::VectorXd::Zero(model->nv());
    sensed_torque_ = Eigen::VectorXd::Zero(model->nv());
  }
  const auto slots = [&](Sample& s) { s.contacts.assign(static_cast<size_t>(n), ContactFeedback{}); };
  slots(truth_);
  slots(delivered_);
  // In flight at once: the runs within the longest latency plus those of one update period.
  const double fastest = proprioceptive ? settings_.proprioceptive.rate
                                        : std::max(settings_.single_contact.rate, settings_.multiple_contacts.rate);
  const double longest = proprioceptive ? settings_.proprioceptive.latency
                                        : std::max(settings_.single_contact.latency, settings_.multiple_contacts.latency);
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
  if (estimator_) {
    estimator_->reset();
    const ProprioceptiveFeedbackSettings& p = settings_.proprioceptive;
    offset_random_.seed(settings_.seed ^ 0x9e3779b97f4a7c15ULL);
    std::normal_distribution<double> unit(0.0, 1.0);
    for (int a = 0; a < 6; ++a) base_offset_(a) = (a < 3 ? p.base_force_offset : p.base_moment_offset) * unit(offset_random_);
  }
}

void ContactFeedbackChannel::estimate(Sample& sample, double tick) {
  sample.count = 0;
  for (const ContactFeedback& c : estimator_->localize(tick))
    if (sample.count < n_) sample.contacts[static_cast<size_t>(sample.count++)] = c;
}

ContactFeedbackChannel::Sample& ContactFeedbackChannel::enqueue(double tick, double latency) {
  if (queue_size_ == queue_.size()) {  // cannot happen with updates every update_period; drop the oldest
    queue_head_ = (queue_head_ + 1) % queue_.size();
    --queue_size_;
  }
  Sample& s = queue_[(queue_head_ + queue_size_++) % queue_.size()];
  s.measured_at = tick;
  s.deliver_at = std::max(tick + latency, last_delivery_);
  last_delivery_ = s.deliver_at;
  return s;
}

void ContactFeedbackChannel::measure(double tick) {
  if (settings_.mode == FeedbackMode::Proprioceptive) {
    estimate(enqueue(tick, settings_.proprioceptive.latency), tick);
    next_run_ = tick + 1.0 / settings_.proprioceptive.rate;
    return;
  }
  const ContactEstimatorPerformance& estimator = truth_.count >= 2 ? settings_.multiple_contacts : settings_.single_contact;
  Sample& s = enqueue(tick, estimator.latency);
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

void ContactFeedbackChannel::update(double time, Span<TrueContact> truth, const JointSensing& joints) noexcept {
  advance(time, truth, &joints);
}

void ContactFeedbackChannel::update(double time, Span<TrueContact> truth) noexcept { advance(time, truth, nullptr); }

void ContactFeedbackChannel::advance(double time, Span<TrueContact> truth, const JointSensing* joints) {
  // Run starts are sums of periods; a tolerance keeps one landing on an update time from slipping.
  const double tolerance = 1e-9 * std::max(1.0, std::abs(time));
  const bool proprioceptive = settings_.mode == FeedbackMode::Proprioceptive;
  if (settings_.mode != FeedbackMode::GroundTruth)
    while (next_run_ < time - tolerance) measure(next_run_);  // these runs saw the previous readings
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
  if (proprioceptive && joints != nullptr) sense(time, *joints);
  while (next_run_ <= time + tolerance) measure(next_run_);
  while (queue_size_ > 0 && queue_[queue_head_].deliver_at <= time + tolerance) {
    deliver(queue_[queue_head_]);
    queue_head_ = (queue_head_ + 1) % queue_.size();
    --queue_size_;
  }
}

void ContactFeedbackChannel::sense(double time, const JointSensing& joints) {
  const ProprioceptiveFeedbackSettings& p = settings_.proprioceptive;
  for (Eigen::Index i = 0; i < sensed_q_.size(); ++i) sensed_q_(i) = joints.q(i) + p.position_noise * normal_(random_);
  for (Eigen::Index i = 0; i < sensed_v_.size(); ++i) {
    sensed_v_(i) = joints.v(i) + p.velocity_noise * normal_(random_);
    sensed_torque_(i) = joints.joint_torque(i) + p.torque_noise * normal_(random_);
  }
  const bool base = p.base_sensor && joints.base_wrench != nullptr;
  if (base)
    for (int a = 0; a < 6; ++a)
      sensed_wrench_(a) = (*joints.base_wrench)(a) + base_offset_(a) +
                          (a < 3 ? p.base_force_noise : p.base_moment_noise) * normal_(random_);
  if (!sensed_q_.allFinite() || !sensed_v_.allFinite()) return;  // a plant fault: keep the observers as they were
  estimator_->observe(ArmSensorReadings{time, sensed_q_, sensed_v_, sensed_torque_, base ? &sensed_wrench_ : nullptr});
}

}  // namespace cfmpc

// See cfmpc/estimation/disturbance_estimator.hpp.

#include "cfmpc/estimation/disturbance_estimator.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "cfmpc/dynamics/kinematics.hpp"

namespace cfmpc {
namespace {

// [s] of the low-pass a jump of the unexplained residual is measured against.
constexpr double kJumpTimeConstant = 0.1;

void checkSettings(const DisturbanceEstimatorSettings& s) {
  const auto nonNegative = [](double value, const char* name, const char* unit) {
    if (!(std::isfinite(value) && value >= 0.0))
      throw std::invalid_argument(std::string("DisturbanceEstimatorSettings: ") + name + " = " + std::to_string(value) +
                                  ", expected finite and >= 0 " + unit);
  };
  nonNegative(s.remainder_time_constant, "remainder_time_constant", "s (0: no remainder)");
  nonNegative(s.tare_time, "tare_time", "s");
  nonNegative(s.contact_hold, "contact_hold", "s");
  nonNegative(s.output_time_constant, "output_time_constant", "s (0: no low-pass)");
  if (!(s.surprise > 0.0))
    throw std::invalid_argument("DisturbanceEstimatorSettings: surprise = " + std::to_string(s.surprise) +
                                ", expected > 0 N m (inf: learn whatever the residual)");
  if (!(s.learning_speed > 0.0))
    throw std::invalid_argument("DisturbanceEstimatorSettings: learning_speed = " + std::to_string(s.learning_speed) +
                                ", expected > 0 rad/s (inf: learn at any speed)");
  if (s.gravity_decimation < 1)
    throw std::invalid_argument("DisturbanceEstimatorSettings: gravity_decimation = " +
                                std::to_string(s.gravity_decimation) + ", expected >= 1");
}

}  // namespace

DisturbanceEstimator::DisturbanceEstimator(const Model& model, const DisturbanceEstimatorSettings& settings)
    : model_(model), settings_(settings), observer_(model_, settings.observer), data_(model_), jacobian_(3, model_.nv()) {
  checkSettings(settings_);
  if (model_.nq() > 31)
    throw std::invalid_argument("DisturbanceEstimator: " + std::to_string(model_.nq()) + " links, at most 31 (one bit each)");
  if (!settings_.gravity.links.empty()) gravity_ = std::make_unique<GravityParameterEstimator>(model_, settings_.gravity);
  if (!(settings_.significance >= 0.0))
    throw std::invalid_argument("DisturbanceEstimatorSettings: significance = " + std::to_string(settings_.significance) +
                                ", expected >= 0 standard deviations");
  const Eigen::Index p = gravity_ ? gravity_->parameters().size() : 0;
  handed_ = Eigen::VectorXd::Zero(p);
  rest_ = Eigen::VectorXd::Zero(p);
  const std::vector<int>& links = settings_.gravity.links;
  for (size_t i = 0; i < links.size(); ++i)
    if (links[i] == settings_.gravity.payload_link) payload_at_ = 4 * static_cast<Eigen::Index>(i);
  payload_.link = settings_.gravity.payload_link;
  const int nv = model_.nv();
  explained_ = Eigen::VectorXd::Zero(nv);
  gravity_error_ = Eigen::VectorXd::Zero(nv);
  remainder_ = Eigen::VectorXd::Zero(nv);
  disturbance_ = Eigen::VectorXd::Zero(nv);
  output_ = Eigen::VectorXd::Zero(nv);
  unexplained_ = Eigen::VectorXd::Zero(nv);
  unexplained_mean_ = Eigen::VectorXd::Zero(nv);
  jacobian_.setZero();
}

void DisturbanceEstimator::reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                                 double time) {
  if (!std::isfinite(time)) throw std::invalid_argument("DisturbanceEstimator::reset: time is not finite");
  observer_.reset(q, v);
  if (gravity_) gravity_->reset();
  remainder_.setZero();
  disturbance_.setZero();
  output_.setZero();
  handed_.setZero();
  payload_.mass = 0.0;
  payload_.center.setZero();
  unexplained_.setZero();
  unexplained_mean_.setZero();
  start_time_ = last_time_ = gravity_time_ = time;
  last_contact_change_ = last_jump_time_ = -1e300;
  contact_links_ = 0;
  samples_since_gravity_ = 0;
  learning_ = false;
  handed_on_ = false;
  ok_ = true;
}

const Eigen::VectorXd& DisturbanceEstimator::update(double time, const Eigen::Ref<const Eigen::VectorXd>& q,
                                                    const Eigen::Ref<const Eigen::VectorXd>& v,
                                                    const Eigen::Ref<const Eigen::VectorXd>& joint_torque,
                                                    Span<ContactFeedback> feedback) noexcept {
  learning_ = false;
  ok_ = std::isfinite(time) && q.size() == model_.nq() && v.size() == model_.nv() &&
        joint_torque.size() == model_.nv() && q.allFinite() && v.allFinite() && joint_torque.allFinite();
  if (!ok_) return output_;
  const Eigen::VectorXd& residual = observer_.update(q, v, joint_torque);
  forwardKinematics(model_, data_, q);
  explained_ = residual;
  std::uint32_t links = 0;
  for (const ContactFeedback& f : feedback) {
    if (f.link < 1 || f.link > model_.nq() || !f.point.allFinite() || !f.force.allFinite()) continue;
    const Transform& placement = data_.link_placement[static_cast<size_t>(f.link)];
    pointJacobian(data_, f.link, placement.inverse().act(f.point), jacobian_);
    explained_.noalias() -= jacobian_.transpose() * f.force;
    links |= std::uint32_t{1} << f.link;
  }
  if (links != contact_links_) last_contact_change_ = time;
  contact_links_ = links;
  const auto evaluate = [&] {
    disturbance_ = remainder_;
    if (gravity_) disturbance_ -= gravity_->gravityError(q);
  };
  evaluate();
  unexplained_ = explained_ - disturbance_;
  const double elapsed = std::max(0.0, time - last_time_);

  // The observer's residual is a lag of the truth (bandwidth K_O): its first 5/K_O are its transient.
  const double since_start = time - start_time_;
  const bool settled = since_start >= 5.0 / settings_.observer.gain;
  if (!settled) unexplained_mean_ = unexplained_;
  unexplained_mean_ += (1.0 - std::exp(-elapsed / kJumpTimeConstant)) * (unexplained_ - unexplained_mean_);
  if ((unexplained_ - unexplained_mean_).cwiseAbs().maxCoeff() > settings_.surprise) last_jump_time_ = time;
  const bool quiet = time - last_contact_change_ > settings_.contact_hold && time - last_jump_time_ > settings_.contact_hold;
  const bool slow = v.cwiseAbs().maxCoeff() < settings_.learning_speed;
  const bool free = links == 0 || settings_.learn_in_contact;
  learning_ = settled && (since_start < settings_.tare_time || (settings_.learn_after_tare && quiet && slow && free));
  if (learning_) {
    if (gravity_ && ++samples_since_gravity_ >= settings_.gravity_decimation) {
      gravity_error_ = -explained_;
      gravity_->add(q, gravity_error_, time - gravity_time_);
      gravity_time_ = time;
      samples_since_gravity_ = 0;
    }
    if (settings_.remainder_time_constant > 0.0) {
      const double alpha = 1.0 - std::exp(-elapsed / settings_.remainder_time_constant);
      // The remainder is what the gravity estimate leaves of the error: r − Σ Jᵀλ̃ + Y Δφ̂.
      remainder_ += alpha * (explained_ - (disturbance_ - remainder_) - remainder_);
    }
    evaluate();
  }
  // Nothing is handed on before the tare has seen the arm at rest long enough, unless a load-data
  // determination has: its estimate is handed on at once, in full.
  const bool calibrated = gravity_ && !settings_.gravity.calibration.empty();
  if (since_start < settings_.tare_time && !calibrated) {
    last_time_ = time;
    return output_;
  }
  const double alpha = settings_.output_time_constant > 0.0 && (handed_on_ || !calibrated)
                           ? 1.0 - std::exp(-elapsed / settings_.output_time_constant)
                           : 1.0;
  handed_on_ = true;
  if (gravity_) {
    const Eigen::VectorXd& phi = gravity_->parameters();
    // All the parameters together, where the torque they predict at q is significant on any joint:
    // the torque is what the samples know (a mass and its first moment, a link's mass and its
    // neighbour's at the same point, are known only together), and a model without error then
    // hands on nothing.
    const bool significant = gravity_->significantAt(q, settings_.significance);
    for (Eigen::Index i = 0; i < phi.size(); ++i) handed_(i) += alpha * ((significant ? phi(i) : 0.0) - handed_(i));
    rest_ = handed_;
    payload_.mass = 0.0;
    payload_.center.setZero();
    if (payload_at_ >= 0) {
      // Anything on that link that is no payload is an error like other links': d̂. Not a test of the
      // mass against its σ: at the wrist the link's mass and its neighbours' are known only together,
      // and the σ of each stays large where their sum, the weight gravity sees, is known well.
      const double mass = handed_(payload_at_);
      if (isPayload(mass, handed_.segment<3>(payload_at_ + 1), settings_.gravity)) {
        payload_.mass = mass;
        payload_.center = handed_.segment<3>(payload_at_ + 1) / mass;
        rest_.segment<4>(payload_at_).setZero();
      }
    }
  }
  const Eigen::VectorXd* rest_error = gravity_ ? &gravity_->gravityErrorOf(q, rest_) : nullptr;
  for (Eigen::Index i = 0; i < output_.size(); ++i) {
    const double target = remainder_(i) - (rest_error ? (*rest_error)(i) : 0.0);
    output_(i) += alpha * (target - output_(i));
  }
  last_time_ = time;
  return output_;
}

}  // namespace cfmpc

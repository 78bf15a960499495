// See cfmpc/estimation/disturbance_estimator.hpp.

#include "cfmpc/estimation/disturbance_estimator.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "cfmpc/dynamics/kinematics.hpp"

namespace cfmpc {
namespace {

void checkSettings(const DisturbanceEstimatorSettings& s) {
  const auto nonNegative = [](double value, const char* name, const char* unit) {
    if (!(std::isfinite(value) && value >= 0.0))
      throw std::invalid_argument(std::string("DisturbanceEstimatorSettings: ") + name + " = " + std::to_string(value) +
                                  ", expected finite and >= 0 " + unit);
  };
  nonNegative(s.remainder_time_constant, "remainder_time_constant", "s (0: no remainder)");
  nonNegative(s.tare_time, "tare_time", "s");
  nonNegative(s.contact_hold, "contact_hold", "s");
  if (!(s.surprise > 0.0))
    throw std::invalid_argument("DisturbanceEstimatorSettings: surprise = " + std::to_string(s.surprise) +
                                ", expected > 0 N m (inf: learn whatever the residual)");
  if (s.gravity_decimation < 1)
    throw std::invalid_argument("DisturbanceEstimatorSettings: gravity_decimation = " +
                                std::to_string(s.gravity_decimation) + ", expected >= 1");
}

}  // namespace

DisturbanceEstimator::DisturbanceEstimator(const Model& model, const DisturbanceEstimatorSettings& settings)
    : model_(model), settings_(settings), observer_(model_, settings.observer), data_(model_), jacobian_(3, model_.nv()) {
  checkSettings(settings_);
  if (!settings_.gravity.links.empty()) gravity_ = std::make_unique<GravityParameterEstimator>(model_, settings_.gravity);
  const int nv = model_.nv();
  explained_ = Eigen::VectorXd::Zero(nv);
  gravity_error_ = Eigen::VectorXd::Zero(nv);
  remainder_ = Eigen::VectorXd::Zero(nv);
  disturbance_ = Eigen::VectorXd::Zero(nv);
  unexplained_ = Eigen::VectorXd::Zero(nv);
  jacobian_.setZero();
}

void DisturbanceEstimator::reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                                 double time) {
  if (!std::isfinite(time)) throw std::invalid_argument("DisturbanceEstimator::reset: time is not finite");
  observer_.reset(q, v);
  if (gravity_) gravity_->reset();
  remainder_.setZero();
  disturbance_.setZero();
  unexplained_.setZero();
  start_time_ = last_time_ = gravity_time_ = time;
  last_contact_time_ = -1e300;
  samples_since_gravity_ = 0;
  learning_ = false;
  ok_ = true;
}

const Eigen::VectorXd& DisturbanceEstimator::update(double time, const Eigen::Ref<const Eigen::VectorXd>& q,
                                                    const Eigen::Ref<const Eigen::VectorXd>& v,
                                                    const Eigen::Ref<const Eigen::VectorXd>& applied_torque,
                                                    Span<ContactFeedback> feedback) noexcept {
  learning_ = false;
  ok_ = std::isfinite(time) && q.size() == model_.nq() && v.size() == model_.nv() &&
        applied_torque.size() == model_.nv() && q.allFinite() && v.allFinite() && applied_torque.allFinite();
  if (!ok_) return disturbance_;
  const Eigen::VectorXd& residual = observer_.update(q, v, applied_torque);
  forwardKinematics(model_, data_, q);
  explained_ = residual;
  for (const ContactFeedback& f : feedback) {
    if (f.link < 1 || f.link > model_.nq() || !f.point.allFinite() || !f.force.allFinite()) continue;
    const Transform& placement = data_.link_placement[static_cast<size_t>(f.link)];
    pointJacobian(data_, f.link, placement.inverse().act(f.point), jacobian_);
    explained_.noalias() -= jacobian_.transpose() * f.force;
    last_contact_time_ = time;
  }
  const auto evaluate = [&] {
    disturbance_ = remainder_;
    if (gravity_) disturbance_ -= gravity_->gravityError(q);
  };
  evaluate();
  unexplained_ = explained_ - disturbance_;

  // The observer's residual is a lag of the truth (bandwidth K_O): its first 5/K_O are its transient.
  const double since_start = time - start_time_;
  const bool settled = since_start >= 5.0 / settings_.observer.gain;
  const bool free = time - last_contact_time_ > settings_.contact_hold;
  learning_ = settled && (since_start < settings_.tare_time ||
                          (free && unexplained_.cwiseAbs().maxCoeff() <= settings_.surprise));
  if (learning_) {
    if (gravity_ && ++samples_since_gravity_ >= settings_.gravity_decimation) {
      gravity_error_ = -explained_;
      gravity_->add(q, gravity_error_, time - gravity_time_);
      gravity_time_ = time;
      samples_since_gravity_ = 0;
    }
    if (settings_.remainder_time_constant > 0.0) {
      const double alpha = 1.0 - std::exp(-std::max(0.0, time - last_time_) / settings_.remainder_time_constant);
      // The remainder is what the gravity estimate leaves of the error: r − Σ Jᵀλ̃ + Y Δφ̂.
      remainder_ += alpha * (explained_ - (disturbance_ - remainder_) - remainder_);
    }
    evaluate();
  }
  last_time_ = time;
  return disturbance_;
}

}  // namespace cfmpc

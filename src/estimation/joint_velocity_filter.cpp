// See cfmpc/estimation/joint_velocity_filter.hpp.

#include "cfmpc/estimation/joint_velocity_filter.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cfmpc {

JointVelocityFilter::JointVelocityFilter(int nq, const JointVelocityFilterSettings& settings) : settings_(settings) {
  if (nq < 1) throw std::invalid_argument("JointVelocityFilter: nq = " + std::to_string(nq) + ", expected >= 1");
  const double period = settings_.sample_period, cutoff = settings_.cutoff_frequency;
  if (!(std::isfinite(period) && period > 0.0))
    throw std::invalid_argument("JointVelocityFilterSettings: sample_period = " + std::to_string(period) +
                                " s, expected finite and > 0");
  if (!(std::isfinite(cutoff) && cutoff > 0.0 && cutoff <= 0.5 / period))
    throw std::invalid_argument("JointVelocityFilterSettings: cutoff_frequency = " + std::to_string(cutoff) +
                                " Hz, expected > 0 and at most the Nyquist frequency " + std::to_string(0.5 / period) + " Hz");
  beta_ = 1.0 - std::exp(-2.0 * M_PI * cutoff * period);
  previous_ = Eigen::VectorXd::Zero(nq);
  velocity_ = Eigen::VectorXd::Zero(nq);
}

void JointVelocityFilter::reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) {
  if (q.size() != previous_.size() || v.size() != velocity_.size() || !q.allFinite() || !v.allFinite())
    throw std::invalid_argument("JointVelocityFilter::reset: q and v must be finite and of size " +
                                std::to_string(previous_.size()));
  previous_ = q;
  velocity_ = v;
}

const Eigen::VectorXd& JointVelocityFilter::update(const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
  if (q.size() != previous_.size() || !q.allFinite()) return velocity_;
  const double inverse_period = 1.0 / settings_.sample_period;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const double difference = (q(i) - previous_(i)) * inverse_period;
    velocity_(i) += beta_ * (difference - velocity_(i));
    previous_(i) = q(i);
  }
  return velocity_;
}

}  // namespace cfmpc

// See cfmpc/sim/joint_encoder.hpp.

#include "cfmpc/sim/joint_encoder.hpp"

#include <cmath>
#include <stdexcept>

namespace cfmpc {

void JointEncoderSettings::validate(const std::string& where) const {
  const auto nonNegative = [&](double value, const char* name) {
    if (!(std::isfinite(value) && value >= 0.0))
      throw std::invalid_argument(where + ": " + name + " = " + std::to_string(value) + " rad, expected finite and >= 0");
  };
  nonNegative(resolution, "resolution");
  nonNegative(noise, "noise");
}

JointEncoder::JointEncoder(int nq, const JointEncoderSettings& settings) : settings_(settings) {
  if (nq < 1) throw std::invalid_argument("JointEncoder: nq = " + std::to_string(nq) + ", expected >= 1");
  settings_.validate("JointEncoderSettings");
  reading_ = Eigen::VectorXd::Zero(nq);
  reset();
}

void JointEncoder::reset() {
  random_.seed(settings_.seed);
  normal_.reset();
}

const Eigen::VectorXd& JointEncoder::read(const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
  if (q.size() != reading_.size() || !q.allFinite()) {
    if (q.size() == reading_.size()) reading_ = q;
    return reading_;
  }
  const double step = settings_.resolution;
  for (Eigen::Index i = 0; i < reading_.size(); ++i) {
    const double quantized = step > 0.0 ? step * std::round(q(i) / step) : q(i);
    reading_(i) = settings_.noise > 0.0 ? quantized + settings_.noise * normal_(random_) : quantized;
  }
  return reading_;
}

}  // namespace cfmpc

// See cfmpc/estimation/joint_torque_feedback.hpp.

#include "cfmpc/estimation/joint_torque_feedback.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cfmpc {

JointTorqueFeedback::JointTorqueFeedback(int nv, const JointTorqueFeedbackSettings& settings) : settings_(settings) {
  const auto positive = [](double value, const char* name) {
    if (!(std::isfinite(value) && value > 0.0))
      throw std::invalid_argument(std::string("JointTorqueFeedbackSettings: ") + name + " = " + std::to_string(value) +
                                  ", expected finite and > 0");
  };
  if (nv < 1) throw std::invalid_argument("JointTorqueFeedback: nv = " + std::to_string(nv) + ", expected >= 1");
  positive(settings_.limit, "limit [N m]");
  positive(settings_.sample_period, "sample_period [s]");
  if (!(std::isfinite(settings_.time_constant) && settings_.time_constant >= 0.0))
    throw std::invalid_argument("JointTorqueFeedbackSettings: time_constant = " + std::to_string(settings_.time_constant) +
                                " s, expected finite and >= 0 (0: no low-pass)");
  alpha_ = settings_.time_constant > 0.0 ? 1.0 - std::exp(-settings_.sample_period / settings_.time_constant) : 1.0;
  loss_ = Eigen::VectorXd::Zero(nv);
}

bool JointTorqueFeedback::update(const Eigen::Ref<const Eigen::VectorXd>& applied,
                                 const Eigen::Ref<const Eigen::VectorXd>& joint_torque) noexcept {
  if (applied.size() != loss_.size() || joint_torque.size() != loss_.size() || !applied.allFinite() ||
      !joint_torque.allFinite())
    return false;
  for (Eigen::Index i = 0; i < loss_.size(); ++i) {
    const double loss = applied(i) - joint_torque(i);
    loss_(i) = std::clamp(loss_(i) + alpha_ * (loss - loss_(i)), -settings_.limit, settings_.limit);
  }
  return true;
}

}  // namespace cfmpc

// See cfmpc/scenario/gravity_calibration.hpp.

#include "cfmpc/scenario/gravity_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/data.hpp"

namespace cfmpc {
namespace {

// The joint controller's closed loop per unit inertia: ω = 20 rad/s, critically damped, an integral
// of time constant 1 s (s³ + 40 s² + 400 s + 400: stable by Routh while the true inertia is no more
// than 40 times the one the gains are scaled by, 40 r · 400 r > 400 r).
constexpr double kStiffness = 400.0;  // [1/s²]
constexpr double kDamping = 40.0;     // [1/s]
constexpr double kIntegral = 400.0;   // [1/s³]
// [kg m²] added to each joint's inertia in the gains: the flange's own link turns on 1.4e-4 kg m²,
// and a 2 kg payload 7 cm off its axis makes that 70 times more; scaled by M alone the wrist would
// be left too soft to hold. With it a bare wrist is 15 times stiffer than designed, within what a
// 1 ms period carries (K_d r Δt = 0.6 < 2).
constexpr double kDesignInertia = 2e-3;
// [N m/rad], [N m/(rad s)]: a stiffness and an integral on every joint besides, in torque: a joint
// damped on its motor's side (the LWR's 0.5 N m s/rad) turns the wrist's inertia-scaled loop into a
// first-order lag of (M + I_d) K_p / d ≈ 1.7 1/s; with them it is 40 1/s.
constexpr double kJointStiffness = 20.0;
constexpr double kJointIntegral = 20.0;

void checkSettings(const Model& model, const GravityCalibrationSettings& s) {
  const auto positive = [](double value, const char* name) {
    if (!(std::isfinite(value) && value > 0.0))
      throw std::invalid_argument(std::string("GravityCalibrationSettings: ") + name + " = " + std::to_string(value) +
                                  ", expected finite and > 0");
  };
  positive(s.move_time, "move_time [s]");
  positive(s.average_time, "average_time [s]");
  positive(s.rest_speed, "rest_speed [rad/s]");
  positive(s.maximum_hold, "maximum_hold [s]");
  if (s.maximum_hold < s.settle_time + s.average_time)
    throw std::invalid_argument("GravityCalibrationSettings: maximum_hold = " + std::to_string(s.maximum_hold) +
                                " s, expected >= settle_time + average_time = " +
                                std::to_string(s.settle_time + s.average_time) + " s");
  if (!(std::isfinite(s.settle_time) && s.settle_time >= 0.0))
    throw std::invalid_argument("GravityCalibrationSettings: settle_time = " + std::to_string(s.settle_time) +
                                " s, expected finite and >= 0");
  for (size_t k = 0; k < s.poses.size(); ++k) {
    const Eigen::VectorXd& q = s.poses[k];
    if (q.size() != model.nq() || !q.allFinite())
      throw std::invalid_argument("GravityCalibrationSettings: poses[" + std::to_string(k) + "] has " +
                                  std::to_string(q.size()) + " values, expected " + std::to_string(model.nq()) +
                                  " finite joint angles");
    for (int i = 0; i < model.nq(); ++i)
      if (q(i) < model.positionLower()(i) || q(i) > model.positionUpper()(i))
        throw std::invalid_argument("GravityCalibrationSettings: poses[" + std::to_string(k) + "][" + std::to_string(i) +
                                    "] = " + std::to_string(q(i)) + " rad, beyond joint " + std::to_string(i + 1) +
                                    "'s limits [" + std::to_string(model.positionLower()(i)) + ", " +
                                    std::to_string(model.positionUpper()(i)) + "]");
  }
}

}  // namespace

std::vector<GravitySample> measureGravityCalibration(Plant& plant, const GravityCalibrationSettings& settings) {
  const Model& model = plant.model();
  checkSettings(model, settings);
  const int n = model.nv();
  const double period = plant.controlPeriod();
  Data data(model);
  Eigen::VectorXd integral = Eigen::VectorXd::Zero(n), torque(n), error(n), acceleration(n);
  std::vector<GravitySample> samples;
  const PlantStep* step = &plant.last();
  for (size_t k = 0; k < settings.poses.size(); ++k) {
    const std::string where = "gravity calibration, pose " + std::to_string(k);
    const Eigen::VectorXd from = step->q, to = settings.poses[k];
    const long move = std::lround(settings.move_time / period), settle = std::lround(settings.settle_time / period);
    const long average = std::max(1L, std::lround(settings.average_time / period));
    const long last = move + std::lround(settings.maximum_hold / period);
    GravitySample sample{Eigen::VectorXd::Zero(model.nq()), Eigen::VectorXd::Zero(n)};
    double fastest = 0.0;
    long averaged = 0;
    for (long i = 0;; ++i) {
      // Minimum jerk: s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ with its first two derivatives.
      const double tau = std::min(1.0, static_cast<double>(i) / static_cast<double>(std::max(1L, move)));
      const double s = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
      const double ds = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / settings.move_time;
      const double dds = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / (settings.move_time * settings.move_time);
      error = from + s * (to - from) - step->q;
      integral += period * error;
      acceleration = dds * (to - from) + kStiffness * error + kIntegral * integral + kDamping * (ds * (to - from) - step->v);
      gravityTorque(model, data, step->q);
      torque = data.gravity_torque;
      crba(model, data, step->q);
      data.M.diagonal().array() += kDesignInertia;
      torque.noalias() += data.M * acceleration;
      torque += kJointStiffness * error + kJointIntegral * integral;
      step = &plant.step(torque);
      if (step->status != PlantStatus::Ok)
        throw std::runtime_error(where + ": the plant failed (" +
                                 (step->status == PlantStatus::InvalidCommand ? "invalid command" : "dynamics failed") + ")");
      if (!step->contacts.empty())
        throw std::runtime_error(where + ": link " + std::to_string(step->contacts[0].link) +
                                 " touches the world; choose poses (and paths between them) clear of it");
      if (i < move + settle) continue;
      // Averaged over windows of average_time until one is at rest.
      sample.q += step->q;
      sample.gravity_error += step->report->joint_torque;
      fastest = std::max(fastest, step->v.cwiseAbs().maxCoeff());
      if (++averaged < average) continue;
      if (fastest <= settings.rest_speed) break;
      if (i >= last)
        throw std::runtime_error(where + ": a joint still moves at " + std::to_string(fastest) + " rad/s after " +
                                 std::to_string(settings.maximum_hold) + " s of hold, more than rest_speed " +
                                 std::to_string(settings.rest_speed) + " rad/s");
      sample.q.setZero();
      sample.gravity_error.setZero();
      fastest = 0.0;
      averaged = 0;
    }
    sample.q /= static_cast<double>(average);
    sample.gravity_error /= static_cast<double>(average);
    gravityTorque(model, data, sample.q);
    sample.gravity_error -= data.gravity_torque;  // e = τ_J − g(q) = g_true(q) − g(q) at rest
    samples.push_back(sample);
  }
  return samples;
}

}  // namespace cfmpc

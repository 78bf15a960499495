// The joint velocity from encoder readings: against the filter's closed-form responses (a ramp's
// step response, a sine's gain and phase from the transfer function), the noise it leaves, and bad
// settings named.

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>
#include <string>

#include "cfmpc/estimation/joint_velocity_filter.hpp"

namespace cfmpc {
namespace {

constexpr double kPeriod = 1e-3;

TEST(JointVelocityFilter, ARampsVelocityIsApproachedGeometrically) {
  JointVelocityFilter filter(2, JointVelocityFilterSettings{100.0, kPeriod});
  const double beta = 1.0 - std::exp(-2.0 * M_PI * 100.0 * kPeriod);
  EXPECT_DOUBLE_EQ(filter.gain(), beta);
  const Eigen::Vector2d rate(0.8, -1.5), q0(0.2, -0.1);
  filter.reset(q0, Eigen::Vector2d::Zero());
  for (int k = 1; k <= 200; ++k) {
    const Eigen::Vector2d q = q0 + rate * (k * kPeriod);
    const Eigen::VectorXd& v = filter.update(q);
    const double expected = 1.0 - std::pow(1.0 - beta, k);  // v̂_k = a (1 − (1 − β)^k)
    EXPECT_NEAR(v(0), rate(0) * expected, 1e-9) << k;
    EXPECT_NEAR(v(1), rate(1) * expected, 1e-9) << k;
  }
}

TEST(JointVelocityFilter, ASinesVelocityHasTheTransferFunctionsGainAndPhase) {
  for (const double cutoff : {20.0, 100.0, 400.0}) {
    JointVelocityFilter filter(1, JointVelocityFilterSettings{cutoff, kPeriod});
    const double omega = 2.0 * M_PI * 5.0;  // a 5 Hz motion
    filter.reset(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, omega));
    // After the transient, fit v̂ = a sin ωt + b cos ωt over 10 whole periods.
    double ss = 0, sc = 0, cc = 0, vs = 0, vc = 0;
    for (int k = 1; k <= 4000; ++k) {
      const double t = k * kPeriod;
      const double v = filter.update(Eigen::VectorXd::Constant(1, std::sin(omega * t)))(0);
      if (k <= 2000) continue;
      const double s = std::sin(omega * t), c = std::cos(omega * t);
      ss += s * s, sc += s * c, cc += c * c, vs += v * s, vc += v * c;
    }
    const double det = ss * cc - sc * sc;
    const double a = (vs * cc - vc * sc) / det, b = (vc * ss - vs * sc) / det;
    // H(z) = β (1 − z⁻¹) / (Δ (1 − (1 − β) z⁻¹)) at z = e^{jωΔ}; q = Im e^{jωt} gives v̂ = Im(H e^{jωt}).
    const double beta = filter.gain();
    const std::complex<double> z = std::polar(1.0, omega * kPeriod);
    const std::complex<double> h = beta * (1.0 - 1.0 / z) / (kPeriod * (1.0 - (1.0 - beta) / z));
    EXPECT_NEAR(a, h.real(), 1e-9 * omega) << cutoff;  // Im(H e^{jωt}) = Re H sin ωt + Im H cos ωt
    EXPECT_NEAR(b, h.imag(), 1e-9 * omega) << cutoff;
  }
}

TEST(JointVelocityFilter, WhiteReadingNoiseLeavesItsPredictedSpread) {
  const double sigma = 1e-5;
  for (const double cutoff : {30.0, 200.0}) {
    JointVelocityFilter filter(1, JointVelocityFilterSettings{cutoff, kPeriod});
    filter.reset(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
    std::mt19937_64 random(11);
    std::normal_distribution<double> noise(0.0, sigma);
    const int samples = 100000;
    double squares = 0.0;
    for (int k = 0; k < samples; ++k) {
      const double v = filter.update(Eigen::VectorXd::Constant(1, noise(random)))(0);
      squares += v * v;
    }
    const double beta = filter.gain();
    const double predicted = beta * std::sqrt(2.0 / (2.0 - beta)) * sigma / kPeriod;
    EXPECT_NEAR(std::sqrt(squares / samples) / predicted, 1.0, 0.03) << cutoff;
  }
}

TEST(JointVelocityFilter, BadReadingsChangeNothingAndBadSettingsAreNamed) {
  JointVelocityFilter filter(2, JointVelocityFilterSettings{});
  filter.reset(Eigen::Vector2d(0.1, 0.2), Eigen::Vector2d(0.5, -0.5));
  EXPECT_EQ(filter.update(Eigen::Vector2d(std::nan(""), 0.0)), Eigen::VectorXd(Eigen::Vector2d(0.5, -0.5)));
  EXPECT_EQ(filter.update(Eigen::VectorXd::Zero(3)), Eigen::VectorXd(Eigen::Vector2d(0.5, -0.5)));
  const auto message = [](const JointVelocityFilterSettings& settings) {
    try {
      JointVelocityFilter(7, settings);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({600.0, kPeriod}).find("cutoff_frequency = 600.000000 Hz, expected > 0 and at most the Nyquist"),
            std::string::npos)
      << message({600.0, kPeriod});
  EXPECT_NE(message({100.0, 0.0}).find("sample_period = 0.000000 s"), std::string::npos);
  EXPECT_THROW(filter.reset(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

}  // namespace
}  // namespace cfmpc

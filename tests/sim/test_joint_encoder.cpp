// The joint encoders' model: readings on the resolution's grid within half a step of the truth, the
// noise's moments, its sequence fixed by the seed, and bad settings named.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "cfmpc/sim/joint_encoder.hpp"

namespace cfmpc {
namespace {

TEST(JointEncoder, ReadingsLieOnTheResolutionsGridWithinHalfAStep) {
  const double step = 1.745e-4;  // the LWR's link-side sensor, 0.01°
  JointEncoder encoder(7, JointEncoderSettings{step, 0.0, 1});
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> angle(-2.9, 2.9);
  Eigen::VectorXd q(7);
  for (int trial = 0; trial < 1000; ++trial) {
    for (int i = 0; i < 7; ++i) q(i) = angle(random);
    const Eigen::VectorXd& reading = encoder.read(q);
    for (int i = 0; i < 7; ++i) {
      const double steps = reading(i) / step;
      EXPECT_NEAR(steps, std::round(steps), 1e-6) << q(i);
      EXPECT_LE(std::abs(reading(i) - q(i)), 0.5 * step * (1.0 + 1e-9)) << q(i);
    }
  }
  q.setConstant(0.0149 * step / 0.01);  // 1.49 steps
  EXPECT_DOUBLE_EQ(encoder.read(q)(0), step);
  q.setConstant(-1.51 * step);
  EXPECT_DOUBLE_EQ(encoder.read(q)(0), -2.0 * step);
}

TEST(JointEncoder, AnIdealEncoderReadsTheTruth) {
  JointEncoder encoder(3, JointEncoderSettings{});
  const Eigen::Vector3d q(0.1234567890123, -2.5, 1e-9);
  EXPECT_EQ(encoder.read(q), Eigen::VectorXd(q));
}

TEST(JointEncoder, NoiseHasItsStandardDeviationAndTheSeedFixesItsSequence) {
  const double sigma = 2e-5;
  JointEncoder encoder(1, JointEncoderSettings{0.0, sigma, 7});
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(1, 0.3);
  const int samples = 40000;
  double sum = 0.0, squares = 0.0;
  Eigen::VectorXd first(5);
  for (int k = 0; k < samples; ++k) {
    const double e = encoder.read(q)(0) - 0.3;
    if (k < 5) first(k) = e;
    sum += e;
    squares += e * e;
  }
  const double mean = sum / samples, deviation = std::sqrt(squares / samples - mean * mean);
  EXPECT_LT(std::abs(mean), 4.0 * sigma / std::sqrt(samples));
  EXPECT_NEAR(deviation / sigma, 1.0, 0.02);  // 4σ of the estimate's spread, 1/√(2N)
  encoder.reset();
  for (int k = 0; k < 5; ++k) EXPECT_EQ(encoder.read(q)(0) - 0.3, first(k));
  JointEncoder other(1, JointEncoderSettings{0.0, sigma, 8});
  EXPECT_NE(other.read(q)(0) - 0.3, first(0));
}

TEST(JointEncoder, ABadReadingIsPassedOnAndBadSettingsAreNamed) {
  JointEncoder encoder(2, JointEncoderSettings{1e-3, 0.0, 1});
  const Eigen::Vector2d bad(0.1, std::nan(""));
  EXPECT_TRUE(std::isnan(encoder.read(bad)(1)));  // the plant reports the fault, not the encoder
  const auto message = [](const JointEncoderSettings& settings) {
    try {
      JointEncoder(7, settings);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({-1e-4, 0.0, 1}).find("resolution = -0.000100 rad, expected finite and >= 0"), std::string::npos)
      << message({-1e-4, 0.0, 1});
  EXPECT_NE(message({0.0, std::nan(""), 1}).find("noise = nan"), std::string::npos);
  EXPECT_THROW(JointEncoder(0, JointEncoderSettings{}), std::invalid_argument);
}

}  // namespace
}  // namespace cfmpc

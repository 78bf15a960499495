// The gravity-parameter identification (estimation/gravity_parameter_estimator.hpp): a payload of
// known mass and center on the LWR's flange (and the iiwa's: tests/support/arms.hpp), from the
// gravity error at static poses. On exact data
// the estimate is the truth to 1e-9 (the prior, at σ = 1e-6 N m of noise, moves it by ~1e-14); on
// noisy data its error has the covariance the estimator reports (the normalised errors of 200 draws
// have a variance within the χ² bounds of that many draws); the online memory follows a payload
// that changes, and an unexcited direction never loses its prior.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "cfmpc/dynamics/gravity_regressor.hpp"
#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/estimation/gravity_parameter_estimator.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/sim/model_errors.hpp"
#include "support/arms.hpp"
#include "support/random_states.hpp"

namespace cfmpc {
namespace {

const Model& lwr() {
  static const Model model = loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf");
  return model;
}

ModelErrors payloadOf(double mass, const Eigen::Vector3d& center_in_flange, const std::string& flange = "lwr_flange") {
  ModelErrors e;
  e.payload_mass = mass;
  e.payload_center = center_in_flange;
  e.payload_frame = flange;
  return e;
}

// g_true(q) − g(q) at `poses` random configurations, plus white noise of σ `noise` on every joint.
std::vector<GravitySample> samples(const Model& nominal, const Model& truth, int poses, double noise, unsigned seed) {
  test::RandomStates random(nominal, seed);
  std::mt19937 rng(seed + 1);
  std::normal_distribution<double> normal(0.0, noise);
  Data data(nominal), true_data(truth);
  std::vector<GravitySample> out;
  for (int i = 0; i < poses; ++i) {
    GravitySample s;
    s.q = random.configuration();
    s.gravity_error = gravityTorque(truth, true_data, s.q) - gravityTorque(nominal, data, s.q);
    if (noise > 0.0)
      for (Eigen::Index j = 0; j < s.gravity_error.size(); ++j) s.gravity_error(j) += normal(rng);
    out.push_back(s);
  }
  return out;
}

std::vector<GravitySample> samples(const Model& truth, int poses, double noise, unsigned seed) {
  return samples(lwr(), truth, poses, noise, seed);
}

GravityParameterSettings payloadSettings(double noise) {
  GravityParameterSettings s;
  s.links = {7};
  s.payload_link = 7;
  s.torque_noise = noise;
  return s;
}

// On each arm: the identification is exact on any arm whose poses excite the payload.
class GravityParameterEstimatorOnEachArm : public ::testing::TestWithParam<test::Arm> {};

TEST_P(GravityParameterEstimatorOnEachArm, IdentifiesAPayloadExactlyFromStaticPoses) {
  const Model& model = *GetParam().model();
  const Eigen::Vector3d center(0.03, -0.06, 0.07);
  const ModelErrors errors = payloadOf(1.7, center, GetParam().end_effector_frame);
  const Model truth = withMassErrors(model, errors);
  const GravityParameterEstimator estimate =
      identifyGravityParameters(model, payloadSettings(1e-6), samples(model, truth, 8, 0.0, 3));
  int link = 0;
  const Inertia payload = errors.payload(model, link);
  const PayloadEstimate p = estimate.payload(0);
  EXPECT_EQ(p.link, 7);
  EXPECT_EQ(link, 7);
  EXPECT_NEAR(p.mass, 1.7, 1e-9);
  EXPECT_LT((p.center - payload.com).norm(), 1e-9);
  EXPECT_EQ(estimate.samples(), 8);
}

// Every link's mass off by up to ±10 % besides the payload: identified over every link, the estimate
// predicts the gravity error at configurations it never saw (what the controller needs), exactly.
TEST_P(GravityParameterEstimatorOnEachArm, PredictsTheGravityErrorOfEveryLinkAtNewConfigurations) {
  const Model& model = *GetParam().model();
  ModelErrors errors = payloadOf(0.8, Eigen::Vector3d(-0.02, 0.05, 0.04), GetParam().end_effector_frame);
  errors.link_mass_scale = (Eigen::VectorXd(7) << 1.08, 0.93, 1.1, 0.91, 1.05, 0.96, 1.02).finished();
  const Model truth = withMassErrors(model, errors);
  GravityParameterSettings settings = payloadSettings(1e-6);
  settings.links = {1, 2, 3, 4, 5, 6, 7};
  GravityParameterEstimator estimate = identifyGravityParameters(model, settings, samples(model, truth, 40, 0.0, 5));
  for (const GravitySample& s : samples(model, truth, 20, 0.0, 99)) {
    const Eigen::VectorXd predicted = estimate.gravityError(s.q);
    EXPECT_LT((predicted - s.gravity_error).cwiseAbs().maxCoeff(), 1e-7) << s.q.transpose();
  }
}

// With noise σ on the samples the estimate's error follows its reported covariance: over 200 draws
// the variance of (m̂ − m)/σ_m lies within the two-sided 99.9 % χ² bounds for 200 draws, 0.70–1.36.
TEST(GravityParameterEstimator, NoisyDataGivesTheReportedUncertainty) {
  const double noise = 0.05;
  const Model truth = withMassErrors(lwr(), payloadOf(1.2, Eigen::Vector3d(0.0, 0.02, 0.06)));
  double sum2 = 0.0;
  const int draws = 200;
  for (int d = 0; d < draws; ++d) {
    const GravityParameterEstimator e = identifyGravityParameters(lwr(), payloadSettings(noise), samples(truth, 6, noise, 100 + d));
    const PayloadEstimate p = e.payload(0);
    const double z = (p.mass - 1.2) / p.mass_sigma;
    sum2 += z * z;
    EXPECT_LT(std::abs(p.mass - 1.2), 5.0 * p.mass_sigma);
  }
  const double variance = sum2 / draws;
  EXPECT_GT(variance, 0.70);
  EXPECT_LT(variance, 1.36);
  std::printf("normalised mass error variance over %d draws: %.3f\n", draws, variance);
}

// Online, with a memory: the payload changes from 0.5 to 1.5 kg; a few memories later the estimate
// is the new one. At one static pose forever, the directions that pose does not excite keep their
// prior's variance (no wind-up), however long.
TEST(GravityParameterEstimator, OnlineMemoryFollowsAChangeAndDoesNotWindUp) {
  GravityParameterSettings settings = payloadSettings(0.01);
  settings.memory = 0.5;
  GravityParameterEstimator estimator(lwr(), settings);
  const Model light = withMassErrors(lwr(), payloadOf(0.5, Eigen::Vector3d(0, 0, 0.05)));
  const Model heavy = withMassErrors(lwr(), payloadOf(1.5, Eigen::Vector3d(0, 0, 0.05)));
  const std::vector<GravitySample> before = samples(light, 400, 0.0, 7), after = samples(heavy, 400, 0.0, 8);
  for (const GravitySample& s : before) ASSERT_TRUE(estimator.add(s.q, s.gravity_error, 0.01));
  EXPECT_NEAR(estimator.payload(0).mass, 0.5, 1e-3);
  for (const GravitySample& s : after) ASSERT_TRUE(estimator.add(s.q, s.gravity_error, 0.01));
  EXPECT_NEAR(estimator.payload(0).mass, 1.5, 1e-3);  // 4 s of samples: 8 memories

  GravityParameterEstimator still(lwr(), settings);
  const Eigen::VectorXd prior = still.standardDeviations();
  const GravitySample one = before.front();
  for (int i = 0; i < 20000; ++i) ASSERT_TRUE(still.add(one.q, one.gravity_error, 0.01));
  const Eigen::VectorXd sigma = still.standardDeviations();
  for (Eigen::Index i = 0; i < sigma.size(); ++i) EXPECT_LE(sigma(i), prior(i) * (1.0 + 1e-9)) << i;
  // and what the pose does excite is known: the gravity error there is predicted.
  EXPECT_LT((still.gravityError(one.q) - one.gravity_error).cwiseAbs().maxCoeff(), 1e-3);
}

// A load-data determination in the settings is the prior: the estimate starts from the static
// identification of its samples (to 1e-12), reset returns to it, and a memory forgets toward it. After
// samples of another payload, one sample a hundred memories later leaves the calibration and that
// sample alone.
TEST(GravityParameterEstimator, ACalibrationIsThePriorItStartsFromAndForgetsToward) {
  const Model light = withMassErrors(lwr(), payloadOf(0.5, Eigen::Vector3d(0.02, 0, 0.05)));
  const Model heavy = withMassErrors(lwr(), payloadOf(1.5, Eigen::Vector3d(0, -0.03, 0.05)));
  GravityParameterSettings settings = payloadSettings(0.01);
  settings.calibration = samples(light, 8, 0.0, 11);
  const GravityParameterEstimator identified = identifyGravityParameters(lwr(), payloadSettings(0.01), settings.calibration);
  settings.memory = 0.5;
  GravityParameterEstimator estimator(lwr(), settings);
  EXPECT_LT((estimator.parameters() - identified.parameters()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((estimator.standardDeviations() - identified.standardDeviations()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(estimator.samples(), 0);
  for (const GravitySample& s : samples(heavy, 400, 0.0, 12)) ASSERT_TRUE(estimator.add(s.q, s.gravity_error, 0.01));
  EXPECT_GT(estimator.payload(0).mass, 1.0);  // it learned the heavy one
  const GravitySample late = samples(light, 1, 0.0, 13).front();
  ASSERT_TRUE(estimator.add(late.q, late.gravity_error, 50.0));
  std::vector<GravitySample> both = settings.calibration;
  both.push_back(late);
  const GravityParameterEstimator expected = identifyGravityParameters(lwr(), payloadSettings(0.01), both);
  EXPECT_LT((estimator.parameters() - expected.parameters()).cwiseAbs().maxCoeff(), 1e-9);
  estimator.reset();
  EXPECT_LT((estimator.parameters() - identified.parameters()).cwiseAbs().maxCoeff(), 1e-12);

  settings.calibration[3].gravity_error(2) = std::nan("");
  try {
    GravityParameterEstimator bad(lwr(), settings);
    ADD_FAILURE() << "a non-finite calibration sample was taken";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("calibration[3]"), std::string::npos) << error.what();
  }
}

// What the samples know of the torque at q: √diag(Y Σ Yᵀ), against the covariance and the
// regressor computed apart. Every link identified from three poses (21 torques for 24 parameters):
// the torque at the poses is known to within a sample's noise.
TEST(GravityParameterEstimator, TheTorquesDeviationIsTheCovarianceThroughTheRegressor) {
  GravityParameterSettings settings = payloadSettings(0.05);
  settings.links = {2, 3, 4, 5, 6, 7};
  const std::vector<GravitySample> poses = samples(lwr(), 3, 0.0, 21);
  GravityParameterEstimator estimator = identifyGravityParameters(lwr(), settings, poses);
  const Eigen::MatrixXd covariance = estimator.covariance();
  Data data(lwr());
  Eigen::MatrixXd Y(7, 24);
  for (const Eigen::VectorXd& q : {poses[0].q, samples(lwr(), 1, 0.0, 22).front().q}) {
    forwardKinematics(lwr(), data, q);
    gravityRegressor(lwr(), data, settings.links, Y);
    const Eigen::VectorXd expected = (Y * covariance * Y.transpose()).diagonal().cwiseSqrt();
    const Eigen::VectorXd deviation = estimator.gravityErrorDeviation(q);
    EXPECT_LT((deviation - expected).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, expected.maxCoeff()));
  }
  const Eigen::VectorXd at_a_pose = estimator.gravityErrorDeviation(poses[0].q);
  EXPECT_LT(at_a_pose.maxCoeff(), 0.05);
}

TEST(GravityParameterEstimator, RefusesNonFiniteSamplesAndBadSettings) {
  GravityParameterEstimator estimator(lwr(), payloadSettings(0.1));
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7), e = Eigen::VectorXd::Zero(7);
  e(2) = std::nan("");
  EXPECT_FALSE(estimator.add(q, e));
  EXPECT_FALSE(estimator.add(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(7)));
  EXPECT_EQ(estimator.samples(), 0);
  const auto message = [](GravityParameterSettings s) {
    try {
      GravityParameterEstimator bad(lwr(), s);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  GravityParameterSettings s = payloadSettings(0.1);
  s.links = {};
  EXPECT_NE(message(s).find("links is empty"), std::string::npos) << message(s);
  s = payloadSettings(0.1);
  s.links = {7, 9};
  EXPECT_NE(message(s).find("links[1] = 9"), std::string::npos) << message(s);
  s = payloadSettings(0.1);
  s.links = {7, 7};
  EXPECT_NE(message(s).find("listed twice"), std::string::npos) << message(s);
  s = payloadSettings(0.1);
  s.payload_link = 6;
  EXPECT_NE(message(s).find("payload_link = 6"), std::string::npos) << message(s);
  s = payloadSettings(-1.0);
  EXPECT_NE(message(s).find("torque_noise"), std::string::npos) << message(s);
  EXPECT_THROW(identifyGravityParameters(lwr(), payloadSettings(0.1), {GravitySample{q, Eigen::VectorXd::Zero(3)}}),
               std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Arms, GravityParameterEstimatorOnEachArm, ::testing::ValuesIn(test::arms()), test::ArmName());

}  // namespace
}  // namespace cfmpc

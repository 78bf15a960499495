// The offset-free MPC's disturbance estimate (estimation/disturbance_estimator.hpp), on readings of an
// arm held at rest whose truth differs from the model: a constant joint torque the model misses
// (the remainder), a payload at the flange (the gravity parameters, handed on as a point mass), what
// happens at a contact's onset (nothing learned), and what an arm as modelled hands on (nothing).
// At rest with v = 0 the observer's residual is the missing torque through the lag 1 − K_O Δ, so the
// estimates converge as the closed forms say.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/estimation/disturbance_estimator.hpp"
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

const Eigen::VectorXd kPose = (Eigen::VectorXd(7) << 0.1, -0.5, 0.2, 1.3, -0.1, -0.7, 0.3).finished();
constexpr double kPeriod = 1e-3;

DisturbanceEstimatorSettings settings() {
  DisturbanceEstimatorSettings s;
  s.observer.sample_period = kPeriod;
  return s;
}

// `seconds` of readings at rest at q with the link-side torque `tau`, and `feedback`.
void holdAt(DisturbanceEstimator& e, const Eigen::VectorXd& q, double& t, double seconds, const Eigen::VectorXd& tau,
            const std::vector<ContactFeedback>& feedback = {}) {
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  for (long k = 0, ticks = std::lround(seconds / kPeriod); k < ticks; ++k) {
    t += kPeriod;
    e.update(t, q, v, tau, feedback);
  }
}

void hold(DisturbanceEstimator& e, double& t, double seconds, const Eigen::VectorXd& tau,
          const std::vector<ContactFeedback>& feedback = {}) {
  holdAt(e, kPose, t, seconds, tau, feedback);
}

// The two closed forms below on each arm (tests/support/arms.hpp), kPose carried over to it.
class DisturbanceEstimatorOnEachArm : public ::testing::TestWithParam<test::Arm> {};

// A constant torque c the model misses (the joints' sensors read g(q) − c at rest): the remainder
// learns r = c, handed on after the tare as d̂ → c with the time constants τ_d and τ_o, to 1e-6 N m
// after 20 of them (e^-20 of 3 N m).
TEST_P(DisturbanceEstimatorOnEachArm, LearnsAKnownConstantTorque) {
  const Model& model = *GetParam().model();
  const Eigen::VectorXd q = GetParam().carried(kPose);
  DisturbanceEstimatorSettings s = settings();
  s.remainder_time_constant = 0.5;
  DisturbanceEstimator e(model, s);
  Data data(model);
  const Eigen::VectorXd c = (Eigen::VectorXd(7) << 0.5, -2.0, 1.0, 3.0, -0.4, 0.2, 0.1).finished();
  const Eigen::VectorXd tau = gravityTorque(model, data, q) - c;
  double t = 0.0;
  e.reset(q, Eigen::VectorXd::Zero(7), t);
  holdAt(e, q, t, 0.5, tau);
  EXPECT_EQ(e.disturbance(), Eigen::VectorXd::Zero(7));  // nothing before the tare ends (1 s)
  holdAt(e, q, t, 9.5, tau);
  EXPECT_LT((e.disturbance() - c).cwiseAbs().maxCoeff(), 1e-6) << e.disturbance().transpose();
  EXPECT_TRUE(e.learning());
  EXPECT_EQ(e.payload().mass, 0.0);  // no gravity links
}

// A payload at the flange, the truth's weight in the sensed torque: identified during the tare, it is
// handed on as a point mass for the controller's model (mass within 5 %; exact data), and d̂ then
// holds nothing of it. One pose loads the center only where gravity's lever acts: the torque the
// payload makes there is what is identified (its center in full needs poses that turn it, as in
// test_estimation_gravity_parameter_estimator).
TEST_P(DisturbanceEstimatorOnEachArm, HandsAPayloadOnAsAPointMass) {
  const Model& model = *GetParam().model();
  const Eigen::VectorXd q = GetParam().carried(kPose);
  DisturbanceEstimatorSettings s = settings();
  s.gravity.links = {7};
  s.gravity.payload_link = 7;
  DisturbanceEstimator e(model, s);
  ModelErrors errors;
  errors.payload_mass = 1.0;
  errors.payload_center = Eigen::Vector3d(0.0, 0.0, 0.05);
  errors.payload_frame = GetParam().end_effector_frame;
  const Model truth = withMassErrors(model, errors);
  Data data(truth);
  const Eigen::VectorXd tau = gravityTorque(truth, data, q);
  double t = 0.0;
  e.reset(q, Eigen::VectorXd::Zero(7), t);
  holdAt(e, q, t, 3.0, tau);
  int link = 0;
  const Inertia truth_payload = errors.payload(model, link);
  EXPECT_EQ(e.payload().link, 7);
  EXPECT_NEAR(e.payload().mass, 1.0, 0.05);
  std::printf("one pose: mass %.4f kg, center (%.4f, %.4f, %.4f) m, truth (%.4f, %.4f, %.4f) m\n", e.payload().mass,
              e.payload().center.x(), e.payload().center.y(), e.payload().center.z(), truth_payload.com.x(),
              truth_payload.com.y(), truth_payload.com.z());
  EXPECT_LT(e.disturbance().cwiseAbs().maxCoeff(), 1e-12);
  // The weight it explains is the sensed one at this pose, to the prior's pull.
  Data nominal(model);
  const Eigen::VectorXd error = tau - gravityTorque(model, nominal, q);
  GravityParameterEstimator gravity = *e.gravity();  // a copy: its prediction uses its own scratch
  EXPECT_LT((gravity.gravityError(q) - error).cwiseAbs().maxCoeff(), 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Arms, DisturbanceEstimatorOnEachArm, ::testing::ValuesIn(test::arms()), test::ArmName());

// A contact after the tare: its torque arrives in the residual within the observer's 10 ms. Unannounced
// it is a jump, and nothing is learned for contact_hold; announced by feedback that explains it
// (learn_in_contact off), nothing is learned while the feedback lasts. The estimate handed on moves
// only by what the ms before the jump is seen teach: a few samples of Δ/τ_d = 1/500 of less than
// `surprise` each, under 0.01 N m.
TEST(DisturbanceEstimator, LearnsNothingAtAContactsOnset) {
  DisturbanceEstimatorSettings s = settings();
  s.remainder_time_constant = 0.5;
  DisturbanceEstimator e(lwr(), s);
  Data data(lwr());
  const Eigen::VectorXd c = Eigen::VectorXd::Constant(7, 0.3);
  const Eigen::VectorXd g = gravityTorque(lwr(), data, kPose);
  double t = 0.0;
  e.reset(kPose, Eigen::VectorXd::Zero(7), t);
  hold(e, t, 8.0, g - c);
  const Eigen::VectorXd learned = e.disturbance();
  // A 20 N push on link 4: its joint torque Jᵀ f, which the sensors on the links do not read, is in
  // the residual as what the drives had to hold.
  forwardKinematics(lwr(), data, kPose);
  const Eigen::Vector3d point_in_link(0.0, 0.06, 0.1), force(0.0, -20.0, 5.0);
  Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, 7);
  pointJacobian(data, 4, point_in_link, J);
  const Eigen::VectorXd push = J.transpose() * force;
  hold(e, t, 0.3, g - c - push);  // unannounced: a jump
  EXPECT_FALSE(e.learning());
  EXPECT_LT((e.disturbance() - learned).cwiseAbs().maxCoeff(), 0.01);
  const Eigen::VectorXd after_onset = e.disturbance();
  const std::vector<ContactFeedback> feedback{{4, pointPosition(data, 4, point_in_link), force}};
  hold(e, t, 2.0, g - c - push, feedback);  // announced: held while it lasts
  EXPECT_FALSE(e.learning());
  EXPECT_LT((e.disturbance() - after_onset).cwiseAbs().maxCoeff(), 2e-3);  // the output low-pass settling the onset share
  EXPECT_LT(e.unexplained().cwiseAbs().maxCoeff(), 0.01);  // the feedback explains the push
}

// Exact samples of a load-data determination (eight poses) in the settings: the estimate hands the
// payload on at the first update, before any tare, as the point mass it is, and d̂ holds nothing of
// it. (With its neighbours identified too, the wrist's links share a point: the prior splits the
// weight there between them, most of it to the payload, whose prior is the widest.) A model without
// error calibrated the same way hands on nothing at all.
TEST(DisturbanceEstimator, HandsACalibratedPayloadOnFromTheStart) {
  ModelErrors errors;
  errors.payload_mass = 0.6;
  errors.payload_center = Eigen::Vector3d(0.03, -0.02, 0.06);
  errors.payload_frame = "lwr_flange";
  const Model truth = withMassErrors(lwr(), errors);
  int link = 0;
  const Inertia truth_payload = errors.payload(lwr(), link);
  const auto calibrated = [&](const Model& arm) {
    DisturbanceEstimatorSettings s = settings();
    s.gravity.links = {7};
    s.gravity.payload_link = 7;
    s.gravity.torque_noise = 1e-6;
    test::RandomStates random(lwr(), 31);
    Data nominal(lwr()), true_data(arm);
    for (int i = 0; i < 8; ++i) {
      GravitySample sample;
      sample.q = random.configuration();
      sample.gravity_error = gravityTorque(arm, true_data, sample.q) - gravityTorque(lwr(), nominal, sample.q);
      s.gravity.calibration.push_back(sample);
    }
    return s;
  };
  DisturbanceEstimator e(lwr(), calibrated(truth));
  Data data(truth);
  double t = 0.0;
  e.reset(kPose, Eigen::VectorXd::Zero(7), t);
  hold(e, t, kPeriod, gravityTorque(truth, data, kPose));
  EXPECT_NEAR(e.payload().mass, 0.6, 1e-6);
  EXPECT_LT((e.payload().center - truth_payload.com).norm(), 1e-6);
  EXPECT_LT(e.disturbance().cwiseAbs().maxCoeff(), 1e-6);

  DisturbanceEstimator as_modelled(lwr(), calibrated(lwr()));
  as_modelled.reset(kPose, Eigen::VectorXd::Zero(7), 0.0);
  double t2 = 0.0;
  Data nominal(lwr());
  hold(as_modelled, t2, 2.0, gravityTorque(lwr(), nominal, kPose));
  EXPECT_EQ(as_modelled.payload().mass, 0.0);
  EXPECT_EQ(as_modelled.disturbance(), Eigen::VectorXd::Zero(7));
}

// An arm as modelled: the estimate hands on exactly nothing, no payload and a zero d̂, so that the
// controller predicts what it predicts without the estimate.
TEST(DisturbanceEstimator, HandsOnNothingForAnArmAsModelled) {
  DisturbanceEstimatorSettings s = settings();
  s.gravity.links = {7};
  s.gravity.payload_link = 7;
  DisturbanceEstimator e(lwr(), s);
  Data data(lwr());
  double t = 0.0;
  e.reset(kPose, Eigen::VectorXd::Zero(7), t);
  hold(e, t, 5.0, gravityTorque(lwr(), data, kPose));
  EXPECT_EQ(e.payload().mass, 0.0);
  EXPECT_EQ(e.disturbance(), Eigen::VectorXd::Zero(7));
}

TEST(DisturbanceEstimator, RefusesBadSettingsAndNonFiniteReadings) {
  DisturbanceEstimatorSettings s = settings();
  s.surprise = 0.0;
  EXPECT_THROW(DisturbanceEstimator(lwr(), s), std::invalid_argument);
  s = settings();
  s.contact_hold = -1.0;
  EXPECT_THROW(DisturbanceEstimator(lwr(), s), std::invalid_argument);
  DisturbanceEstimator e(lwr(), settings());
  e.reset(kPose, Eigen::VectorXd::Zero(7), 0.0);
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(7);
  tau(1) = std::nan("");
  e.update(0.001, kPose, Eigen::VectorXd::Zero(7), tau, {});
  EXPECT_FALSE(e.ok());
}

}  // namespace
}  // namespace cfmpc

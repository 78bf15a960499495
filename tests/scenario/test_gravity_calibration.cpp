// The load-data determination (scenario/gravity_calibration.hpp) on the built-in plant with an
// unknown payload and links off their datasheet: at each pose it comes to rest (every joint slower
// than rest_speed) and its sample is the true gravity error there, to what the residual motion and
// the link-side torque's mean over the window leave; from the shipped poses the payload alone
// (links as modelled) is identified within the 5 % and 1 cm, and the every-link fit predicts
// the gravity error at the task's poses. Poses beyond the limits or into an obstacle are errors that
// name the pose.

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/estimation/gravity_parameter_estimator.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/scenario/gravity_calibration.hpp"
#include "cfmpc/scenario/scenario.hpp"
#include "cfmpc/sim/environment.hpp"
#include "cfmpc/sim/human_hand.hpp"
#include "cfmpc/sim/model_errors.hpp"
#include "cfmpc/sim/simulator.hpp"

namespace cfmpc {
namespace {

const Model& lwr() {
  static const Model model = loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf");
  return model;
}

// The obstacle scenario's poses and initial state, as shipped.
const Scenario& shipped() {
  static const Scenario s = loadScenario(CFMPC_SCENARIO_DIR "/obstacle.yaml");
  return s;
}

ModelErrors errorsOf(double mass, const Eigen::Vector3d& center, bool links) {
  ModelErrors e;
  e.payload_mass = mass;
  e.payload_center = center;
  e.payload_frame = "lwr_flange";
  if (links) e.link_mass_scale = (Eigen::VectorXd(7) << 1.05, 0.92, 1.08, 0.95, 1.1, 0.9, 1.04).finished();
  e.joint_damping = Eigen::VectorXd::Constant(7, 0.5);  // the motor side: not in τ_J
  return e;
}

std::unique_ptr<Simulator> plantWith(const ModelErrors& errors, std::vector<Obstacle> obstacles = {}) {
  SimulatorSettings settings;
  settings.plant.model_errors = errors;
  auto plant = std::make_unique<Simulator>(lwr(), Environment(std::move(obstacles)), std::vector<HumanHand>{}, settings);
  plant->reset(shipped().initial_q, Eigen::VectorXd::Zero(7));
  return plant;
}

TEST(GravityCalibration, EachSampleIsTheTrueGravityErrorAtRest) {
  const ModelErrors errors = errorsOf(1.3, Eigen::Vector3d(0.04, -0.05, 0.06), true);
  std::unique_ptr<Simulator> plant = plantWith(errors);
  const std::vector<GravitySample> samples = measureGravityCalibration(*plant, shipped().gravity_calibration);
  ASSERT_EQ(samples.size(), shipped().gravity_calibration.poses.size());
  const Model truth = withMassErrors(lwr(), errors);
  Data nominal(lwr()), true_data(truth);
  for (size_t k = 0; k < samples.size(); ++k) {
    const Eigen::VectorXd expected =
        gravityTorque(truth, true_data, samples[k].q) - gravityTorque(lwr(), nominal, samples[k].q);
    // At 0.02 rad/s the rest's inertial and Coriolis torques stay below 2e-3 N m here.
    EXPECT_LT((samples[k].gravity_error - expected).cwiseAbs().maxCoeff(), 2e-3) << "pose " << k;
    EXPECT_LT((samples[k].q - shipped().gravity_calibration.poses[k]).cwiseAbs().maxCoeff(), 0.02) << "pose " << k;
  }
}

TEST(GravityCalibration, TheShippedPosesIdentifyAPayload) {
  for (const auto& [mass, center] : std::vector<std::pair<double, Eigen::Vector3d>>{
           {0.3, Eigen::Vector3d(0, 0, 0.05)}, {2.0, Eigen::Vector3d(0, 0.0707, 0.0707)}, {0.8, Eigen::Vector3d(-0.05, 0.03, -0.07)}}) {
    const ModelErrors errors = errorsOf(mass, center, false);
    std::unique_ptr<Simulator> plant = plantWith(errors);
    GravityParameterSettings settings;
    settings.links = {7};
    settings.payload_link = 7;
    const GravityParameterEstimator estimate =
        identifyGravityParameters(lwr(), settings, measureGravityCalibration(*plant, shipped().gravity_calibration));
    int link = 0;
    const Inertia truth = errors.payload(lwr(), link);
    const PayloadEstimate p = estimate.payload(0);
    EXPECT_NEAR(p.mass, mass, 0.05 * mass);
    EXPECT_LT((p.center - truth.com).norm(), 0.01);
    std::printf("%.2f kg: identified %.4f kg, center %.2f mm off\n", mass, p.mass, 1e3 * (p.center - truth.com).norm());
  }
}

// Every link off and a payload: the every-link fit of the shipped poses predicts the gravity error at
// the task's own configurations (the scenario's start, and the arm reaching over the box) to within
// a tenth of the error itself.
TEST(GravityCalibration, TheEveryLinkFitPredictsTheTasksPoses) {
  const ModelErrors errors = errorsOf(1.1, Eigen::Vector3d(0.02, 0.06, -0.05), true);
  std::unique_ptr<Simulator> plant = plantWith(errors);
  GravityParameterSettings settings = shipped().disturbance.gravity;
  GravityParameterEstimator estimate =
      identifyGravityParameters(lwr(), settings, measureGravityCalibration(*plant, shipped().gravity_calibration));
  const Model truth = withMassErrors(lwr(), errors);
  Data nominal(lwr()), true_data(truth);
  const Eigen::VectorXd reaching = (Eigen::VectorXd(7) << 0.0, -0.2, 0.0, 1.1, 0.0, -0.5, 0.0).finished();
  for (const Eigen::VectorXd& q : {shipped().initial_q, reaching}) {
    const Eigen::VectorXd error = gravityTorque(truth, true_data, q) - gravityTorque(lwr(), nominal, q);
    const Eigen::VectorXd predicted = estimate.gravityError(q);
    EXPECT_LT((predicted - error).norm(), 0.1 * error.norm()) << predicted.transpose() << " / " << error.transpose();
  }
}

TEST(GravityCalibration, BadPosesAreErrorsThatNameThePose) {
  std::unique_ptr<Simulator> plant = plantWith(ModelErrors{});
  GravityCalibrationSettings settings;
  settings.poses = {shipped().initial_q, shipped().initial_q};
  settings.poses[1](3) = 2.5;  // joint 4 beyond its 2.094 rad
  try {
    measureGravityCalibration(*plant, settings);
    ADD_FAILURE() << "a pose beyond the limits was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("poses[1][3] = 2.5"), std::string::npos) << e.what();
  }
  // Leaning the upper arm onto the obstacle scenario's box.
  std::unique_ptr<Simulator> boxed = plantWith(ModelErrors{}, shipped().obstacles);
  settings.poses = {shipped().initial_q, (Eigen::VectorXd(7) << 0.0, -0.8, 0.0, 1.0, 0.0, -0.6, 0.0).finished()};
  try {
    measureGravityCalibration(*boxed, settings);
    ADD_FAILURE() << "a pose into the box was taken";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("pose 1: link"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("touches the world"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cfmpc

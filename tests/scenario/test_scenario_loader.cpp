// The scenario loader: what a valid file becomes, how overrides act, and the error table — every
// bad file gives a message that names the file, the key as a dotted path and what was expected.

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "cfmpc/scenario/scenario.hpp"

namespace cfmpc {
namespace {

// The valid file's model line: absolute, since the file is written to a temporary directory.
constexpr const char* kModelLine = "model: " CFMPC_MODEL_DIR "/lwr4plus.urdf";

// A small valid scenario; the error cases each change one line of it.
const std::string kValid = std::string("name: small\n") + kModelLine + R"(
duration: 1.0
initial_q: [0.0, -0.4, 0.0, 1.4, 0.0, -0.6, 0.0]
controller:
  horizon: 5
  time_step: 0.025
  solver_iterations: 1
  environment_stiffness: 3500
  running: {position: 500.0, velocity: 0.5}
  terminal: {position: 500.0}
  barrier:
    weight: 5.0
    links: [1, 2, lwr_link_3]
    maximum_force: 15.0
    smoothing_scale: 0.9
reference:
  origin: initial_end_effector
  segments:
    - {kind: hold, start: 0.0, end: 1.0, position: [0.0, 0.0, 0.0]}
world:
  obstacles:
    - name: box
      type: box
      center: [0.3, 0.0, 0.5]
      half_extents: [0.05, 0.15, 0.02]
      material: {stiffness: 1.0e4, damping: 50.0}
metrics:
  body_links: [1, 2, 3, 4, 5, 6, 7]
)";

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name + ".yaml";
  std::ofstream(path) << text;
  return path;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "the case's line '" << from << "' is not in the valid file";
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(ScenarioLoader, ReadsAValidFile) {
  const Scenario s = loadScenario(writeFile("valid", kValid));
  EXPECT_EQ(s.name, "small");
  EXPECT_EQ(s.controller.ocp.horizon, 5);
  EXPECT_EQ(s.controller.ocp.barrier.links, (std::vector<int>{1, 2, 3}));  // lwr_link_3 → 3
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_DOUBLE_EQ(s.obstacles[0].material.stiffness, 1.0e4);
  // origin: initial_end_effector: the hold is at the flange's position at initial_q.
  EXPECT_NEAR(s.reference[0].from.x(), 0.588254, 1e-5);
  EXPECT_EQ(s.update_mode, UpdateMode::LockStep);
}

// disturbance: the offset-free MPC's estimate, on when the key is there (unless enabled: false); its
// observer sampled at the control period; the proprioceptive channel's tare identifies the same
// links; with proprioceptive feedback it learns in the tare alone unless the file says otherwise.
TEST(ScenarioLoader, ReadsTheDisturbanceEstimate) {
  const std::string path = writeFile("valid_disturbance", replaced(kValid, "metrics:", R"(disturbance:
  gravity_links: [6, 7]
  payload_link: 7
  remainder_time_constant: 0.5
  learn_in_contact: true
metrics:)"));
  const Scenario s = loadScenario(path);
  EXPECT_TRUE(s.disturbance_estimation);
  EXPECT_EQ(s.disturbance.gravity.links, (std::vector<int>{6, 7}));
  EXPECT_EQ(s.disturbance.gravity.payload_link, 7);
  EXPECT_DOUBLE_EQ(s.disturbance.remainder_time_constant, 0.5);
  EXPECT_TRUE(s.disturbance.learn_in_contact);
  EXPECT_TRUE(s.disturbance.learn_after_tare);
  EXPECT_DOUBLE_EQ(s.disturbance.observer.sample_period, s.plant.control_period);
  EXPECT_EQ(s.plant.feedback.proprioceptive.gravity.links, (std::vector<int>{6, 7}));
  const Scenario proprioceptive = loadScenario(path, {"feedback={mode: proprioceptive}"});
  EXPECT_FALSE(proprioceptive.disturbance.learn_after_tare);
  EXPECT_FALSE(loadScenario(path, {"disturbance.enabled=false"}).disturbance_estimation);
  EXPECT_FALSE(loadScenario(writeFile("no_disturbance", kValid)).disturbance_estimation);
  EXPECT_TRUE(s.gravity_calibration.poses.empty());
  EXPECT_FALSE(s.joint_torque_feedback);
  // A load-data determination's poses and the joint torque feedback; neither with the estimate off.
  const Scenario c = loadScenario(path, {"disturbance.calibration={poses: [[0, -0.4, 0, 1.4, 0, 0.6, 0]], settle_time: 2}",
                                         "disturbance.joint_torque_feedback={time_constant: 0.005}"});
  ASSERT_EQ(c.gravity_calibration.poses.size(), 1u);
  EXPECT_DOUBLE_EQ(c.gravity_calibration.poses[0](5), 0.6);
  EXPECT_DOUBLE_EQ(c.gravity_calibration.settle_time, 2.0);
  EXPECT_DOUBLE_EQ(c.gravity_calibration.move_time, GravityCalibrationSettings{}.move_time);
  ASSERT_TRUE(c.joint_torque_feedback);
  EXPECT_DOUBLE_EQ(c.joint_torque_feedback->time_constant, 0.005);
  EXPECT_DOUBLE_EQ(c.joint_torque_feedback->limit, JointTorqueFeedbackSettings{}.limit);
  EXPECT_DOUBLE_EQ(c.joint_torque_feedback->sample_period, c.plant.control_period);
  EXPECT_TRUE(c.disturbance.gravity.calibration.empty());  // measured by calibrateScenario, not read
  EXPECT_FALSE(loadScenario(path, {"disturbance.joint_torque_feedback={}", "disturbance.enabled=false"}).joint_torque_feedback);
}

// plant: a material without friction_coefficient is frictionless whatever the engine; the model
// errors take one number for every joint or one per joint.
TEST(ScenarioLoader, ReadsThePlantAndItsModelErrors) {
  const std::string path = writeFile("valid_plant", kValid);
  const Scenario builtin = loadScenario(path, {"world.obstacles.0.material.friction_coefficient=0.3"});
  EXPECT_EQ(builtin.plant_engine, PlantEngine::Builtin);
  EXPECT_DOUBLE_EQ(builtin.obstacles[0].material.friction_coefficient, 0.3);
  EXPECT_DOUBLE_EQ(loadScenario(path).obstacles[0].material.friction_coefficient, 0.0);
  const std::string with_plant = writeFile("valid_mujoco", replaced(kValid, "metrics:", R"(plant:
  engine: mujoco
  joint_damping: 0.5
  armature: [0.1, 0.1, 0.1, 0.05, 0.05, 0.05, 0.05]
  friction_loss: 0.5
  mass_scale: 1.05
  payload: {mass: 0.8, center: [0.0, 0.0, 0.05]}
  mujoco: {impedance: 0.3}
metrics:)"));
  const Scenario s = loadScenario(with_plant, {"world.obstacles.0.material={stiffness: mujoco_default}"});
  EXPECT_EQ(s.plant_engine, PlantEngine::Mujoco);
  EXPECT_DOUBLE_EQ(s.obstacles[0].material.friction_coefficient, 0.0);  // as on the built-in plant
  EXPECT_TRUE(s.obstacles[0].material.engine_default);
  EXPECT_EQ(s.plant.model_errors.joint_damping, Eigen::VectorXd::Constant(7, 0.5));
  EXPECT_DOUBLE_EQ(s.plant.model_errors.armature(3), 0.05);
  EXPECT_EQ(s.plant.model_errors.friction_loss, Eigen::VectorXd::Constant(7, 0.5));
  EXPECT_DOUBLE_EQ(s.plant.model_errors.mass_scale, 1.05);
  EXPECT_DOUBLE_EQ(s.plant.model_errors.payload_mass, 0.8);
  EXPECT_EQ(s.plant.model_errors.payload_frame, "lwr_flange");  // the controller's end-effector frame
  EXPECT_DOUBLE_EQ(s.plant.model_errors.payload_center.z(), 0.05);
  EXPECT_DOUBLE_EQ(s.mujoco_impedance, 0.3);
}

TEST(ScenarioLoader, ReadsTheSensedState) {
  const std::string path = writeFile("valid_sensing", kValid);
  EXPECT_FALSE(loadScenario(path).sensed_state);  // the plant's exact state unless the file asks
  const Scenario s = loadScenario(path, {"plant={sensing: {resolution: 1.745e-4, noise: 1e-5, velocity_cutoff: 50, seed: 3}}"});
  EXPECT_TRUE(s.sensed_state);
  EXPECT_DOUBLE_EQ(s.encoder.resolution, 1.745e-4);
  EXPECT_DOUBLE_EQ(s.encoder.noise, 1e-5);
  EXPECT_EQ(s.encoder.seed, 3u);
  EXPECT_DOUBLE_EQ(s.velocity_filter.cutoff_frequency, 50.0);
  EXPECT_DOUBLE_EQ(s.velocity_filter.sample_period, s.plant.control_period);
  const Scenario defaults = loadScenario(path, {"plant={sensing: {}}"});
  EXPECT_TRUE(defaults.sensed_state);
  EXPECT_DOUBLE_EQ(defaults.encoder.resolution, 0.0);
  EXPECT_DOUBLE_EQ(defaults.velocity_filter.cutoff_frequency, JointVelocityFilterSettings{}.cutoff_frequency);
}

TEST(ScenarioLoader, OverridesChangeTheTreeBeforeConversion) {
  const std::string path = writeFile("valid_with_overrides", kValid);
  const Scenario s = loadScenario(path, {"world.obstacles.0.center.x=0.45", "controller.barrier.form=paper",
                                         "controller.horizon=8", "controller.barrier.links=[3]",
                                         "controller.warm_start=previous_solution",
                                         "controller.running.posture=0.5",
                                         "controller.force_direction_time_constant=0.05"});
  EXPECT_DOUBLE_EQ(s.obstacles[0].solid.placement.translation.x(), 0.45);
  EXPECT_EQ(s.controller.ocp.barrier.form, ForceBarrierForm::Paper);
  EXPECT_EQ(s.controller.ocp.horizon, 8);
  EXPECT_EQ(s.controller.ocp.barrier.links, std::vector<int>{3});
  EXPECT_EQ(s.controller.warm_start, WarmStart::PreviousSolution);
  EXPECT_DOUBLE_EQ(s.controller.ocp.running.posture, 0.5);
  EXPECT_DOUBLE_EQ(s.controller.force_direction_time_constant, 0.05);
  EXPECT_EQ(s.controller.ocp.posture_reference, s.initial_q);  // q_ref defaults to where the scenario starts
}

struct ErrorCase {
  const char* name;
  const char* from;  // a line of kValid
  const char* to;    // what it becomes
  const char* key;   // the dotted key the message must name
  const char* expected;  // what the message must say was expected
};

class ScenarioLoaderErrors : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(ScenarioLoaderErrors, NameTheFileTheKeyAndTheExpectation) {
  const ErrorCase& c = GetParam();
  const std::string path = writeFile(c.name, replaced(kValid, c.from, c.to));
  try {
    loadScenario(path);
    FAIL() << "no error for " << c.name;
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    RecordProperty("message", message);  // docs/notes/bad-input.md quotes it from --gtest_output=xml
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(std::string("'") + c.key + "'"), std::string::npos) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, ScenarioLoaderErrors,
    ::testing::Values(
        ErrorCase{"missing_key", "duration: 1.0\n", "", "duration", "is missing"},
        ErrorCase{"wrong_type", "horizon: 5", "horizon: five", "controller.horizon", "expected an integer in 1..1000, got 'five'"},
        ErrorCase{"horizon_above_bound", "horizon: 5", "horizon: 100000", "controller.horizon", "expected an integer in 1..1000"},
        ErrorCase{"duration_above_bound", "duration: 1.0", "duration: 1.0e9", "duration", "expected a duration <= 3600"},
        ErrorCase{"zero_duration", "duration: 1.0", "duration: 0", "duration", "expected a finite number > 0 s"},
        ErrorCase{"infinite_duration", "duration: 1.0", "duration: .inf", "duration", "expected a finite number > 0 s"},
        ErrorCase{"missing_model", kModelLine, "model: nowhere.urdf", "model", "expected a readable URDF file"},
        ErrorCase{"model_is_a_device", kModelLine, "model: /dev/zero", "model", "expected a readable URDF file"},
        ErrorCase{"initial_q_of_wrong_size", "initial_q: [0.0, -0.4, 0.0, 1.4, 0.0, -0.6, 0.0]", "initial_q: [0.0, 0.1]",
                  "initial_q", "expected a list of 7 finite numbers rad"},
        ErrorCase{"initial_q_outside_the_limits", "initial_q: [0.0, -0.4, 0.0, 1.4, 0.0, -0.6, 0.0]",
                  "initial_q: [0.0, -0.4, 0.0, 1.4, 0.0, -0.6, 9.0]", "initial_q", "joint 7 is outside"},
        ErrorCase{"negative_damping", "damping: 50.0", "damping: -1", "world.obstacles.0.material.damping",
                  "expected a finite number >= 0 N s/m"},
        ErrorCase{"negative_environment_stiffness", "environment_stiffness: 3500", "environment_stiffness: -3500",
                  "controller.environment_stiffness", "expected a finite number > 0 N/m"},
        ErrorCase{"zero_solver_iterations", "solver_iterations: 1", "solver_iterations: 0", "controller.solver_iterations",
                  "expected an integer in 1..1000"},
        ErrorCase{"not_a_map", "running: {position: 500.0, velocity: 0.5}", "running: [500.0]", "controller.running",
                  "expected a map with keys position, orientation, velocity, state_limits"},
        ErrorCase{"negative_stiffness", "stiffness: 1.0e4", "stiffness: -100", "world.obstacles.0.material.stiffness",
                  "expected a finite number > 0 N/m"},
        ErrorCase{"too_stiff_for_the_sub_step", "stiffness: 1.0e4", "stiffness: 1.0e9", "world.obstacles.0.material",
                  "expected a material the plant's sub-step integrates (obstacle 'box': stiffness 1e+09 N/m"},
        ErrorCase{"persisting_two_sided_spring", "environment_stiffness: 3500",
                  "environment_stiffness: 3500\n  contact_model: {persistence: 0.3}", "controller.contact_model.persistence",
                  "expected 0 unless contact_model.smoothing_force > 0"},
        ErrorCase{"two_sided_friction", "environment_stiffness: 3500",
                  "environment_stiffness: 3500\n  contact_model: {friction_coefficient: 0.5}", "controller.contact_model.friction_coefficient",
                  "expected 0 unless contact_model.smoothing_force > 0"},
        ErrorCase{"stick_ratio_of_one", "environment_stiffness: 3500",
                  "environment_stiffness: 3500\n  contact_model: {smoothing_force: 1, friction_coefficient: 0.5, maximum_stick_ratio: 1}",
                  "controller.contact_model.maximum_stick_ratio", "expected a fraction in (0, 1)"},
        ErrorCase{"negative_prior_force", "environment_stiffness: 3500",
                  "environment_stiffness: 3500\n  contact_model: {estimate_stiffness: true, prior_force: -5}",
                  "controller.contact_model.prior_force", "expected a finite number > 0 N"},
        ErrorCase{"zero_time_step", "time_step: 0.025", "time_step: 0.0", "controller.time_step", "expected a finite number > 0 s"},
        ErrorCase{"negative_time_step", "time_step: 0.025", "time_step: -0.01", "controller.time_step", "> 0 s"},
        ErrorCase{"unknown_link_name", "links: [1, 2, lwr_link_3]", "links: [1, 2, lwr_link_9]", "controller.barrier.links.2",
                  "expected a link 1..7 or one of lwr_link_1"},
        ErrorCase{"link_out_of_range", "body_links: [1, 2, 3, 4, 5, 6, 7]", "body_links: [0, 8]", "metrics.body_links.0",
                  "expected a link 1..7"},
        ErrorCase{"unknown_key", "solver_iterations: 1", "solver_iterations: 1\n  barier: {weight: 1}", "controller.barier",
                  "is unknown: expected one of"},
        ErrorCase{"smoothing_scale_above_one", "smoothing_scale: 0.9", "smoothing_scale: 1.5", "controller.barrier.smoothing_scale",
                  "expected a number in (0, 1)"},
        ErrorCase{"unknown_warm_start", "solver_iterations: 1", "solver_iterations: 1\n  warm_start: shifted",
                  "controller.warm_start", "expected one of interpolated, previous_solution"},
        ErrorCase{"negative_force_direction_time_constant", "solver_iterations: 1",
                  "solver_iterations: 1\n  force_direction_time_constant: -0.05", "controller.force_direction_time_constant",
                  "expected a finite number >= 0 s"},
        ErrorCase{"vector_of_wrong_size", "center: [0.3, 0.0, 0.5]", "center: [0.3, 0.0]", "world.obstacles.0.center",
                  "expected a list of 3 finite numbers"},
        ErrorCase{"unknown_choice", "origin: initial_end_effector", "origin: elsewhere", "reference.origin",
                  "expected one of world, initial_end_effector"},
        ErrorCase{"unknown_frame", "horizon: 5", "horizon: 5\n  end_effector_frame: tool0", "controller.end_effector_frame",
                  "expected a frame of the model"},
        // An absent key in the message (it once escaped as YAML::InvalidNode).
        ErrorCase{"circle_axes_not_orthonormal", "- {kind: hold, start: 0.0, end: 1.0, position: [0.0, 0.0, 0.0]}",
                  "- {kind: circle, start: 0.0, end: 1.0, center: [0.0, 0.0, 0.0], radius: 0.1, axis_u: [0.0, 0.0, 1.0]}",
                  "reference.segments.0.axis_w", "expected axis_u and axis_w orthonormal, got nothing"},
        ErrorCase{"segment_key_of_another_kind", "position: [0.0, 0.0, 0.0]}", "position: [0.0, 0.0, 0.0], radius: 0.1}",
                  "reference.segments.0.radius", "no 'radius' in a segment of this kind"},
        // The plant's engine and its model errors.
        ErrorCase{"unknown_engine", "metrics:", "plant: {engine: bullet}\nmetrics:", "plant.engine",
                  "expected one of builtin, mujoco, got 'bullet'"},
        ErrorCase{"armature_on_the_builtin_plant", "metrics:", "plant: {armature: 0.05}\nmetrics:", "plant.armature",
                  "expected 0 on the built-in plant, which does not model it"},
        ErrorCase{"engine_default_on_the_builtin_plant", "stiffness: 1.0e4, damping: 50.0", "stiffness: mujoco_default",
                  "world.obstacles.0.material", "only the MuJoCo plant has"},
        ErrorCase{"engine_default_with_damping", "stiffness: 1.0e4, damping: 50.0", "stiffness: mujoco_default, damping: 50.0",
                  "world.obstacles.0.material.damping", "expected no damping with stiffness: mujoco_default"},
        ErrorCase{"negative_friction_loss", "metrics:", "plant: {engine: mujoco, friction_loss: -0.5}\nmetrics:",
                  "plant.friction_loss", "expected a finite number >= 0 N m for every joint, or a list of 7 of them"},
        ErrorCase{"joint_damping_of_wrong_size", "metrics:", "plant: {joint_damping: [0.5, 0.5]}\nmetrics:",
                  "plant.joint_damping", "expected a list of 7 finite numbers N m s/rad"},
        ErrorCase{"mass_scale_out_of_range", "metrics:", "plant: {mass_scale: 20}\nmetrics:", "plant.mass_scale",
                  "expected a number in (0, 10]"},
        ErrorCase{"link_mass_scale_out_of_range", "metrics:", "plant: {link_mass_scale: [1, 1, 1, 0, 1, 1, 1]}\nmetrics:",
                  "plant.link_mass_scale", "expected numbers in (0, 10] (link 4's is 0)"},
        ErrorCase{"disturbance_unknown_key", "metrics:", "disturbance: {gravity_link: [7]}\nmetrics:",
                  "disturbance.gravity_link", "expected one of enabled, observer_gain, gravity_links"},
        ErrorCase{"disturbance_unknown_link", "metrics:", "disturbance: {gravity_links: [7, 8]}\nmetrics:",
                  "disturbance.gravity_links.1", "expected a link 1..7"},
        ErrorCase{"disturbance_payload_link_not_identified", "metrics:",
                  "disturbance: {gravity_links: [6], payload_link: 7}\nmetrics:", "disturbance.payload_link",
                  "expected one of gravity_links"},
        ErrorCase{"disturbance_negative_hold", "metrics:", "disturbance: {contact_hold: -1}\nmetrics:",
                  "disturbance.contact_hold", "expected a finite number >= 0 s"},
        ErrorCase{"calibration_pose_beyond_limits", "metrics:",
                  "disturbance: {gravity_links: [7], calibration: {poses: [[0, 2.5, 0, 0, 0, 0, 0]]}}\nmetrics:",
                  "disturbance.calibration.poses.0", "expected joint positions within the limits of the model; joint 2"},
        ErrorCase{"calibration_without_links", "metrics:",
                  "disturbance: {calibration: {poses: [[0, 0, 0, 0, 0, 0, 0]]}}\nmetrics:", "disturbance.calibration",
                  "expected gravity_links to identify"},
        ErrorCase{"calibration_hold_too_short", "metrics:",
                  "disturbance: {gravity_links: [7], calibration: {poses: [[0, 0, 0, 0, 0, 0, 0]], maximum_hold: 1}}\nmetrics:",
                  "disturbance.calibration", "expected maximum_hold >= settle_time + average_time"},
        ErrorCase{"joint_torque_feedback_negative_limit", "metrics:",
                  "disturbance: {joint_torque_feedback: {limit: -1}}\nmetrics:", "disturbance.joint_torque_feedback.limit",
                  "expected a finite number > 0 N m"},
        ErrorCase{"unknown_payload_frame", "metrics:", "plant: {payload: {mass: 1.0, frame: tool0}}\nmetrics:",
                  "plant.payload.frame", "expected a frame of the model"},
        ErrorCase{"impedance_out_of_range", "metrics:", "plant: {engine: mujoco, mujoco: {impedance: 1.5}}\nmetrics:",
                  "plant.mujoco.impedance", "expected a number in [0.01, 0.99]"},
        ErrorCase{"negative_encoder_resolution", "metrics:", "plant: {sensing: {resolution: -1e-4}}\nmetrics:",
                  "plant.sensing.resolution", "expected a finite number >= 0 rad"},
        ErrorCase{"velocity_cutoff_above_nyquist", "metrics:", "plant: {sensing: {velocity_cutoff: 600}}\nmetrics:",
                  "plant.sensing.velocity_cutoff", "expected a number in (0, 500] Hz (the control rate's Nyquist frequency)"},
        ErrorCase{"unknown_sensing_key", "metrics:", "plant: {sensing: {cutoff: 100}}\nmetrics:", "plant.sensing.cutoff",
                  "expected one of resolution, noise, velocity_cutoff, seed"},
        ErrorCase{"unknown_feedback_mode", "metrics:", "feedback: {mode: sensors}\nmetrics:", "feedback.mode",
                  "expected one of estimator, ground_truth, proprioceptive"},
        ErrorCase{"observer_gain_too_high", "metrics:", "feedback: {mode: proprioceptive, proprioceptive: {observer_gain: 2000}}\nmetrics:",
                  "feedback.proprioceptive.observer_gain", "expected a gain < 1000"},
        ErrorCase{"removal_above_new_contact_gain", "metrics:",
                  "feedback: {mode: proprioceptive, proprioceptive: {removal_gain: 40}}\nmetrics:",
                  "feedback.proprioceptive.removal_gain", "expected removal_gain <= new_contact_gain"},
        ErrorCase{"link_penalty_of_wrong_size", "metrics:",
                  "feedback: {mode: proprioceptive, proprioceptive: {link_penalty: [1, 2]}}\nmetrics:",
                  "feedback.proprioceptive.link_penalty", "expected a list of 7 finite numbers"},
        ErrorCase{"tare_time_too_short", "metrics:",
                  "feedback: {mode: proprioceptive, proprioceptive: {tare_time: 0.02}}\nmetrics:",
                  "feedback.proprioceptive.tare_time", "expected 0 (no tare) or >= 5/observer_gain"},
        ErrorCase{"point_memory_zero", "metrics:",
                  "feedback: {mode: proprioceptive, proprioceptive: {point_memory: 0}}\nmetrics:",
                  "feedback.proprioceptive.point_memory", "expected a finite number > 0 s"}),
    [](const ::testing::TestParamInfo<ErrorCase>& info) { return std::string(info.param.name); });

TEST(ScenarioLoader, OverrideErrorsNameTheKey) {
  const std::string path = writeFile("valid_for_bad_overrides", kValid);
  const auto message = [&](const std::string& assignment) -> std::string {
    try {
      loadScenario(path, {assignment});
    } catch (const std::invalid_argument& e) {
      RecordProperty("--set " + assignment, e.what());
      return e.what();
    }
    return "no error";
  };
  // A path through a map that does not exist.
  EXPECT_NE(message("controller.nothing.weight=1").find("'controller.nothing' does not exist"), std::string::npos);
  // A new leaf is a key like any other: the schema rejects a typo.
  EXPECT_NE(message("controller.horizn=3").find("'controller.horizn' is unknown"), std::string::npos);
  // An index past a list's end, and a value on a value.
  EXPECT_NE(message("world.obstacles.3.name=x").find("not an element of the list 'world.obstacles'"), std::string::npos);
  EXPECT_NE(message("duration.x=1").find("'duration' is a value"), std::string::npos);
  EXPECT_NE(message("duration").find("expected KEY=VALUE"), std::string::npos);
  EXPECT_NE(message("=1").find("expected KEY=VALUE"), std::string::npos);
  EXPECT_NE(message("duration=[1").find("the value '[1' is not YAML"), std::string::npos);
  // An index too large for any list (it once escaped as std::out_of_range from std::stoul).
  EXPECT_NE(message("world.obstacles.99999999999999999999.name=x").find("not an element of the list 'world.obstacles'"),
            std::string::npos);
  // The converted override is checked like the file.
  const std::string bad = message("controller.time_step=-1");
  EXPECT_NE(bad.find("'controller.time_step'"), std::string::npos) << bad;
  EXPECT_NE(bad.find("with --set overrides"), std::string::npos) << bad;
}

// Without end_effector_frame the controller takes the model's tip frame (Model::tipFrameIndex): the
// LWR's flange for the LWR, and the iiwa's for the iiwa (with its posture: q2, q4, q6 negated).
TEST(ScenarioLoader, DefaultEndEffectorFrameIsTheModelsTip) {
  EXPECT_EQ(loadScenario(writeFile("default_frame_lwr", kValid)).controller.ocp.end_effector_frame, "lwr_flange");
  std::string text = replaced(kValid, kModelLine, "model: " CFMPC_MODEL_DIR "/iiwa14.urdf");
  text = replaced(text, "initial_q: [0.0, -0.4, 0.0, 1.4, 0.0, -0.6, 0.0]", "initial_q: [0.0, 0.4, 0.0, -1.4, 0.0, 0.6, 0.0]");
  text = replaced(text, "links: [1, 2, lwr_link_3]", "links: [1, 2, iiwa_link_3]");
  const Scenario s = loadScenario(writeFile("default_frame_iiwa", text));
  EXPECT_EQ(s.controller.ocp.end_effector_frame, "iiwa_flange");
}

// A model that exists but is not a valid URDF: the URDF loader's message, under the scenario's name.
TEST(ScenarioLoader, BadUrdfModelGivesTheUrdfMessage) {
  const std::string urdf = ::testing::TempDir() + "/cfmpc_bad_model.urdf";
  std::ofstream(urdf) << "<robot name=\"x\"><link name=\"a\"></robot";
  const std::string path = writeFile("bad_model", replaced(kValid, kModelLine, "model: " + urdf));
  try {
    loadScenario(path);
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    RecordProperty("message", message);
    EXPECT_EQ(message.rfind(path + ": URDF " + urdf + ": malformed", 0), 0u) << message;
  }
}

// The text of a file loads as the file does; its source name stands for the path in messages.
TEST(ScenarioLoader, FromStringNamesTheSource) {
  const Scenario s = loadScenarioFromString(kValid, CFMPC_SCENARIO_DIR "/inline.yaml");
  EXPECT_EQ(s.name, "small");
  EXPECT_EQ(s.controller.ocp.horizon, 5);
  try {
    loadScenarioFromString(replaced(kValid, "horizon: 5", "horizon: -5"), "inline.yaml");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("inline.yaml: key 'controller.horizon': expected an integer in 1..1000, got '-5'", 0), 0u)
        << e.what();
  }
}

// A relative `model` is resolved in the scenario file's directory, and only there.
TEST(ScenarioLoader, RelativeModelIsResolvedInTheFilesDirectory) {
  const std::string text = replaced(kValid, kModelLine, "model: ../../models/lwr4plus.urdf");
  EXPECT_EQ(loadScenarioFromString(text, CFMPC_SCENARIO_DIR "/inline.yaml").model_path,
            CFMPC_SCENARIO_DIR "/../../models/lwr4plus.urdf");
  try {
    loadScenarioFromString(text, "/nonexistent/inline.yaml");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/inline.yaml: key 'model': expected a readable URDF file (looked in "
                                          "/nonexistent/../../models/lwr4plus.urdf)", 0), 0u)
        << e.what();
  }
}

TEST(ScenarioLoader, MissingFileAndBadYamlNameTheFile) {
  try {
    loadScenario("/nonexistent/scenario.yaml");
    FAIL();
  } catch (const std::invalid_argument& e) {
    RecordProperty("missing file", e.what());
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/scenario.yaml: cannot be read", 0), 0u) << e.what();
  }
  const std::string path = writeFile("not_yaml", "controller: [unclosed\n");
  try {
    loadScenario(path);
    FAIL();
  } catch (const std::invalid_argument& e) {
    RecordProperty("not YAML", e.what());
    EXPECT_EQ(std::string(e.what()).rfind(path + ": is not valid YAML", 0), 0u) << e.what();
  }
}

// The shipped files load as they are.
TEST(ScenarioLoader, ShippedScenariosLoad) {
  EXPECT_NO_THROW(loadScenario(CFMPC_SCENARIO_DIR "/obstacle.yaml"));
  EXPECT_NO_THROW(loadScenario(CFMPC_SCENARIO_DIR "/hybrid.yaml"));
}

}  // namespace
}  // namespace cfmpc

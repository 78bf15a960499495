#pragma once
// A scenario file (paper §IV): everything one closed-loop experiment needs — the robot, its start,
// the controller's settings, the references, the simulated world (obstacles, human hands, the
// contact-feedback channel) and the time windows over which figures are taken — read from YAML.
//
// The loader is strict: an unknown key, a missing key, a value of the wrong type or out of range
// throws std::invalid_argument naming the file, the key as a dotted path (`controller.barrier.links.2`)
// and what was expected. A typo in a weight must not silently leave its default in place.
//
// Overrides `KEY=VALUE` (e.g. `obstacles.0.center.x=0.45`, `controller.barrier.form=paper`) are
// applied to the YAML tree before it is converted, so they pass the same checks. Every component of
// the path but the last must exist; the last may add a key to an existing map, which the schema
// then accepts or rejects like any key of the file. A 3-vector's elements may be named x, y, z.
//
// Sizes are bounded so that no file can make a run allocate without limit or never end: duration
// <= 3600 s, controller.horizon and controller.solver_iterations <= 1000, plant.sub_steps <= 1000
// (PlantSettings::kMaximumSubSteps);
// `model` must name a regular file, by a path relative to the scenario file's directory or absolute.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "cfmpc/estimation/disturbance_estimator.hpp"
#include "cfmpc/estimation/joint_velocity_filter.hpp"
#include "cfmpc/estimation/joint_torque_feedback.hpp"
#include "cfmpc/scenario/gravity_calibration.hpp"
#include "cfmpc/mpc/controller.hpp"
#include "cfmpc/mpc/reference_trajectory.hpp"
#include "cfmpc/mujoco/mujoco_plant_settings.hpp"
#include "cfmpc/sim/contact_material.hpp"
#include "cfmpc/sim/human_hand.hpp"
#include "cfmpc/sim/joint_encoder.hpp"
#include "cfmpc/sim/obstacle.hpp"
#include "cfmpc/sim/plant_settings.hpp"

namespace cfmpc {

// How the controller's compute time enters the loop.
enum class UpdateMode {
  LockStep,  // one update every control period, its command applied at once (no compute latency)
  RealTime,  // the command of an update started at t applies from t + solve time rounded up to the
             // next control period; the next update starts then, on the state measured then
};

// The physics a scenario runs on (`plant.engine`).
enum class PlantEngine {
  Builtin,  // the built-in simulator (sim/simulator.hpp)
  Mujoco,   // MuJoCo (mujoco/mujoco_plant.hpp), where cfmpc is built with it
};

// A human hand as the file states it; the runner builds the HumanHand once the model is loaded.
struct ScenarioHand {
  int link = 0;                 // 1..n
  double radius = 0.05;         // [m]
  ContactMaterial material;
  std::vector<HandWaypoint> path;
  HandInterpolation interpolation = HandInterpolation::Smooth;
  // Set programmatically (not from files): the path is relative to this point of the link, see
  // HumanHand::setRelativeToLink.
  bool relative_to_link = false;
  Eigen::Vector3d point_in_link = Eigen::Vector3d::Zero();
  double anchor_time = std::numeric_limits<double>::quiet_NaN();  // NaN: the first waypoint's time
};

// A time window over which tracking figures are taken (paper §IV-C gives one per phase).
struct ScenarioPhase {
  std::string name;
  double start = 0.0, end = 0.0;  // [s]
  // RMSE of the end-effector position: of the components `position_axes` (0 = x, 1 = y, 2 = z) of
  // p_ee − p_des, i.e. √(mean over ticks of Σ_axes e_a²).
  std::vector<int> position_axes{0, 1, 2};
  // RMSE of the contact force: of the components `force_axes` of λ_link − λ_des on `force_link`, λ the
  // true force on the robot (zero while out of contact), λ_des the reference's. 0: not taken.
  int force_link = 0;
  std::vector<int> force_axes{0, 1, 2};
  int human_link = 0;  // the largest true force magnitude on this link in the window; 0: not taken
};

struct Scenario {
  std::string name;         // from the file, or the file's stem
  std::string file;         // the file it was read from
  std::string model_path;   // URDF: the file's `model`, joined to the file's directory if relative
  double duration = 0.0;    // [s]
  Eigen::VectorXd initial_q, initial_v;  // n, n
  ControllerSettings controller;
  bool feedback_policy = false;  // between updates: u = u₀ + K₀ (x − x₀) instead of holding u₀
  UpdateMode update_mode = UpdateMode::LockStep;
  std::vector<PiecewiseTrajectory::Segment> reference;  // absolute, world frame
  std::vector<Obstacle> obstacles;
  std::vector<ScenarioHand> hands;
  // The plant: its engine, and what every engine takes: the control period (the experiment's: the
  // controller is updated once per period), the sub-steps, the model errors
  // (plant.{joint_damping, armature, friction_loss, mass_scale, payload}) and the feedback channel
  // (feedback.*). A material whose file gives no friction_coefficient is frictionless on both.
  PlantEngine plant_engine = PlantEngine::Builtin;
  PlantSettings plant;
  // plant.sensing: the controller and the offset-free estimate get the encoders' readings and their
  // filtered difference (sim/joint_encoder.hpp, estimation/joint_velocity_filter.hpp) instead of the
  // plant's exact q and q̇; the metrics keep the truth. Without the key: the exact state.
  bool sensed_state = false;
  JointEncoderSettings encoder;
  JointVelocityFilterSettings velocity_filter;
  // The offset-free MPC (`disturbance`): the robot's loop estimates the torque the controller's model
  // does not explain from the state and the applied torque, and the controller predicts with it.
  bool disturbance_estimation = false;
  DisturbanceEstimatorSettings disturbance;
  // disturbance.calibration: a load-data determination before the task (gravity_calibration.hpp),
  // run by calibrateScenario (scenario_plant.hpp) on a plant of its own; its samples then sit in
  // disturbance.gravity.calibration and the proprioceptive channel's gravity settings.
  GravityCalibrationSettings gravity_calibration;
  // disturbance.joint_torque_feedback, with the estimate enabled: the joints' losses between drive
  // and sensor taken out of the command (estimation/joint_torque_feedback.hpp).
  std::optional<JointTorqueFeedbackSettings> joint_torque_feedback;
  double mujoco_impedance = MujocoPlantSettings{}.impedance;  // plant.mujoco.impedance
  int mujoco_noslip_iterations = MujocoPlantSettings{}.noslip_iterations;  // plant.mujoco.noslip_iterations
  std::vector<int> body_links;   // the links whose true contact force max_contact_force_N takes
  std::vector<ScenarioPhase> phases;
  int log_every = 10;            // control periods between rows of log.csv
};

// Throws std::invalid_argument (file, dotted key, expectation) on any error in the file or an
// override, and on an override that is not KEY=VALUE or whose path does not exist.
Scenario loadScenario(const std::string& path, const std::vector<std::string>& overrides = {});
// The same from the text of a file; `source_name` stands for its path, in messages and as the file
// whose directory a relative `model` is resolved in.
Scenario loadScenarioFromString(const std::string& yaml, const std::string& source_name,
                                const std::vector<std::string>& overrides = {});

// The names plant.engine, update_mode and feedback.mode take in a scenario file.
const char* toString(PlantEngine engine);
const char* toString(UpdateMode mode);
const char* toString(FeedbackMode mode);

}  // namespace cfmpc

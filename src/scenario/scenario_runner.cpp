// The closed loop of a scenario (see scenario_runner.hpp): the controller against a Plant, the
// period's record handed to the metrics, the log, the plots and the observer.

#include "cfmpc/scenario/scenario_runner.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <optional>
#include <utility>
#include <ostream>
#include <stdexcept>
#include <vector>

#include "cfmpc/dynamics/gravity_regressor.hpp"
#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/mpc/controller.hpp"
#include "cfmpc/mpc/reference_trajectory.hpp"
#include "cfmpc/scenario/scenario_log.hpp"
#include "cfmpc/scenario/scenario_metrics.hpp"
#include "cfmpc/scenario/scenario_plant.hpp"
#include "cfmpc/scenario/scenario_plots.hpp"

namespace cfmpc {

namespace {

std::vector<PayloadEstimate> estimatesOf(const GravityParameterEstimator* gravity) {
  std::vector<PayloadEstimate> out;
  if (gravity)
    for (size_t i = 0; i < gravity->settings().links.size(); ++i) out.push_back(gravity->payload(i));
  return out;
}

// What the plant's model errors add to each identified link, as a point mass in the link's frame.
std::vector<PayloadEstimate> truthOf(const Model& model, const ModelErrors& errors, const std::vector<int>& links) {
  std::vector<PayloadEstimate> out;
  int payload_link = 0;
  const Inertia payload = errors.payload_mass > 0.0 ? errors.payload(model, payload_link) : Inertia{};
  for (int link : links) {
    Eigen::Vector4d phi = (errors.massScaleOf(link) - 1.0) * gravityParameters(model.link(link).inertia);
    if (link == payload_link) phi += gravityParameters(payload);
    PayloadEstimate e;
    e.link = link;
    e.mass = phi(0);
    if (phi(0) != 0.0) e.center = phi.tail<3>() / phi(0);
    out.push_back(e);
  }
  return out;
}

}  // namespace

ScenarioSummary runScenario(const Scenario& scenario, Plant& plant, const RunOptions& options) {
  const auto model = std::make_shared<const Model>(plant.model());
  const int nq = model->nq(), nv = model->nv();
  const auto references = std::make_shared<const PiecewiseTrajectory>(scenario.reference);
  Controller controller(model, scenario.controller, references);
  plant.reset(scenario.initial_q, scenario.initial_v);

  const double period = plant.controlPeriod();
  // The offset-free MPC's estimate, updated every period from what the robot measures and commands.
  std::optional<DisturbanceEstimator> disturbance;
  if (scenario.disturbance_estimation && !scenario.gravity_calibration.poses.empty() &&
      scenario.disturbance.gravity.calibration.empty())
    throw std::invalid_argument(scenario.file + ": disturbance.calibration has poses but no samples: run it first "
                                "(calibrateScenario, then makePlant of its result)");
  if (scenario.disturbance_estimation) {
    DisturbanceEstimatorSettings settings = scenario.disturbance;
    settings.observer.sample_period = period;
    disturbance.emplace(*model, settings);
    disturbance->reset(scenario.initial_q, scenario.initial_v, 0.0);
  }
  std::optional<JointTorqueFeedback> joint_torque_feedback;
  if (scenario.joint_torque_feedback) {
    JointTorqueFeedbackSettings settings = *scenario.joint_torque_feedback;
    settings.sample_period = period;
    joint_torque_feedback.emplace(nv, settings);
  }
  // What the robot measures of its state: the plant's exact q and q̇, or the encoders' readings and
  // their filtered difference (plant.sensing).
  std::optional<JointEncoder> encoder;
  std::optional<JointVelocityFilter> velocity_filter;
  if (scenario.sensed_state) {
    encoder.emplace(nq, scenario.encoder);
    JointVelocityFilterSettings settings = scenario.velocity_filter;
    settings.sample_period = period;
    velocity_filter.emplace(nq, settings);
    velocity_filter->reset(encoder->read(scenario.initial_q), scenario.initial_v);
  }
  std::vector<PayloadEstimate> after_tare;
  std::pair<long, long> learning_ticks{0, 0};  // after the tare: learning, all
  const auto update = [&](double t, const Eigen::VectorXd& state, Span<ContactFeedback> feedback) -> const Command& {
    if (!disturbance) return controller.update(t, state, feedback);
    return controller.update(t, state, feedback, disturbance->disturbance());
  };
  const long ticks = std::lround(scenario.duration / period);
  const int ee_frame = model->frameIndex(scenario.controller.ocp.end_effector_frame);
  Data data(*model);

  ScenarioMetrics metrics(scenario, *model, ticks);
  const std::vector<LogColumn> columns = scenarioLogColumns(nq);
  std::optional<ScenarioLog> log;
  std::optional<ScenarioPlots> plots;
  std::filesystem::path dir;
  if (!options.output_directory.empty()) {
    dir = options.output_directory;
    std::error_code error;
    std::filesystem::create_directories(dir, error);  // a failure shows as the log's
    log.emplace((dir / "log.csv").string(), columns);
    if (options.plots) plots.emplace(scenario, nq, period);
  }

  // The command in force and, in real-time emulation, the one being computed.
  Command active(nv), pending(nv);
  gravityTorque(*model, data, scenario.initial_q);
  active.torque = data.gravity_torque;
  active.state.head(nq) = scenario.initial_q;
  long pending_ready = -1;  // tick from which `pending` applies; −1: the controller is idle
  Eigen::VectorXd x(nq + nv), torque(nv);
  const PlantStep* step = &plant.last();
  double last_progress = 0.0;

  for (long i = 0; i < ticks; ++i) {
    const double t = static_cast<double>(i) * period;
    if (!encoder) x << step->q, step->v;
    else if (i == 0) x << encoder->last(), velocity_filter->velocity();
    else x << encoder->read(step->q), velocity_filter->update(encoder->last());
    if (disturbance && i > 0) {
      disturbance->update(t, x.head(nq), x.tail(nv), step->report->joint_torque, step->feedback);
      // The identified payload into the controller's model, its inertia with it; none: the nominal link.
      if (const int k = disturbance->payload().link; k > 0) {
        const PayloadEstimate& p = disturbance->payload();
        const Inertia& nominal = model->link(k).inertia;
        controller.setLinkInertia(k, p.mass > 0.0 ? nominal + Inertia{p.mass, p.center, Eigen::Matrix3d::Zero()} : nominal);
      }
      if (t >= scenario.disturbance.tare_time) {
        if (learning_ticks.second == 0) after_tare = estimatesOf(disturbance->gravity());
        ++learning_ticks.second;
        if (disturbance->learning()) ++learning_ticks.first;
      }
    }
    bool updated = false;
    if (scenario.update_mode == UpdateMode::LockStep) {
      active = update(t, x, step->feedback);
      updated = true;
    } else {
      if (pending_ready >= 0 && i >= pending_ready) {
        active = pending;
        pending_ready = -1;
      }
      if (pending_ready < 0) {
        pending = update(t, x, step->feedback);
        const long delay = std::max(1L, static_cast<long>(std::ceil(pending.solve_time / period - 1e-9)));
        pending_ready = i + delay;
        updated = true;
      }
    }
    const Command& latest = scenario.update_mode == UpdateMode::LockStep ? active : pending;
    if (scenario.feedback_policy) controller.computePolicyTorque(active, x, torque);
    else torque = active.torque;
    if (joint_torque_feedback) torque += joint_torque_feedback->compensation();

    forwardKinematics(*model, data, step->q);
    const Eigen::Vector3d ee = framePlacement(*model, data, ee_frame).translation;
    const Reference reference = references->at(t);
    PeriodRecord record;
    record.tick = i;
    record.time = t;
    record.measured_state = &x;
    record.feedback = step->feedback;
    record.command = &latest;
    record.updated = updated;
    record.applied_torque = &torque;
    record.step = step;
    record.end_effector = &ee;
    record.reference = &reference;
    metrics.sample(record);
    if (plots) plots->sample(record);
    if (log && i % scenario.log_every == 0) log->write(record);
    if (options.observer) options.observer(record);

    const size_t in_contact = step->contacts.size();
    step = &plant.step(torque);
    if (joint_torque_feedback) joint_torque_feedback->update(step->report->applied_torque, step->report->joint_torque);
    metrics.sampleStep(t, period, *step);
    if (step->status != PlantStatus::Ok) break;
    if (options.progress && metrics.duration() >= last_progress + 1.0 - 1e-9) {
      last_progress = std::floor(metrics.duration() + 1e-9);
      *options.progress << scenario.name << ": t = " << std::fixed << std::setprecision(1) << metrics.duration() << " / "
                        << scenario.duration << " s, contacts " << in_contact << ", max body |λ| so far "
                        << std::setprecision(2) << metrics.maxContactForce() << " N, last update "
                        << std::setprecision(0) << latest.solve_time * 1e6 << " us\n"
                        << std::defaultfloat;
    }
  }
  log.reset();

  ScenarioSummary summary = metrics.summary();
  if (disturbance) {
    DisturbanceSummary& d = summary.disturbance;
    d.present = true;
    d.after_tare = after_tare;
    d.at_end = estimatesOf(disturbance->gravity());
    d.truth = truthOf(*model, scenario.plant.model_errors, scenario.disturbance.gravity.links);
    d.final_disturbance = disturbance->disturbance();
    d.learning_fraction = learning_ticks.second > 0 ? static_cast<double>(learning_ticks.first) / learning_ticks.second : 0.0;
  }
  if (!dir.empty()) {
    std::ofstream json(dir / "summary.json");
    json << toJson(summary);
    if (!json) throw std::runtime_error("cannot write " + (dir / "summary.json").string());
    if (plots) plots->write(dir, columns, metrics.solveTimes(), options.progress);
  }
  return summary;
}

ScenarioSummary runScenario(const Scenario& scenario, const RunOptions& options) {
  const Model model = loadUrdf(scenario.model_path);
  const Scenario calibrated = calibrateScenario(scenario, model);
  const std::unique_ptr<Plant> plant = makePlant(calibrated, model);
  return runScenario(calibrated, *plant, options);
}

}  // namespace cfmpc

// cfmpc_python_reference MODEL [--updates N | --estimation | --mujoco URDF STEPS]: the C++ side of the
// Python tests and of the binding overhead benchmark, printing JSON (doubles to 17 digits, so that
// they read back exactly). At fixed inputs (those of python/tests/reference_inputs.py):
//  - by default, the mass matrix, RNEA torque, forward dynamics, and the command of N Controller
//    updates on a hold at the start pose (t = k ms, the same state every time), with the mean wall
//    time per update;
//  - --estimation: the hold controller driving link 3 onto a box in the built-in Simulator, and the
//    ProprioceptiveContactEstimator (joint torques and base sensor) on the plant's readings every
//    period; the last true contact and what the estimator found;
//  - --mujoco (where cfmpc::mujoco is built): STEPS periods of the MuJoCo plant under a fixed command
//    with the flange's link on a small table; every period's state, sensor readings and contacts.

#include <Eigen/Core>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/dynamics/forward_dynamics.hpp"
#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/estimation/proprioceptive_contact_estimator.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/mpc/controller.hpp"
#include "cfmpc/sim/obstacle.hpp"
#include "cfmpc/sim/simulator.hpp"
#ifdef CFMPC_PYTHON_MUJOCO
#include "cfmpc/mujoco/mujoco_plant.hpp"
#endif

namespace {

std::string json(const Eigen::MatrixXd& m) {
  std::ostringstream out;
  out.precision(17);
  out << "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    out << (i ? "," : "") << (m.cols() > 1 ? "[" : "");
    for (Eigen::Index j = 0; j < m.cols(); ++j) out << (j ? "," : "") << m(i, j);
    out << (m.cols() > 1 ? "]" : "");
  }
  out << "]";
  return out.str();
}

std::string json(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

std::string json(const std::vector<cfmpc::ContactFeedback>& contacts) {
  std::string out = "[";
  for (size_t i = 0; i < contacts.size(); ++i)
    out += (i ? "," : "") + std::string("{\"link\":") + std::to_string(contacts[i].link) + ",\"point\":" +
           json(contacts[i].point) + ",\"force\":" + json(contacts[i].force) + "}";
  return out + "]";
}

std::string json(cfmpc::Span<cfmpc::TrueContact> contacts) {
  std::string out = "[";
  for (size_t i = 0; i < contacts.size(); ++i)
    out += (i ? "," : "") + std::string("{\"link\":") + std::to_string(contacts[i].link) + ",\"point\":" +
           json(contacts[i].point) + ",\"force\":" + json(contacts[i].force) + "}";
  return out + "]";
}

// reference_inputs.py's hold_controller_settings: examples/02_mpc_loop.cpp's, one iteration.
cfmpc::ControllerSettings holdSettings() {
  cfmpc::ControllerSettings settings;
  settings.ocp.running = {500.0, 0.0, 0.5, 50.0};
  settings.ocp.terminal = settings.ocp.running;
  settings.ocp.control_weight = 5e-4;
  settings.ocp.barrier.weight = 5.0;
  settings.ocp.barrier.links = {1, 2, 3, 4, 5, 6, 7};
  settings.solver.max_iterations = 1;
  return settings;
}

// reference_inputs.py's ESTIMATION_*: the obstacle scenario's box, reached in a second instead of
// eight, and the estimator's settings.
int estimation(const std::shared_ptr<const cfmpc::Model>& model, const Eigen::VectorXd& q) {
  const int n = model->nq();
  cfmpc::Data data(*model);
  cfmpc::forwardKinematics(*model, data, q);
  const Eigen::Vector3d start = cfmpc::framePlacement(*model, data, model->frameIndex("lwr_flange")).translation;
  cfmpc::PiecewiseTrajectory::Segment hold, line, target;
  hold.end = 0.2;
  hold.from = start;
  line.kind = cfmpc::PiecewiseTrajectory::Kind::Line;
  line.start = 0.2;
  line.end = 1.2;
  line.from = start;
  line.to = Eigen::Vector3d(0.74, 0.0, 0.60);
  target.start = 1.2;
  target.end = 1e9;
  target.from = line.to;
  cfmpc::Controller controller(model, holdSettings(),
                               std::make_shared<cfmpc::PiecewiseTrajectory>(std::vector{hold, line, target}));
  const cfmpc::Obstacle box = cfmpc::Obstacle::box("box", Eigen::Vector3d(0.275, 0.0, 0.5225), Eigen::Matrix3d::Identity(),
                                                   Eigen::Vector3d(0.05, 0.15, 0.0225), cfmpc::ContactMaterial{1e4, 50.0, 0.0, false});
  cfmpc::Simulator robot(*model, cfmpc::Environment({box}));
  robot.reset(q, Eigen::VectorXd::Zero(n));
  cfmpc::ProprioceptiveContactEstimatorSettings settings;
  settings.base_sensor = true;
  settings.tare_time = 0.15;
  cfmpc::ProprioceptiveContactEstimator estimator(*model, settings);

  const int periods = 1600;
  const cfmpc::PlantStep* step = &robot.last();
  Eigen::VectorXd x(2 * n);
  std::vector<cfmpc::ContactFeedback> found;
  for (int k = 0; k < periods; ++k) {
    x << step->q, step->v;
    const cfmpc::Command& command = controller.update(step->time, x, {});
    step = &robot.step(command.torque);
    const cfmpc::Span<cfmpc::ContactFeedback> f = estimator.update(
        cfmpc::ArmSensorReadings{step->time, step->q, step->v, step->report->joint_torque, &step->report->base_wrench});
    found.assign(f.begin(), f.end());
  }
  std::cout << "{\"periods\":" << periods << ",\"time\":" << json(step->time) << ",\"q\":" << json(step->q)
            << ",\"truth\":" << json(step->contacts) << ",\"found\":" << json(found)
            << ",\"external_torque\":" << json(estimator.externalTorque())
            << ",\"external_wrench\":" << json(estimator.externalWrench()) << "}\n";
  return 0;
}

#ifdef CFMPC_PYTHON_MUJOCO
// reference_inputs.py's MUJOCO_*: a small table whose top is 2 mm into the flange's link (7) at Q, a fixed
// command, g(Q) plus a small push on each joint.
int mujoco(const cfmpc::Model& model, const std::string& urdf, const Eigen::VectorXd& q, int steps) {
  const int n = model.nq();
  cfmpc::Data data(model);
  Eigen::VectorXd push(n);
  push << 0.5, -1.0, 0.25, 0.75, -0.125, 0.0625, 0.03125;
  const Eigen::VectorXd command = cfmpc::gravityTorque(model, data, q) + push;
  const cfmpc::Obstacle table = cfmpc::Obstacle::box("table", Eigen::Vector3d(0.6, 0.0, 0.498), Eigen::Matrix3d::Identity(),
                                                     Eigen::Vector3d(0.05, 0.05, 0.01), cfmpc::ContactMaterial{1e4, 50.0, 0.0, false});
  cfmpc::MujocoPlant plant(model, urdf, cfmpc::Environment({table}));
  plant.reset(q, Eigen::VectorXd::Zero(n));
  std::cout << "{\"command\":" << json(command) << ",\"steps\":[";
  for (int k = 0; k < steps; ++k) {
    const cfmpc::PlantStep& s = plant.step(command);
    std::cout << (k ? "," : "") << "{\"time\":" << json(s.time) << ",\"q\":" << json(s.q) << ",\"v\":" << json(s.v)
              << ",\"applied_torque\":" << json(s.report->applied_torque)
              << ",\"joint_torque\":" << json(s.report->joint_torque)
              << ",\"base_wrench\":" << json(s.report->base_wrench) << ",\"contacts\":" << json(s.contacts) << "}";
  }
  std::cout << "]}\n";
  return 0;
}
#endif

}  // namespace

int main(int argc, char** argv) try {
  if (argc < 2) {
    std::cerr << "usage: " << argv[0] << " MODEL [--updates N | --estimation | --mujoco URDF STEPS]\n";
    return 2;
  }
  int updates = 1;
  if (argc >= 4 && std::string(argv[2]) == "--updates") updates = std::stoi(argv[3]);
  const auto model = std::make_shared<const cfmpc::Model>(cfmpc::loadUrdf(argv[1]));
  const int n = model->nq();

  // reference_inputs.py holds the same numbers.
  Eigen::VectorXd q(n), v(n), a(n), tau(n);
  q << 0.0, -0.4, 0.0, 1.4, 0.0, -0.6, 0.0;
  v << 0.1, -0.2, 0.3, -0.1, 0.2, 0.05, -0.3;
  a << 0.5, -0.3, 0.2, 0.1, -0.4, 0.3, 0.2;
  tau << 1.0, 20.0, -2.0, 5.0, 0.5, -1.0, 0.2;
  if (argc >= 3 && std::string(argv[2]) == "--estimation") return estimation(model, q);
  if (argc >= 3 && std::string(argv[2]) == "--mujoco") {
#ifdef CFMPC_PYTHON_MUJOCO
    if (argc < 5) throw std::invalid_argument("--mujoco URDF STEPS");
    return mujoco(*model, argv[3], q, std::stoi(argv[4]));
#else
    std::cerr << "cfmpc_python_reference: built without cfmpc::mujoco\n";
    return 3;
#endif
  }

  cfmpc::Data data(*model);
  const Eigen::MatrixXd M = cfmpc::crba(*model, data, q);
  const Eigen::VectorXd rnea_tau = cfmpc::rnea(*model, data, q, v, a);
  cfmpc::forwardDynamics(*model, data, q, v, tau);
  const Eigen::VectorXd ddq = data.ddq;

  // The Controller of examples/02_mpc_loop.cpp, holding the flange where it is at q.
  const cfmpc::ControllerSettings settings = holdSettings();
  cfmpc::forwardKinematics(*model, data, q);
  cfmpc::PiecewiseTrajectory::Segment hold;
  hold.end = 1e9;
  hold.from = cfmpc::framePlacement(*model, data, model->frameIndex("lwr_flange")).translation;
  cfmpc::Controller controller(model, settings, std::make_shared<cfmpc::PiecewiseTrajectory>(std::vector{hold}));

  Eigen::VectorXd x(2 * n);
  x << q, Eigen::VectorXd::Zero(n);
  const auto start = std::chrono::steady_clock::now();
  const cfmpc::Command* command = nullptr;
  for (int k = 0; k < updates; ++k) command = &controller.update(1e-3 * k, x, {});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::cout.precision(17);
  std::cout << "{\"M\":" << json(M) << ",\"rnea\":" << json(rnea_tau) << ",\"ddq\":" << json(ddq)
            << ",\"hold_position\":" << json(hold.from) << ",\"updates\":" << updates
            << ",\"update_seconds_mean\":" << seconds / updates << ",\"torque\":" << json(command->torque)
            << ",\"status\":\"" << cfmpc::toString(command->status) << "\",\"cost\":" << command->cost << "}\n";
  return 0;
} catch (const std::exception& e) {
  std::cerr << "cfmpc_python_reference: " << e.what() << "\n";
  return 1;
}

// cfmpc_python_reference MODEL [--updates N]: the C++ side of the Python tests and of the binding
// overhead benchmark. At fixed inputs (those of python/tests/reference_inputs.py) it prints, as JSON,
// the mass matrix, RNEA torque, forward dynamics, and the command of N Controller updates on a hold
// at the start pose (t = k ms, the same state every time), with the mean wall time per update.

#include <Eigen/Core>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/dynamics/forward_dynamics.hpp"
#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/mpc/controller.hpp"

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

}  // namespace

int main(int argc, char** argv) try {
  if (argc < 2) {
    std::cerr << "usage: " << argv[0] << " MODEL [--updates N]\n";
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

  cfmpc::Data data(*model);
  const Eigen::MatrixXd M = cfmpc::crba(*model, data, q);
  const Eigen::VectorXd rnea_tau = cfmpc::rnea(*model, data, q, v, a);
  cfmpc::forwardDynamics(*model, data, q, v, tau);
  const Eigen::VectorXd ddq = data.ddq;

  // The Controller of examples/02_mpc_loop.cpp, holding the flange where it is at q.
  cfmpc::ControllerSettings settings;
  settings.ocp.running = {500.0, 0.0, 0.5, 50.0};
  settings.ocp.terminal = settings.ocp.running;
  settings.ocp.control_weight = 5e-4;
  settings.ocp.barrier.weight = 5.0;
  settings.ocp.barrier.links = {1, 2, 3, 4, 5, 6, 7};
  settings.solver.max_iterations = 1;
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

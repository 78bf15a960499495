// 02 — cfmpc inside one's own control loop. The controller is configured in code — the paper's
// obstacle experiment (§IV-B): reach 15 cm forward and up while an unknown box stands in front of
// link 3 — and drives the built-in simulator, one 1 ms period at a time:
// measure (state and contact feedback) → update the MPC → apply u₀ → step the robot.
// (A scenario file, read by cfmpc_scenario, says the same for the command line.)
//
// Usage: cfmpc_example_02_mpc_loop [path/to/lwr4plus.urdf]

#include <algorithm>
#include <exception>
#include <iostream>
#include <memory>
#include <string>

#include "cfmpc/model/urdf.hpp"
#include "cfmpc/mpc/controller.hpp"
#include "cfmpc/sim/simulator.hpp"

int main(int argc, char** argv) try {
  const std::string urdf = argc > 1 ? argv[1] : CFMPC_MODEL_DIR "/lwr4plus.urdf";
  const auto model = std::make_shared<const cfmpc::Model>(cfmpc::loadUrdf(urdf));

  // The OCP of eq. (10) with the paper's horizon (T = 5, Δt = 25 ms): end-effector position and joint
  // velocity costs, and the contact-force barrier (eq. 16) at λ_max = 15 N on every link.
  cfmpc::ControllerSettings settings;
  settings.ocp.running = {/*position*/ 500.0, /*orientation*/ 0.0, /*velocity*/ 0.5, /*state_limits*/ 50.0};
  settings.ocp.terminal = settings.ocp.running;
  settings.ocp.control_weight = 5e-4;  // c_u ‖u − g(q)‖²
  settings.ocp.barrier.weight = 5.0;
  settings.ocp.barrier.links = {1, 2, 3, 4, 5, 6, 7};
  settings.solver.max_iterations = 1;  // one warm-started Box-FDDP iteration per update

  // Hold the start for 1 s, then 15 cm forward and up over 8 s: out of reach once link 3 rests on the box.
  cfmpc::PiecewiseTrajectory::Segment hold, reach;
  hold.end = 1.0;
  hold.from = {0.588254, 0.0, 0.532799};
  reach.kind = cfmpc::PiecewiseTrajectory::Kind::Line;
  reach.start = 1.0;
  reach.end = 9.0;
  reach.from = hold.from;
  reach.to = {0.74, 0.0, 0.60};
  cfmpc::Controller mpc(model, settings, std::make_shared<cfmpc::PiecewiseTrajectory>(std::vector{hold, reach}));

  // The robot: the simulated LWR with a padded box (1e4 N/m) that the controller knows nothing of,
  // and contact feedback with MCP-EP's rates, latency and noise (the channel's defaults).
  cfmpc::ContactMaterial padding;
  padding.stiffness = 1.0e4;
  padding.damping = 50.0;
  const cfmpc::Obstacle box = cfmpc::Obstacle::box("box", {0.275, 0.0, 0.5225}, Eigen::Matrix3d::Identity(),
                                                    {0.05, 0.15, 0.0225}, padding);
  cfmpc::Simulator robot(*model, cfmpc::Environment({box}));
  Eigen::VectorXd q0(model->nq());
  q0 << 0.0, -0.4, 0.0, 1.4, 0.0, -0.6, 0.0;
  robot.reset(q0, Eigen::VectorXd::Zero(model->nv()));

  Eigen::VectorXd x(model->nq() + model->nv());
  double peak_force = 0.0;
  const cfmpc::PlantStep* measured = &robot.last();
  for (int tick = 0; tick < 10000; ++tick) {
    x << measured->q, measured->v;
    const cfmpc::Command& command = mpc.update(measured->time, x, measured->feedback);
    measured = &robot.step(command.torque);  // u₀ for 1 ms
    for (const cfmpc::TrueContact& c : measured->contacts) peak_force = std::max(peak_force, c.force.norm());
    if (tick % 2000 == 0)
      std::cout << "t = " << measured->time << " s, status " << cfmpc::toString(command.status) << ", "
                << command.active_contacts << " contact(s) in the OCP, solve " << 1e6 * command.solve_time << " us\n";
  }
  std::cout << "largest contact force: " << peak_force << " N (barrier at " << settings.ocp.barrier.maximum_force
            << " N)\n";
  return peak_force < 3.0 * settings.ocp.barrier.maximum_force ? 0 : 1;
} catch (const std::exception& e) {
  std::cerr << "cfmpc_example_02_mpc_loop: " << e.what() << "\n";
  return 1;
}

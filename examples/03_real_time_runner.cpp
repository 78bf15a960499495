// 03 — the MPC as it runs on a robot (paper Fig. 5): the runner's thread solves as fast as it can,
// while this 1 kHz loop, paced by the wall clock, applies u = u₀ + K₀ (x − x₀) of the latest solution
// and hands the contact feedback on as the estimator delivers it. Nobody waits for anybody; the
// counters at the end say how late the loop was and how old the solutions it used.
//
// Usage: cfmpc_example_03_real_time_runner [path/to/scenario.yaml] [seconds] [--default-scheduling]
//        (hybrid.yaml, 5 s; without the flag both threads ask for SCHED_FIFO, taken if permitted)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <pthread.h>

#include "cfmpc/model/urdf.hpp"
#include "cfmpc/mpc/real_time_runner.hpp"
#include "cfmpc/scenario/scenario.hpp"
#include "cfmpc/sim/simulator.hpp"

int main(int argc, char** argv) try {
  using Clock = std::chrono::steady_clock;
  const std::string file = argc > 1 ? argv[1] : CFMPC_SCENARIO_DIR "/hybrid.yaml";
  const double seconds = argc > 2 ? std::stod(argv[2]) : 5.0;
  const bool real_time = !(argc > 3 && std::string(argv[3]) == "--default-scheduling");
  const cfmpc::Scenario scenario = cfmpc::loadScenario(file);
  const auto model = std::make_shared<const cfmpc::Model>(cfmpc::loadUrdf(scenario.model_path));

  std::vector<cfmpc::HumanHand> hands;
  for (const cfmpc::ScenarioHand& h : scenario.hands)
    hands.emplace_back(*model, h.link, h.radius, h.material, h.path, h.interpolation);
  cfmpc::SimulatorSettings simulator;
  simulator.plant = scenario.plant;
  cfmpc::Simulator robot(*model, cfmpc::Environment(scenario.obstacles), hands, simulator);
  robot.reset(scenario.initial_q, scenario.initial_v);

  cfmpc::RealTimeRunnerSettings settings;
  settings.control_period = scenario.plant.control_period;
  settings.mpc_priority = real_time ? 80 : 0;  // below the control loop's 90: the loop preempts the solve
  cfmpc::RealTimeRunner runner(model, scenario.controller,
                               std::make_shared<cfmpc::PiecewiseTrajectory>(scenario.reference), settings);
  const bool loop_real_time = real_time && cfmpc::setRealTimePriority(pthread_self(), 90);

  const int n = model->nv();
  Eigen::VectorXd x(2 * n), u(n);
  const cfmpc::PlantStep* measured = &robot.last();
  auto deliveries = robot.feedbackChannel().deliveries();
  double peak_body_force = 0.0;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(settings.control_period));
  const long ticks = std::lround(std::min(seconds, scenario.duration) / settings.control_period);

  runner.start();
  const auto began = Clock::now();
  auto next = began;
  for (long tick = 0; tick < ticks; ++tick) {
    x << measured->q, measured->v;
    runner.control(measured->time, x, u);                  // the latest solution, never waiting for one
    measured = &robot.step(u);                             // the robot for one period
    if (robot.feedbackChannel().deliveries() != deliveries) {  // the estimator delivered
      deliveries = robot.feedbackChannel().deliveries();
      runner.setFeedback(measured->feedback);
    }
    for (const cfmpc::TrueContact& c : measured->contacts)
      if (std::count(scenario.body_links.begin(), scenario.body_links.end(), c.link))
        peak_body_force = std::max(peak_body_force, c.force.norm());
    next += period;
    // A loop more than a period behind starts its schedule again rather than rushing the missed ticks.
    if (Clock::now() > next + period) next = Clock::now();
    std::this_thread::sleep_until(next);
  }
  const double wall = std::chrono::duration<double>(Clock::now() - began).count();
  runner.stop();

  const cfmpc::RealTimeStatistics s = runner.statistics();
  std::cout << scenario.name << ": " << ticks * settings.control_period << " s simulated in " << wall
            << " s of wall time; control loop SCHED_FIFO " << (loop_real_time ? "yes" : "no") << "\n"
            << cfmpc::toText(s) << "  MPC updates per second " << static_cast<double>(s.mpc_updates) / wall
            << "\n  max body contact force " << peak_body_force << " N (barrier at "
            << scenario.controller.ocp.barrier.maximum_force << " N)\n";
  return 0;
} catch (const std::exception& e) {
  std::cerr << "cfmpc_example_03_real_time_runner: " << e.what() << "\n";
  return 1;
}

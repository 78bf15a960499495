// 04 — cfmpc on a robot: its 1 kHz loop (paper Fig. 5: the sensors read and the torque commanded
// at 1 kHz) with the contact estimator on the robot's own sensors in place of a simulator's
// feedback: read q, v, the link-side joint torques τ_J and the base F/T sensor's wrench → update
// the ProprioceptiveContactEstimator → update the MPC with the contacts it found → send u₀.
//
// The loop knows the robot only through RobotInterface (robot_interface.hpp). Here it is a stand-in,
// cfmpc's simulator with noisy sensors and an offset on the base sensor (simulated_robot.hpp: a
// hand presses link 3 from about 1.3 s to 3.1 s); a lab links its driver instead.
//
// Usage: cfmpc_example_04_robot_loop [path/to/lwr4plus.urdf]

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "cfmpc/estimation/proprioceptive_contact_estimator.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/mpc/controller.hpp"
#include "robot_interface.hpp"
#include "simulated_robot.hpp"

int main(int argc, char** argv) try {
  const std::string urdf = argc > 1 ? argv[1] : CFMPC_MODEL_DIR "/lwr4plus.urdf";
  const auto model = std::make_shared<const cfmpc::Model>(cfmpc::loadUrdf(urdf));
  Eigen::VectorXd q0(model->nq());
  q0 << 0.0, -0.4, 0.0, 1.4, 0.0, -0.6, 0.0;
  SimulatedRobot simulated(*model, q0);
  RobotInterface& robot = simulated;

  // The estimator on both sensors: the base's wrench sizes pushes that few joints feel (one on
  // link 3 loads joints 1 and 2 only). The tare zeroes what the model gets wrong at rest, the base
  // sensor's offset among it; the arm must be free of contact for tare_time.
  cfmpc::ProprioceptiveContactEstimatorSettings sensing;
  sensing.base_sensor = true;
  sensing.tare_time = 0.5;
  sensing.observer.sample_period = robot.samplePeriod();
  cfmpc::ProprioceptiveContactEstimator estimator(*model, sensing);

  // The MPC of example 02: the paper's horizon and costs, the barrier at λ_max = 15 N on every link.
  cfmpc::ControllerSettings settings;
  settings.ocp.running = {/*position*/ 500.0, /*orientation*/ 0.0, /*velocity*/ 0.5, /*state_limits*/ 50.0};
  settings.ocp.terminal = settings.ocp.running;
  settings.ocp.control_weight = 5e-4;
  settings.ocp.barrier.weight = 5.0;
  settings.ocp.barrier.links = {1, 2, 3, 4, 5, 6, 7};
  settings.solver.max_iterations = 1;

  // The task: hold the flange through the tare, then 5 cm forward and 4 cm up over 3 s.
  cfmpc::PiecewiseTrajectory::Segment hold, reach;
  hold.end = 0.5;
  hold.from = {0.588254, 0.0, 0.532799};
  reach.kind = cfmpc::PiecewiseTrajectory::Kind::Line;
  reach.start = hold.end;
  reach.end = 3.5;
  reach.from = hold.from;
  reach.to = {0.638, 0.0, 0.573};
  cfmpc::Controller mpc(model, settings, std::make_shared<cfmpc::PiecewiseTrajectory>(std::vector{hold, reach}));

  const double duration = 4.0;  // [s]
  const long ticks = std::lround(duration / robot.samplePeriod());
  const long print_every = std::lround(0.5 / robot.samplePeriod());
  Eigen::VectorXd x(model->nq() + model->nv());
  double peak_true_force = 0.0;
  long touched = 0, found_on_touched_link = 0;
  for (long tick = 0; tick < ticks; ++tick) {
    const RobotSensors& s = robot.read();
    const double now = s.time;  // s is the next sample's once send() returns
    const cfmpc::Span<cfmpc::ContactFeedback> contacts =
        estimator.update(cfmpc::ArmSensorReadings{s.time, s.q, s.v, s.joint_torque, &s.base_wrench});
    x << s.q, s.v;
    const cfmpc::Command& command = mpc.update(s.time, x, contacts);
    if (!robot.send(command.torque)) {
      std::fprintf(stderr, "cfmpc_example_04_robot_loop: the robot refused the command at t = %.3f s\n", now);
      return 1;
    }

    // The rest is the printout, with the ground truth only the stand-in has. (A robot's loop would
    // not print: it hands such figures to a thread that may block.)
    for (const cfmpc::TrueContact& c : robot.trueContacts()) {
      peak_true_force = std::max(peak_true_force, c.force.norm());
      if (c.force.norm() < 1.0) continue;  // below what the estimator is tuned to see
      ++touched;
      for (const cfmpc::ContactFeedback& f : contacts) found_on_touched_link += f.link == c.link;
    }
    if (tick % print_every == 0) {
      std::printf("t = %.1f s  %s  found:", now, estimator.tared() ? "tared " : "taring");
      if (contacts.empty()) std::printf(" -");
      for (const cfmpc::ContactFeedback& f : contacts) std::printf(" link %d %.1f N", f.link, f.force.norm());
      std::printf("  true:");
      if (robot.trueContacts().empty()) std::printf(" -");
      for (const cfmpc::TrueContact& c : robot.trueContacts()) std::printf(" link %d %.1f N", c.link, c.force.norm());
      std::printf("  (%s)\n", cfmpc::toString(command.status));
    }
  }
  std::printf("largest true body force: %.1f N (barrier at %.0f N); the touched link found in %ld of %ld periods in contact\n",
              peak_true_force, settings.ocp.barrier.maximum_force, found_on_touched_link, touched);
  return found_on_touched_link > 0 && peak_true_force < 3.0 * settings.ocp.barrier.maximum_force ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "cfmpc_example_04_robot_loop: %s\n", e.what());
  return 1;
}

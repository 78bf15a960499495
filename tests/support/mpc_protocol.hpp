#pragma once
// The MPC protocol of docs/benchmark-ocp.md run through cfmpc::Controller, the closed loop's own
// update: episodes of 300 updates from x₀, each applying u₀ for 1 ms to a plant, the next update
// warm-started by the controller from its previous solution. Shared by cfmpc_bench_mpc (timing) and
// cfmpc_count_update (instruction counts) so that both replay the same updates, and by
// tests/mpc/test_controller.cpp, which checks the controller on it.

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "cfmpc/dynamics/forward_dynamics.hpp"
#include "cfmpc/mpc/controller.hpp"
#include "support/benchmark_ocp.hpp"

namespace cfmpc::bench {

[[noreturn]] inline void die(const std::string& message) {
  std::fprintf(stderr, "ERROR: %s\n", message.c_str());
  std::abort();
}

// One update of a closed loop: what it was given (time, measured state x̃, contact feedback) and
// the command it returned, against which a replay is checked.
struct RecordedUpdate {
  double time = 0.0;      // [s]
  Eigen::VectorXd state;  // 2n
  std::vector<ContactFeedback> feedback;
  Eigen::VectorXd torque;  // n, u₀ as the closed loop applied it
};

// A closed loop's updates, in order, and what a Controller needs to replay them: updates[0] is the
// loop's first, cold-started update; every later one is warm-started from its predecessor.
struct Recording {
  std::shared_ptr<const Model> model;
  ControllerSettings settings;
  std::shared_ptr<const ReferenceTrajectory> references;
  std::vector<RecordedUpdate> updates;
};

// One Box-FDDP iteration per update (iterations = 1), or up to `iterations` to the stopping
// tolerance 5e-5 (BoxFddpSettings' default, Crocoddyl's).
inline ControllerSettings protocolSettings(int iterations, int horizon = 5) {
  ControllerSettings s;
  s.ocp = benchmark_ocp::settings();
  s.ocp.horizon = horizon;
  s.solver.max_iterations = iterations;
  // "warm-started from the previous solution with its first state replaced by the measured one"
  s.warm_start = WarmStart::PreviousSolution;
  s.environment_stiffness = 3500.0;  // the benchmark springs' k_env
  // The benchmark's springs are bilateral and stay in place as the arm moves off them (|λ| passes
  // through 0 and the spring pulls). The default threshold, there against estimator noise, would drop
  // them near zero force; this ideal feedback has no noise, and a sign flip of λ̃ gives the same K.
  s.feedback_limits.minimum_force = 1e-9;
  return s;
}

// Feedback as an ideal estimator would report the benchmark's springs at q: r̃ = r_c(q) and
// λ̃ = K (r_env − r_c(q)). `kinematics` holds forwardKinematics(q).
inline void springFeedback(const Data& kinematics, const std::vector<SpringContact>& springs,
                           std::vector<ContactFeedback>& feedback) {
  feedback.clear();
  for (const SpringContact& c : springs) {
    ContactFeedback f;
    f.link = c.link;
    f.point = pointPosition(kinematics, c.link, c.point_in_link);
    f.force = c.force(f.point);
    feedback.push_back(f);
  }
}

// The springs the controller built from the feedback must be the benchmark's: the same link and
// point on it, the same K, and K r_env the same (r_env itself may slide in the contact plane, where
// K is blind), so that λ(r) agrees for every r.
inline void checkSpringsMatch(const Controller& controller, const std::vector<SpringContact>& springs, double time) {
  const Span<SpringContact> built = controller.ocp().contacts().active();
  const std::string when = " at t = " + std::to_string(time) + " s";
  if (built.size() != springs.size())
    die("the controller holds " + std::to_string(built.size()) + " springs, the benchmark " +
        std::to_string(springs.size()) + when);
  for (size_t i = 0; i < springs.size(); ++i) {
    const SpringContact& a = built[i];
    const SpringContact& b = springs[i];
    const std::string which = "spring on link " + std::to_string(b.link) + when;
    if (a.link != b.link) die(which + ": the controller's is on link " + std::to_string(a.link));
    if (!a.point_in_link.isApprox(b.point_in_link, 1e-9)) die(which + ": contact point differs");
    // K is rebuilt from the direction of λ̃, whose rounding error grows as |λ̃| → 0: hence 1e-6.
    if ((a.stiffness - b.stiffness).norm() > 1e-6 * b.stiffness.norm()) die(which + ": K differs");
    if ((a.stiffness * (a.environment_point - b.environment_point)).norm() > 1e-6)
      die(which + ": K r_env differs (the force differs)");
  }
}

// Records one episode of the protocol in closed loop: each update by a Controller with `settings`,
// its u₀ applied for 1 ms to a semi-implicit Euler plant at 0.25 ms pushed by the same springs (so
// plant and prediction agree), with the springs' feedback at each measured state.
inline Recording recordEpisode(const std::string& urdf, int contacts, const ControllerSettings& settings,
                               int updates = 300) {
  Recording e;
  const auto ocp = benchmark_ocp::make(contacts, urdf);
  e.model = std::make_shared<const Model>(ocp->model());
  e.settings = settings;
  PiecewiseTrajectory::Segment hold;
  hold.from = ocp->nodeCosts(0).position->reference();
  e.references = std::make_shared<const PiecewiseTrajectory>(std::vector<PiecewiseTrajectory::Segment>{hold});
  const std::vector<SpringContact> springs(ocp->contacts().active().begin(), ocp->contacts().active().end());

  const Model& model = *e.model;
  const int n = model.nq();
  Controller controller(e.model, settings, e.references);
  Data plant(model);
  std::vector<PointForce> forces;
  Eigen::VectorXd x = benchmark_ocp::initialState();
  for (int i = 0; i < updates; ++i) {
    RecordedUpdate in;
    in.time = 1e-3 * i;
    in.state = x;
    forwardKinematics(model, plant, x.head(n));
    springFeedback(plant, springs, in.feedback);
    const Command& command = controller.update(in.time, in.state, in.feedback);
    if (command.status != ControllerStatus::Ok)
      die("recording, update " + std::to_string(i) + " with " + std::to_string(contacts) + " contacts: status " +
          toString(command.status));
    checkSpringsMatch(controller, springs, in.time);
    in.torque = command.torque;
    e.updates.push_back(std::move(in));
    for (int k = 0; k < 4; ++k) {
      forwardKinematics(model, plant, x.head(n));
      forces.clear();
      for (const SpringContact& c : springs)
        forces.push_back(PointForce{c.link, c.point_in_link, c.force(pointPosition(plant, c.link, c.point_in_link))});
      forwardDynamics(model, plant, x.head(n), x.tail(n), command.torque, forces);
      x.tail(n) += 2.5e-4 * plant.ddq;
      x.head(n) += 2.5e-4 * x.tail(n);
    }
  }
  return e;
}

}  // namespace cfmpc::bench

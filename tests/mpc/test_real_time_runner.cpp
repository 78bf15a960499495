// The latest-value exchange and the real-time runner: values never torn under a concurrent writer and
// reader; the fallback rule; no allocation in the control loop; the closed loop on the simulator in
// real time, idle and with the other core busy. Run under ThreadSanitizer by scripts/test-tsan.sh.
//
// No timing is asserted: the closed-loop tests check invariants (finite torques within the limits,
// counters that add up, solutions used, no fallback once solving), and print the counters.
// On the LWR's obstacle only: the runner adds threads, not arm dynamics, to the Controller, which runs
// on each arm in test_controller*.cpp; its real-time loops are run once, on a machine shared by others.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <thread>
#include <vector>

#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/effort_limits.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/mpc/latest_value.hpp"
#include "cfmpc/mpc/real_time_runner.hpp"
#include "cfmpc/scenario/scenario.hpp"
#include "cfmpc/sim/simulator.hpp"
#ifndef CFMPC_TEST_NO_ALLOCATION_COUNTING
#include "support/count_allocations.hpp"
#endif

namespace cfmpc {
namespace {

using Clock = std::chrono::steady_clock;

// ---------------------------------------------------------------------------------------------
// LatestValue

TEST(LatestValue, ReadsThePrototypeThenTheNewestPublished) {
  LatestValue<Eigen::Vector3d> exchange(Eigen::Vector3d::Constant(-1.0));
  EXPECT_EQ(exchange.read()(0), -1.0);
  for (double v : {1.0, 2.0, 3.0}) {
    exchange.back().setConstant(v);
    exchange.publish();
  }
  EXPECT_EQ(exchange.read()(0), 3.0);  // 1 and 2 were overwritten unseen
  EXPECT_EQ(exchange.read()(0), 3.0);  // nothing new: the same value
  exchange.back().setConstant(4.0);
  exchange.publish();
  EXPECT_EQ(exchange.read()(0), 4.0);
}

// Every value written has all entries equal to a counter: a torn read has entries from two values,
// and a reader that went back in time sees a smaller counter. The writer keeps writing until the
// reader has seen enough different values (or it reaches a last value, which ends the reader too).
// Both yield, so that on a machine busy enough to put them on one core they still alternate (each
// value then costs a context switch: 1000 take milliseconds idle, seconds on a machine loaded ×5).
TEST(LatestValue, NeverTornNorOlderUnderAConcurrentWriterAndReader) {
  using Value = Eigen::Matrix<double, 64, 1>;
  LatestValue<Value> exchange(Value::Zero());
  constexpr double kLast = 1e7;
  constexpr long kWanted = 1000;  // different values the reader must see
  std::atomic<bool> enough{false};
  std::thread writer([&] {
    for (double i = 1; i < kLast && !enough.load(std::memory_order_relaxed); ++i) {
      exchange.back().setConstant(i);
      exchange.publish();
      std::this_thread::yield();
    }
    exchange.back().setConstant(kLast);
    exchange.publish();
  });
  long torn = 0, backwards = 0, distinct = 0;
  double previous = 0.0;
  while (distinct < kWanted && previous < kLast) {
    const Value& v = exchange.read();
    if ((v.array() != v(0)).any()) ++torn;
    if (v(0) < previous) ++backwards;
    if (v(0) != previous) ++distinct;
    else std::this_thread::yield();
    previous = std::max(previous, v(0));
  }
  enough.store(true, std::memory_order_relaxed);
  writer.join();
  EXPECT_EQ(torn, 0);
  EXPECT_EQ(backwards, 0);
  EXPECT_EQ(distinct, kWanted) << "the writer ended first: the exchange did not pass values on while writing";
  std::cout << "reader saw " << distinct << " values, the last " << previous << "\n";
}

// ---------------------------------------------------------------------------------------------
// RealTimeRunner

const std::string kObstacle = CFMPC_SCENARIO_DIR "/obstacle.yaml";

// Scenario 1 shortened as in test_scenario_figures (the line to the target in 4 s), cut at 4.5 s:
// the arm meets the box at ≈ 3 s, so feedback reaches the MPC for over a second.
Scenario shortObstacle() {
  return loadScenario(kObstacle, {"duration=4.5", "reference.segments.1.end=5.0", "reference.segments.2.start=5.0",
                                  "reference.segments.2.end=7.0"});
}

struct Fixture {
  explicit Fixture(const RealTimeRunnerSettings& settings = {})
      : scenario(shortObstacle()),
        model(std::make_shared<const Model>(loadUrdf(scenario.model_path))),
        runner(model, scenario.controller, std::make_shared<PiecewiseTrajectory>(scenario.reference), settings),
        data(*model) {}

  Eigen::VectorXd initialState() const {
    Eigen::VectorXd x(2 * model->nv());
    x << scenario.initial_q, Eigen::VectorXd::Zero(model->nv());
    return x;
  }
  Eigen::VectorXd clampedGravity(const Eigen::VectorXd& q) {
    Eigen::VectorXd torque(model->nv());
    clampToEffortLimits(*model, gravityTorque(*model, data, q), torque);
    return torque;
  }

  // Holds x at t = 0 (ticks 1 ms apart) until the first usable solution; false if none within a
  // minute, a guard against a hang, far above any build's solve time.
  bool waitForSolution(const Eigen::VectorXd& x, Eigen::VectorXd& torque) {
    const auto give_up = Clock::now() + std::chrono::seconds(60);
    while (Clock::now() < give_up) {
      if (runner.control(0.0, x, torque) == ControlStatus::Solution) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  }

  Scenario scenario;
  std::shared_ptr<const Model> model;
  RealTimeRunner runner;
  Data data;
};

TEST(RealTimeRunner, RejectsBadSettings) {
  const Scenario scenario = shortObstacle();
  const auto model = std::make_shared<const Model>(loadUrdf(scenario.model_path));
  const auto references = std::make_shared<PiecewiseTrajectory>(scenario.reference);
  RealTimeRunnerSettings bad;
  bad.maximum_solution_age = 0.0;
  EXPECT_THROW(RealTimeRunner(model, scenario.controller, references, bad), std::invalid_argument);
  bad = {};
  bad.mpc_priority = 100;
  EXPECT_THROW(RealTimeRunner(model, scenario.controller, references, bad), std::invalid_argument);
  EXPECT_THROW(RealTimeRunner(nullptr, scenario.controller, references), std::invalid_argument);
}

TEST(RealTimeRunner, FallsBackToGravityCompensationWithoutASolution) {
  Fixture f;  // not started: no solution can ever arrive
  const Eigen::VectorXd x = f.initialState();
  const int n = f.model->nv();
  Eigen::VectorXd torque = Eigen::VectorXd::Constant(n, 1e3);
  EXPECT_EQ(f.runner.control(0.0, x, torque), ControlStatus::NoSolution);
  EXPECT_TRUE(torque.isApprox(f.clampedGravity(f.scenario.initial_q), 1e-12));

  Eigen::VectorXd bad = x;
  bad(3) = std::numeric_limits<double>::quiet_NaN();
  torque.setConstant(1e3);
  EXPECT_EQ(f.runner.control(0.001, bad, torque), ControlStatus::NonFiniteState);
  EXPECT_TRUE(torque.isApprox(f.clampedGravity(f.scenario.initial_q), 1e-12)) << "g at the last finite q";

  Eigen::VectorXd short_torque(n - 1);
  EXPECT_EQ(f.runner.control(0.002, x, short_torque), ControlStatus::InvalidSize);

  const RealTimeStatistics s = f.runner.statistics();
  EXPECT_EQ(s.control_ticks, 3);
  EXPECT_EQ(s.control_status[static_cast<int>(ControlStatus::NoSolution)], 1);
  EXPECT_EQ(s.control_status[static_cast<int>(ControlStatus::NonFiniteState)], 1);
  EXPECT_EQ(s.control_status[static_cast<int>(ControlStatus::InvalidSize)], 1);
  EXPECT_EQ(s.mpc_updates, 0);
}

TEST(RealTimeRunner, AppliesTheSolutionPolicyAndDropsItWhenStale) {
  Fixture f;
  const int n = f.model->nv();
  const Eigen::VectorXd x = f.initialState();
  Eigen::VectorXd torque(n);
  f.runner.start();
  ASSERT_TRUE(f.waitForSolution(x, torque));
  f.runner.stop();  // the solution below is then the last one

  // u₀ + K₀ (x − x₀), clamped, at a state off the solution's x₀.
  const RealTimeSolution& solution = f.runner.lastSolution();
  Eigen::VectorXd moved = x;
  moved.tail(n).setConstant(0.05);
  ASSERT_EQ(f.runner.control(solution.time + 0.001, moved, torque), ControlStatus::Solution);
  Eigen::VectorXd expected(f.model->nv());
  clampToEffortLimits(*f.model, solution.torque + solution.feedback_gain * (moved - solution.state), expected);
  EXPECT_TRUE(torque.isApprox(expected, 1e-12));
  EXPECT_GT(solution.feedback_gain.norm(), 0.0) << "K₀ must take part";

  const double too_old = solution.time + f.runner.settings().maximum_solution_age + 0.001;
  EXPECT_EQ(f.runner.control(too_old, moved, torque), ControlStatus::StaleSolution);
  EXPECT_TRUE(torque.isApprox(f.clampedGravity(moved.head(n)), 1e-12));
  EXPECT_EQ(f.runner.control(solution.time - 0.001, moved, torque), ControlStatus::StaleSolution)
      << "a solution from the future (a clock reset) is not used";
}

TEST(RealTimeRunner, ControlAndFeedbackDoNotAllocateWhileTheMpcRuns) {
#ifdef CFMPC_TEST_NO_ALLOCATION_COUNTING
  GTEST_SKIP() << "allocations cannot be counted in this build (see tests/CMakeLists.txt)";
#else
  Fixture f;
  const int n = f.model->nv();
  Eigen::VectorXd x = f.initialState(), torque(n);
  std::vector<ContactFeedback> feedback(2);
  feedback[0].link = 3;
  feedback[1].link = 7;
  f.runner.start();
  ASSERT_TRUE(f.waitForSolution(x, torque));
  const std::int64_t updates_before = f.runner.statistics().mpc_updates;
  long allocations = 0;
  {
    // Counts the whole process: the MPC thread's updates during these ticks are counted too.
    test::CountAllocations count;
    auto next = Clock::now();
    for (int i = 1; i <= 500; ++i) {
      x(n + 1) = 1e-3 * (i % 7);  // a new state every tick, so that the MPC keeps solving
      f.runner.setFeedback(Span<ContactFeedback>(feedback.data(), static_cast<size_t>(i % 3)));
      f.runner.control(1e-3 * i, x, torque);
      next += std::chrono::milliseconds(1);
      std::this_thread::sleep_until(next);
    }
    allocations = count.count();
  }
  f.runner.stop();
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(f.runner.statistics().mpc_updates, updates_before) << "the MPC must have run during the count";
#endif
}

// The closed loop: this thread is the 1 kHz control loop and drives the simulator (its clock is the
// simulated one, paced by sleep_until to real time); a second thread plays the contact estimator,
// forwarding the simulator's latest feedback at its own rate; the runner's thread solves.
struct ClosedLoop {
  RealTimeStatistics statistics;
  long ticks = 0, non_finite_torques = 0, torques_beyond_limits = 0, fallbacks_after_first_solution = 0;
  bool plant_failed = false;
  double max_body_force = 0.0;  // [N]
};

ClosedLoop runClosedLoop(const RealTimeRunnerSettings& settings) {
  Fixture f(settings);
  const Model& model = *f.model;
  const int n = model.nv();
  std::vector<HumanHand> hands;
  for (const ScenarioHand& h : f.scenario.hands) hands.emplace_back(model, h.link, h.radius, h.material, h.path, h.interpolation);
  SimulatorSettings simulator_settings;
  simulator_settings.plant = f.scenario.plant;
  Simulator simulator(model, Environment(f.scenario.obstacles), hands, simulator_settings);
  simulator.reset(f.scenario.initial_q, f.scenario.initial_v);

  struct Sensed {
    std::vector<ContactFeedback> entries;
    std::size_t count = 0;
  };
  LatestValue<Sensed> sensed(Sensed{std::vector<ContactFeedback>(static_cast<size_t>(f.runner.feedbackCapacity())), 0});
  std::atomic<bool> done{false};
  std::thread estimator([&] {
    while (!done.load(std::memory_order_relaxed)) {
      const Sensed& s = sensed.read();
      f.runner.setFeedback(Span<ContactFeedback>(s.entries.data(), s.count));
      std::this_thread::sleep_for(std::chrono::microseconds(450));  // MCP-EP's 2.2 kHz (§II-B)
    }
  });

  ClosedLoop out;
  const double period = f.scenario.plant.control_period;
  const long ticks = std::lround(f.scenario.duration / period);
  Eigen::VectorXd x(2 * n), torque(n);
  const PlantStep* step = &simulator.last();
  bool solving = false;
  f.runner.start();
  auto next = Clock::now();
  for (long i = 0; i < ticks; ++i) {
    x << step->q, step->v;
    const ControlStatus status = f.runner.control(static_cast<double>(i) * period, x, torque);
    if (status == ControlStatus::Solution) solving = true;
    else if (solving) ++out.fallbacks_after_first_solution;
    if (!torque.allFinite()) ++out.non_finite_torques;
    if ((torque.array().abs() > model.effortLimit().array()).any()) ++out.torques_beyond_limits;

    step = &simulator.step(torque);
    ++out.ticks;
    if (step->status != PlantStatus::Ok) {
      out.plant_failed = true;
      break;
    }
    for (const TrueContact& c : step->contacts)
      if (std::find(f.scenario.body_links.begin(), f.scenario.body_links.end(), c.link) != f.scenario.body_links.end())
        out.max_body_force = std::max(out.max_body_force, c.force.norm());
    Sensed& s = sensed.back();
    s.count = std::min(step->feedback.size(), s.entries.size());
    std::copy(step->feedback.begin(), step->feedback.begin() + s.count, s.entries.begin());
    sensed.publish();

    // Real time on this clock; a loop that fell behind by more than a period restarts its schedule
    // from now instead of running the missed ticks back to back.
    next += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period));
    const auto now = Clock::now();
    if (now > next + std::chrono::milliseconds(1)) next = now;
    std::this_thread::sleep_until(next);
  }
  f.runner.stop();
  done.store(true, std::memory_order_relaxed);
  estimator.join();
  out.statistics = f.runner.statistics();
  std::cout << toText(out.statistics) << "  max body contact force " << out.max_body_force << " N, fallbacks after the first solution "
            << out.fallbacks_after_first_solution << "\n";
  return out;
}

void expectInvariants(const ClosedLoop& r) {
  const RealTimeStatistics& s = r.statistics;
  EXPECT_FALSE(r.plant_failed);
  EXPECT_EQ(r.non_finite_torques, 0);
  EXPECT_EQ(r.torques_beyond_limits, 0);
  EXPECT_EQ(s.control_ticks, r.ticks);
  std::int64_t by_status = 0;
  for (std::int64_t c : s.control_status) by_status += c;
  EXPECT_EQ(by_status, s.control_ticks);
  std::int64_t by_age = 0;
  for (std::int64_t c : s.age_histogram) by_age += c;
  EXPECT_EQ(by_age, s.solutionsUsed());
  EXPECT_GT(s.solutionsUsed(), 0);
  EXPECT_GT(s.mpc_updates, 0);
  std::int64_t updates_by_status = 0;
  for (std::int64_t c : s.update_status) updates_by_status += c;
  EXPECT_EQ(updates_by_status, s.mpc_updates);
  EXPECT_EQ(s.update_status[static_cast<int>(ControllerStatus::SolverFailed)], 0);
  EXPECT_EQ(s.update_status[static_cast<int>(ControllerStatus::NonFiniteState)], 0);
  EXPECT_LE(s.mpc_updates, s.control_ticks + s.feedback_sets) << "an update needs a new state or new feedback";
  EXPECT_GT(s.feedback_sets, 0);
  EXPECT_EQ(s.feedback_truncated, 0);
  EXPECT_GE(s.max_age_periods, 0.0);
}

// The test asks of the runner, not of the machine: with ages allowed up to 100 periods, a machine
// loaded five times over (ages of 26 periods were seen at a load average of 10 on 2 cores) still
// keeps every tick on a solution once there is one, while an MPC thread that stopped publishing
// would fail it within 0.1 s. ThreadSanitizer slows the solve some 80 times (6 ms instead of 70 µs).
// The default of 10 periods is what examples/03 measures.
RealTimeRunnerSettings testSettings() {
  RealTimeRunnerSettings s;
#ifdef CFMPC_SANITIZED
  s.maximum_solution_age = 0.250;
#else
  s.maximum_solution_age = 0.100;
#endif
  return s;
}

TEST(RealTimeRunner, ClosesTheLoopOnTheSimulatorInRealTime) {
  const ClosedLoop r = runClosedLoop(testSettings());
  expectInvariants(r);
  EXPECT_EQ(r.fallbacks_after_first_solution, 0);
  EXPECT_GT(r.statistics.updates_with_contacts, 0) << "the feedback of the box must reach the OCP";
}

TEST(RealTimeRunner, ClosesTheLoopWithTheOtherCoreBusy) {
  std::atomic<bool> stop{false};
  std::atomic<long> spins{0};
  std::thread busy([&] {
    long local = 0;
    while (!stop.load(std::memory_order_relaxed)) ++local;
    spins.store(local, std::memory_order_relaxed);
  });
  const ClosedLoop r = runClosedLoop(testSettings());
  stop.store(true, std::memory_order_relaxed);
  busy.join();
  expectInvariants(r);
  EXPECT_GT(spins.load(), 0);
}

}  // namespace
}  // namespace cfmpc

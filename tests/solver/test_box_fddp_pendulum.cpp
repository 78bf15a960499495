// Box-FDDP on a nonlinear toy: a damped pendulum (explicit Euler, written in the test) swinging up
// under a torque limit it cannot lift against (2.5 N·m < m g l = 9.81 N·m), so it must pump.

#include <gtest/gtest.h>

#include "cfmpc/solver/box_fddp.hpp"
#include "solver_test_problems.hpp"

namespace {

using cfmpc::BoxFddp;
using cfmpc::BoxFddpSettings;
using cfmpc::SolverStatus;
using cfmpc_test::Pendulum;
using cfmpc_test::pendulumProblem;

constexpr int kHorizon = 80;          // 4 s at Δt = 0.05 s
constexpr double kTorqueLimit = 2.5;  // N·m

BoxFddpSettings swingUpSettings() {
  BoxFddpSettings s;
  s.stopping_tolerance = 1e-9;  // cost O(10): nine digits of the optimal value, far above rounding
  s.max_iterations = 300;
  return s;
}

// One iteration per call, continuing from the iterate: the cost sequence of a single solve. From a
// rollout the iterate stays feasible (gaps exactly 0) and every accepted step passes the Armijo
// test, so the cost must decrease strictly until convergence; "monotone" is asserted to rounding
// (1e-12 relative), every control stays inside the box, and the swing-up must end near the top.
TEST(SolverBoxFddpPendulum, CostDecreasesMonotonicallyAndControlsStayInTheBox) {
  auto pendulum = pendulumProblem(kHorizon, kTorqueLimit, Eigen::Vector2d(0.0, 0.0));
  cfmpc::ShootingProblem& problem = *pendulum.problem;
  BoxFddpSettings settings = swingUpSettings();
  settings.max_iterations = 1;
  BoxFddp solver(problem, settings);
  std::vector<Eigen::VectorXd> xs = problem.initialStates(), us = problem.zeroControls();
  double previous = problem.rollout(us, xs);
  auto result = solver.solve(xs, us);
  int iterations = 0, saturated = 0;
  while (result.status != SolverStatus::Converged && iterations < 300) {
    ASSERT_EQ(result.status, SolverStatus::MaxIterations);
    ASSERT_TRUE(result.feasible);
    EXPECT_LE(result.cost, previous + 1e-12 * (1.0 + std::abs(previous))) << "iteration " << iterations;
    for (const auto& u : solver.us()) {
      ASSERT_LE(std::abs(u(0)), kTorqueLimit) << "iteration " << iterations;
      saturated += std::abs(u(0)) == kTorqueLimit;
    }
    previous = result.cost;
    ++iterations;
    result = solver.solve();
  }
  ASSERT_EQ(result.status, SolverStatus::Converged);
  EXPECT_GT(iterations, 5);    // a real nonlinear solve, not a one-step QP
  EXPECT_GT(saturated, 100);   // and the box binds
  EXPECT_LT(std::abs(solver.xs().back()(0) - M_PI), 0.05);
}

// MPC use: after one control period the problem starts at the predicted x_1 (plus 1 mrad). The
// shifted previous solution must converge, in fewer iterations than a cold start on the same
// problem, to a solution at least as good.
TEST(SolverBoxFddpPendulum, WarmStartConvergesInFewerIterationsThanColdStart) {
  auto pendulum = pendulumProblem(kHorizon, kTorqueLimit, Eigen::Vector2d(0.0, 0.0));
  cfmpc::ShootingProblem& problem = *pendulum.problem;
  BoxFddp solver(problem, swingUpSettings());
  std::vector<Eigen::VectorXd> xs = problem.initialStates(), us = problem.zeroControls();
  problem.rollout(us, xs);
  const auto first = solver.solve(xs, us);
  ASSERT_EQ(first.status, SolverStatus::Converged);

  Eigen::VectorXd next_state = solver.xs()[1];
  next_state(0) += 1e-3;
  problem.setInitialState(next_state);
  solver.shiftSolution();
  const auto warm = solver.solve();

  BoxFddp cold_solver(problem, swingUpSettings());
  xs = problem.initialStates();
  us = problem.zeroControls();
  problem.rollout(us, xs);
  const auto cold = cold_solver.solve(xs, us);

  ASSERT_EQ(warm.status, SolverStatus::Converged);
  ASSERT_EQ(cold.status, SolverStatus::Converged);
  std::cout << "[pendulum swing-up] iterations: cold " << cold.iterations << ", warm " << warm.iterations << "\n";
  EXPECT_LT(warm.iterations, cold.iterations);
  EXPECT_LE(warm.cost, cold.cost + 1e-6 * cold.cost);
  for (const auto& u : solver.us()) EXPECT_LE(std::abs(u(0)), kTorqueLimit);
}

// (d) for a nonlinear model: states unrelated to the controls (a straight line in θ, zero
// torques) close their gaps and reach the solution of the feasible start. Agreement to 1e-6: both
// stop at a stopping criterion of 1e-12, i.e. within ~√(1e-12 / λ_min) ≈ 1e-6 of the optimum.
TEST(SolverBoxFddpPendulum, InfeasibleStartReachesTheFeasibleStartSolution) {
  Pendulum::Parameters parameters;
  parameters.target_angle = 0.0;
  auto pendulum = pendulumProblem(40, 1.0, Eigen::Vector2d(1.0, 0.0), parameters);
  cfmpc::ShootingProblem& problem = *pendulum.problem;
  BoxFddpSettings settings = swingUpSettings();
  settings.stopping_tolerance = 1e-12;
  BoxFddp feasible_solver(problem, settings), solver(problem, settings);
  std::vector<Eigen::VectorXd> xs = problem.initialStates(), us = problem.zeroControls();
  problem.rollout(us, xs);
  ASSERT_EQ(feasible_solver.solve(xs, us).status, SolverStatus::Converged);
  for (int t = 0; t <= 40; ++t) xs[t] = Eigen::Vector2d(1.0 - t / 40.0, -1.0 / (40 * 0.05));
  const auto& result = solver.solve(xs, us);
  ASSERT_EQ(result.status, SolverStatus::Converged);
  EXPECT_LE(result.feasibility_gap_norm, 1e-9);
  EXPECT_LE(cfmpc_test::maxDifference(solver.xs(), feasible_solver.xs()), 1e-6);
  EXPECT_LE(cfmpc_test::maxDifference(solver.us(), feasible_solver.us()), 1e-6);
}

// A budget shorter than one iteration: the first iteration runs (there is nothing to return
// otherwise), the second is not started.
TEST(SolverBoxFddpPendulum, TimeBudgetStopsBeforeAnIterationThatWouldNotFit) {
  auto pendulum = pendulumProblem(kHorizon, kTorqueLimit, Eigen::Vector2d(0.0, 0.0));
  BoxFddpSettings settings = swingUpSettings();
  settings.time_budget = 1e-7;
  BoxFddp solver(*pendulum.problem, settings);
  const auto& result = solver.solve();
  EXPECT_EQ(result.status, SolverStatus::TimeBudget);
  EXPECT_EQ(result.iterations, 1);
  EXPECT_TRUE(std::isfinite(result.cost));
  EXPECT_GT(result.timings.total, 0.0);
  EXPECT_GE(result.timings.total,
            result.timings.calc_diff + result.timings.backward_pass + result.timings.forward_pass - 1e-9);
}

}  // namespace

// Measurements of the three departures from Crocoddyl's SolverBoxFDDP (see box_fddp.hpp). Each
// runs the same work with our choice and with the reference behaviour, prints both and asserts
// that ours is not worse; the printed figures are the ones reported in the solver's notes.
//  (a) box-QP on every iteration  vs  clamping the unconstrained step while gaps are open;
//  (b) regularization kept across solves  vs  reset at every solve;
//  (c) feasibility measured from the gaps  vs  declared by the caller.

#include <gtest/gtest.h>

#include <iostream>

#include "cfmpc/solver/box_fddp.hpp"
#include "cfmpc/solver/warm_start.hpp"
#include "solver_test_problems.hpp"

namespace {

using cfmpc::BoxFddp;
using cfmpc::BoxFddpSettings;
using cfmpc::SolverStatus;
using cfmpc_test::Pendulum;
using cfmpc_test::pendulumProblem;

struct MpcTally {
  int iterations = 0, backward_pass_failures = 0, converged = 0;
  double closed_loop_cost = 0.0;
};

// 100 receding-horizon updates on a pendulum plant equal to the model, with 1e-2 rad of seeded
// noise on the measured angle: apply u_0, measure, set x̃, shift, re-solve.
MpcTally runMpc(cfmpc_test::PendulumProblem& pendulum, BoxFddpSettings settings, int iterations_per_update) {
  cfmpc::ShootingProblem& problem = *pendulum.problem;
  settings.max_iterations = 200;
  BoxFddp solver(problem, settings);
  std::vector<Eigen::VectorXd> xs = problem.initialStates(), us = problem.zeroControls();
  problem.rollout(us, xs);
  solver.solve(xs, us);
  settings.max_iterations = iterations_per_update;
  solver.setSettings(settings);
  Eigen::VectorXd x = problem.initialState();
  auto plant = pendulum.running[0]->createData();
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1e-2);
  MpcTally tally;
  for (int update = 0; update < 100; ++update) {
    pendulum.running[0]->calc(*plant, x, solver.us()[0]);
    tally.closed_loop_cost += plant->cost;
    x = plant->xnext;
    x(0) += noise(rng);
    problem.setInitialState(x);
    solver.shiftSolution();
    const auto& result = solver.solve();
    tally.iterations += result.iterations;
    tally.backward_pass_failures += result.backward_pass_failures;
    tally.converged += result.status == SolverStatus::Converged;
  }
  return tally;
}

// (a) on box-constrained LQRs warm-started as in MPC — the previous solution with x̃ moved by 0.2,
// so the guess has a gap at node 0. Clamping an unconstrained Newton step ignores the box in the
// gains and in the other controls' steps; the box-QP does not.
TEST(SolverBoxFddpWeakness, BoxQpWhileInfeasibleLqrWarmStarts) {
  int iterations[2] = {0, 0}, converged[2] = {0, 0};
  for (unsigned seed = 0; seed < 20; ++seed) {
    auto p = cfmpc_test::randomLqr(4, 2, 10, 700 + seed, -0.3, 0.3);
    auto problem = p.shootingProblem();
    BoxFddpSettings settings;
    settings.stopping_tolerance = 1e-10;
    BoxFddp previous(*problem, settings);
    std::vector<Eigen::VectorXd> xs = problem->initialStates(), us = problem->zeroControls();
    problem->rollout(us, xs);
    ASSERT_EQ(previous.solve(xs, us).status, SolverStatus::Converged);
    problem->setInitialState(p.x0 + Eigen::VectorXd::Constant(4, 0.2));
    for (const bool box_qp_while_infeasible : {true, false}) {
      settings.box_qp_while_infeasible = box_qp_while_infeasible;
      BoxFddp solver(*problem, settings);
      const auto& result = solver.solve(previous.xs(), previous.us());
      iterations[box_qp_while_infeasible ? 0 : 1] += result.iterations;
      converged[box_qp_while_infeasible ? 0 : 1] += result.status == SolverStatus::Converged;
    }
  }
  std::cout << "[weakness a] box-LQR warm starts, 20 seeds: iterations to converge " << iterations[0]
            << " (box-QP always) vs " << iterations[1] << " (clamp while infeasible)\n";
  EXPECT_EQ(converged[0], 20);
  EXPECT_LT(iterations[0], iterations[1]);
}

// (a) in closed loop: every MPC update starts infeasible (the measured x̃ differs from xs_0), so a
// solver that clamps while infeasible never uses the box-QP in the one-iteration variant.
TEST(SolverBoxFddpWeakness, BoxQpWhileInfeasiblePendulumMpc) {
  MpcTally ours[2], reference[2];
  for (int variant = 0; variant < 2; ++variant) {
    const int iterations_per_update = variant == 0 ? 1 : 200;
    for (const bool box_qp_while_infeasible : {true, false}) {
      auto pendulum = pendulumProblem(60, 2.0, Eigen::Vector2d(0.1, 0.0));
      BoxFddpSettings settings;
      settings.stopping_tolerance = 1e-9;
      settings.box_qp_while_infeasible = box_qp_while_infeasible;
      (box_qp_while_infeasible ? ours : reference)[variant] = runMpc(pendulum, settings, iterations_per_update);
    }
  }
  std::cout << "[weakness a] pendulum MPC, 100 updates: one iteration per update, closed-loop cost "
            << ours[0].closed_loop_cost << " (box-QP always) vs " << reference[0].closed_loop_cost
            << " (clamp while infeasible); run to convergence, iterations " << ours[1].iterations << " vs "
            << reference[1].iterations << "\n";
  EXPECT_LE(ours[0].closed_loop_cost, reference[0].closed_loop_cost);
  EXPECT_EQ(ours[1].converged, 100);
  EXPECT_LT(ours[1].iterations, reference[1].iterations);
}

// (b) on the non-convex cosine cost, whose Hessian is indefinite away from the top: Q_uu + μI needs
// μ ≫ 1e-9 there, found again by failed backward passes after every reset.
TEST(SolverBoxFddpWeakness, WarmRegularizationSavesFailedBackwardPasses) {
  Pendulum::Parameters parameters;
  parameters.cosine_cost = true;
  MpcTally warm[2], reset[2];
  for (int variant = 0; variant < 2; ++variant) {
    const int iterations_per_update = variant == 0 ? 1 : 200;
    for (const bool reset_regularization : {false, true}) {
      auto pendulum = pendulumProblem(40, 2.5, Eigen::Vector2d(0.1, 0.0), parameters);
      BoxFddpSettings settings;
      settings.stopping_tolerance = 1e-9;
      settings.reset_regularization = reset_regularization;
      (reset_regularization ? reset : warm)[variant] = runMpc(pendulum, settings, iterations_per_update);
    }
  }
  std::cout << "[weakness b] cosine-cost pendulum MPC, 100 updates: failed backward passes, one iteration per update "
            << warm[0].backward_pass_failures << " (warm) vs " << reset[0].backward_pass_failures
            << " (reset); run to convergence " << warm[1].backward_pass_failures << " vs "
            << reset[1].backward_pass_failures << " (iterations " << warm[1].iterations << " vs "
            << reset[1].iterations << ")\n";
  EXPECT_LT(warm[0].backward_pass_failures, reset[0].backward_pass_failures);
  EXPECT_LT(warm[1].backward_pass_failures, reset[1].backward_pass_failures);
  EXPECT_LE(warm[1].iterations, reset[1].iterations);
  EXPECT_EQ(warm[1].converged, 100);
}

// (c) The solver decides feasibility from the measured gaps. With the clamp-while-infeasible
// ablation switched on, a rollout guess must still get the box-QP from the first iteration (the
// same iterate as the default solver, bit for bit) while a guess with open gaps must not.
TEST(SolverBoxFddpWeakness, FeasibilityIsMeasuredNotDeclared) {
  auto p = cfmpc_test::randomLqr(4, 2, 10, 800, -0.3, 0.3);
  auto problem = p.shootingProblem();
  BoxFddpSettings settings;
  settings.max_iterations = 1;
  BoxFddpSettings clamp_settings = settings;
  clamp_settings.box_qp_while_infeasible = false;
  std::vector<Eigen::VectorXd> xs = problem->initialStates(), us = problem->zeroControls();
  problem->rollout(us, xs);
  BoxFddp ours(*problem, settings), clamp(*problem, clamp_settings);
  ours.solve(xs, us);
  clamp.solve(xs, us);
  EXPECT_EQ(cfmpc_test::maxDifference(ours.us(), clamp.us()), 0.0);

  xs[3](0) += 0.5;  // one gap open
  BoxFddp ours_open(*problem, settings), clamp_open(*problem, clamp_settings);
  const auto& open = ours_open.solve(xs, us);
  clamp_open.solve(xs, us);
  EXPECT_GT(cfmpc_test::maxDifference(ours_open.us(), clamp_open.us()), 1e-6);
  EXPECT_EQ(open.step_length, 1.0);
  EXPECT_TRUE(open.feasible);  // the full step closed the gap, and the solver measured it
}

// (c) What declaring a guess feasible costs: Crocoddyl then replaces xs by a rollout of us from x̃.
// On an unstable system (the pendulum balanced at the top, 2–4 s horizon) the rollout of the
// shifted solution from a perturbed x̃ falls over; keeping the states (multiple shooting) does not.
TEST(SolverBoxFddpWeakness, KeepingInfeasibleStatesBeatsRollingOutOnAnUnstableSystem) {
  for (const int horizon : {40, 80}) {
    Pendulum::Parameters parameters;
    parameters.damping = 0.0;
    auto pendulum = pendulumProblem(horizon, 3.0, Eigen::Vector2d(M_PI - 0.05, 0.0), parameters);
    cfmpc::ShootingProblem& problem = *pendulum.problem;
    BoxFddpSettings settings;
    settings.stopping_tolerance = 1e-9;
    settings.max_iterations = 200;
    BoxFddp previous(problem, settings);
    ASSERT_EQ(previous.solve().status, SolverStatus::Converged);
    std::vector<Eigen::VectorXd> xs = previous.xs(), us = previous.us();
    cfmpc::shiftHorizon(xs, us);
    Eigen::VectorXd measured = xs[0];
    measured(0) += 0.1;
    problem.setInitialState(measured);

    BoxFddp keep(problem, settings), rolled(problem, settings);
    const auto kept = keep.solve(xs, us);
    std::vector<Eigen::VectorXd> rollout_xs = xs;
    problem.rollout(us, rollout_xs);
    const auto rolled_out = rolled.solve(rollout_xs, us);
    std::cout << "[weakness c] inverted pendulum, T = " << horizon << ", x̃ off by 0.1 rad: iterations "
              << kept.iterations << " keeping xs vs " << rolled_out.iterations << " from the rollout (cost "
              << kept.cost << " vs " << rolled_out.cost << ", " << cfmpc::toString(rolled_out.status) << ")\n";
    ASSERT_EQ(kept.status, SolverStatus::Converged);
    EXPECT_LT(kept.iterations, rolled_out.iterations);
    EXPECT_LE(kept.cost, rolled_out.cost + 1e-9);
  }
}

}  // namespace

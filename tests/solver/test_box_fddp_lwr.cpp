// Box-FDDP on the LWR: the benchmark OCP (T = 5, Δt = 25 ms, tests/support/benchmark_ocp.hpp) with 0, 1
// and 2 spring contacts. From a feasible cold start (the rollout of gravity compensation) the cost
// falls at every iteration, every control stays inside the torque box, and the stopping tolerance is
// reached; a warm start from that solution, after the state moved as in one MPC step, needs fewer
// iterations.

#include <gtest/gtest.h>

#include "cfmpc/dynamics/forward_dynamics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/solver/box_fddp.hpp"
#include "support/benchmark_ocp.hpp"

namespace cfmpc {
namespace {

class SolverLwr : public ::testing::TestWithParam<int> {};

TEST_P(SolverLwr, ColdStartDescendsWithinTheBoxAndConverges) {
  auto ocp = benchmark_ocp::make(GetParam(), CFMPC_MODEL_DIR "/lwr4plus.urdf");
  ShootingProblem& problem = ocp->problem();
  const Model& model = ocp->model();
  Data data(model);
  std::vector<Eigen::VectorXd> us(static_cast<size_t>(problem.horizon()),
                                  gravityTorque(model, data, problem.initialState().head(model.nq())));
  std::vector<Eigen::VectorXd> xs = problem.initialStates();
  problem.rollout(us, xs);

  BoxFddpSettings settings;
  settings.max_iterations = 1;
  BoxFddp solver(problem, settings);
  double cost = problem.calc(xs, us);
  const BoxFddpResult* result = &solver.solve(xs, us);
  int iterations = result->iterations;
  for (int i = 0; i < 100 && result->status != SolverStatus::Converged; ++i) {
    ASSERT_EQ(result->status, SolverStatus::MaxIterations) << toString(result->status);
    // Feasible iterates: every accepted step lowers the cost (Armijo on the expected improvement).
    EXPECT_LE(result->cost, cost + 1e-12 * std::abs(cost)) << "iteration " << iterations;
    cost = result->cost;
    for (const Eigen::VectorXd& u : solver.us())
      EXPECT_TRUE((u.array().abs() <= model.effortLimit().array()).all()) << u.transpose();
    result = &solver.solve();
    iterations += result->iterations;
  }
  EXPECT_EQ(result->status, SolverStatus::Converged);
  EXPECT_LE(result->stopping_criterion, settings.stopping_tolerance);
  EXPECT_TRUE(result->feasible);

  // Warm start: the state after 1 ms under u₀, the last solution as the guess.
  const int n = model.nq();
  Eigen::VectorXd x1 = problem.initialState();
  ASSERT_TRUE(forwardDynamics(model, data, x1.head(n), x1.tail(n), solver.us()[0]));
  x1.tail(n) += 1e-3 * data.ddq;
  x1.head(n) += 1e-3 * x1.tail(n);
  std::vector<Eigen::VectorXd> xs_warm = solver.xs(), us_warm = solver.us();
  xs_warm[0] = x1;
  problem.setInitialState(x1);
  settings.max_iterations = 100;
  solver.setSettings(settings);
  const BoxFddpResult& warm = solver.solve(xs_warm, us_warm);
  EXPECT_EQ(warm.status, SolverStatus::Converged);
  EXPECT_LT(warm.iterations, iterations);
  RecordProperty("cold_iterations", iterations);
  RecordProperty("warm_iterations", warm.iterations);
}

INSTANTIATE_TEST_SUITE_P(Contacts, SolverLwr, ::testing::Values(0, 1, 2),
                         [](const ::testing::TestParamInfo<int>& info) { return std::to_string(info.param) + "_contacts"; });

}  // namespace
}  // namespace cfmpc

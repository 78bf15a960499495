// Box-FDDP on linear-quadratic problems, whose answers are known independently: a Riccati
// recursion, a dense KKT solve, and — with a box on the controls — brute-force enumeration of the
// active sets of the condensed QP.

#include <gtest/gtest.h>

#include "cfmpc/solver/box_fddp.hpp"
#include "solver_test_problems.hpp"

namespace {

using cfmpc::BoxFddp;
using cfmpc::BoxFddpSettings;
using cfmpc::SolverStatus;
using cfmpc_test::maxDifference;
using cfmpc_test::randomLqr;
using cfmpc_test::randomVector;

// μ = 1e-9 (the default floor) shifts the Newton step by ~μ/λ_min(Q_uu) ≈ 1e-8 relative; the exact
// comparisons below need the plain Newton step, so they lower the floor to 1e-15 (below rounding).
BoxFddpSettings exactSettings() {
  BoxFddpSettings s;
  s.regularization_initial = 1e-15;
  s.regularization_min = 1e-15;
  s.stopping_tolerance = 1e-12;
  return s;
}

// 1 + the largest magnitude in a trajectory: the scale of its rounding errors.
double scaleOf(const std::vector<Eigen::VectorXd>& trajectory) {
  double largest = 0.0;
  for (const auto& v : trajectory) largest = std::max(largest, v.cwiseAbs().maxCoeff());
  return 1.0 + largest;
}

struct Size {
  int nx, nu, T;
};

// One iteration reaches the optimum, from a rollout and from arbitrary states (the full step closes
// every gap of a linear model exactly). Tolerance 1e-9 relative to the trajectory's magnitude:
// the three computations (FDDP in deviations, Riccati in absolute coordinates, one KKT LU) are
// backward stable on these well-conditioned problems (Hessians ≥ 0.1 I), so they agree to
// ~1e-13; an error in a gap term or a sign shows at O(1).
TEST(SolverBoxFddpLqr, OneIterationMatchesRiccatiAndDenseKkt) {
  for (const Size size : {Size{14, 7, 5}, Size{4, 2, 20}, Size{3, 1, 1}, Size{6, 6, 8}}) {
    for (unsigned seed = 0; seed < 4; ++seed) {
      for (const bool feasible_start : {true, false}) {
        const auto p = randomLqr(size.nx, size.nu, size.T, 100 + seed);
        auto problem = p.shootingProblem();
        BoxFddp solver(*problem, exactSettings());
        std::mt19937 rng(seed);
        std::vector<Eigen::VectorXd> us = problem->zeroControls(), xs = problem->initialStates();
        for (auto& u : us) u = randomVector(rng, size.nu);
        if (feasible_start)
          problem->rollout(us, xs);
        else
          for (auto& x : xs) x = randomVector(rng, size.nx, 3.0);
        const auto& result = solver.solve(xs, us);
        const auto riccati = cfmpc_test::riccati(p);
        const auto kkt = cfmpc_test::denseKkt(p);
        const std::string where = "nx " + std::to_string(size.nx) + " nu " + std::to_string(size.nu) + " T " +
                                  std::to_string(size.T) + " seed " + std::to_string(seed) +
                                  (feasible_start ? " feasible" : " infeasible");
        ASSERT_EQ(result.status, SolverStatus::Converged) << where;
        EXPECT_EQ(result.iterations, 1) << where;
        EXPECT_EQ(result.step_length, 1.0) << where;
        EXPECT_TRUE(result.feasible) << where;
        EXPECT_LE(result.feasibility_gap_norm, 1e-12 * scaleOf(riccati.xs)) << where;
        const double tolerance = 1e-9 * std::max(scaleOf(riccati.xs), scaleOf(riccati.us));
        EXPECT_LE(maxDifference(solver.xs(), riccati.xs), tolerance) << where;
        EXPECT_LE(maxDifference(solver.us(), riccati.us), tolerance) << where;
        EXPECT_LE(maxDifference(solver.xs(), kkt.xs), tolerance) << where;
        EXPECT_LE(maxDifference(solver.us(), kkt.us), tolerance) << where;
        EXPECT_LE(maxDifference(riccati.xs, kkt.xs), tolerance) << where;  // the references agree
        for (int t = 0; t < size.T; ++t)
          EXPECT_LE((solver.feedbackGains()[t] - riccati.K[t]).cwiseAbs().maxCoeff(),
                    1e-9 * (1.0 + riccati.K[t].cwiseAbs().maxCoeff()))
              << where << " node " << t;
      }
    }
  }
}

// The model ΔJ(α) of the cost change, gap terms included, is exact for linear dynamics with a
// quadratic cost: the accepted full step's predicted and actual improvements agree to rounding
// (relative 1e-9 of the cost scale).
TEST(SolverBoxFddpLqr, ExpectedImprovementIsExactFromInfeasibleStart) {
  for (unsigned seed = 0; seed < 8; ++seed) {
    const auto p = randomLqr(5, 3, 6, 200 + seed);
    auto problem = p.shootingProblem();
    BoxFddpSettings settings = exactSettings();
    settings.max_iterations = 1;
    BoxFddp solver(*problem, settings);
    std::mt19937 rng(seed);
    std::vector<Eigen::VectorXd> xs = problem->initialStates(), us = problem->zeroControls();
    for (auto& x : xs) x = randomVector(rng, 5, 2.0);
    const double initial_cost = problem->calc(xs, us);
    const auto& result = solver.solve(xs, us);
    ASSERT_EQ(result.step_length, 1.0);
    EXPECT_NEAR(result.actual_improvement, initial_cost - result.cost, 1e-9 * (1.0 + std::abs(initial_cost)));
    EXPECT_NEAR(result.expected_improvement, result.actual_improvement, 1e-9 * (1.0 + std::abs(initial_cost)))
        << "seed " << seed;
  }
}

// From xs = 0 the LQ full step lands on the optimum x*; with NaN beyond 0.75 max|x*| the full step
// fails, α = ½ (which lands on ½x*) does not. So: the NaN trial is rejected without trace, the
// accepted half step contracts every gap to exactly ½ f_t, and the model at α = ½ — where the
// (1 − α) Σ fᵀV_xx x̂ term is active — still matches the actual change exactly.
TEST(SolverBoxFddpLqr, NanTrialRejectedHalfStepHalvesGapsWithExactModel) {
  const auto p = randomLqr(4, 2, 6, 300);
  const auto optimum = cfmpc_test::riccati(p);
  double largest = 0.0;
  for (const auto& x : optimum.xs) largest = std::max(largest, x.cwiseAbs().maxCoeff());
  std::vector<std::shared_ptr<const cfmpc::ActionModel>> running;
  for (const auto& node : p.running) running.push_back(std::make_shared<cfmpc_test::NanBeyond>(node, 0.75 * largest));
  cfmpc::ShootingProblem problem(p.x0, running, std::make_shared<cfmpc_test::NanBeyond>(p.terminal, 0.75 * largest));
  BoxFddpSettings settings = exactSettings();
  settings.max_iterations = 1;
  BoxFddp solver(problem, settings);
  std::vector<Eigen::VectorXd> xs(7, Eigen::VectorXd::Zero(4)), us(6, Eigen::VectorXd::Zero(2));
  problem.calc(xs, us);
  std::vector<Eigen::VectorXd> initial_gaps(7);
  initial_gaps[0] = p.x0 - xs[0];
  for (int t = 0; t < 6; ++t) initial_gaps[t + 1] = problem.runningData(t).xnext - xs[t + 1];
  const double initial_cost = problem.calc(xs, us);
  ASSERT_TRUE(std::isfinite(initial_cost));

  const auto& result = solver.solve(xs, us);
  EXPECT_EQ(result.status, SolverStatus::MaxIterations);
  ASSERT_EQ(result.step_length, 0.5);
  EXPECT_TRUE(std::isfinite(result.cost));
  for (const auto& x : solver.xs()) EXPECT_TRUE(x.allFinite());
  for (int t = 0; t <= 6; ++t)
    EXPECT_LE((solver.feasibilityGaps()[t] - 0.5 * initial_gaps[t]).cwiseAbs().maxCoeff(), 1e-12) << "node " << t;
  EXPECT_NEAR(result.expected_improvement, result.actual_improvement, 1e-9 * (1.0 + std::abs(initial_cost)));
  for (int t = 0; t <= 6; ++t)
    EXPECT_LE((solver.xs()[t] - 0.5 * optimum.xs[t]).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + largest)) << "node " << t;
}

// Box-constrained LQR: Box-FDDP against the global minimizer of the condensed QP found by
// enumerating its 3⁸ active sets. Once the active set is identified the iteration is the exact
// Newton step of the reduced LQ problem, so the solutions agree to rounding; 1e-8 relative allows
// the condensed Hessian's conditioning (~1e3 here) on top of it. Each seed has active bounds.
TEST(SolverBoxFddpLqr, BoxConstrainedMatchesDenseQpEnumeration) {
  int active = 0;
  for (unsigned seed = 0; seed < 12; ++seed) {
    auto p = randomLqr(3, 2, 4, 400 + seed);
    const auto unconstrained = cfmpc_test::riccati(p);
    double largest = 0.0;
    for (const auto& u : unconstrained.us) largest = std::max(largest, u.cwiseAbs().maxCoeff());
    const double bound = 0.5 * largest;
    for (auto& node : p.running)
      node->setControlBox(Eigen::VectorXd::Constant(2, -bound), Eigen::VectorXd::Constant(2, bound));
    const auto condensed = cfmpc_test::condense(p);
    const auto reference = cfmpc_test::bruteForceBoxQp(condensed.H, condensed.g, Eigen::VectorXd::Constant(8, -bound),
                                                        Eigen::VectorXd::Constant(8, bound));
    ASSERT_EQ(reference.x.size(), 8);
    for (int s : reference.state) active += s != 0;

    auto problem = p.shootingProblem();
    BoxFddpSettings settings = exactSettings();
    settings.max_iterations = 50;
    BoxFddp solver(*problem, settings);
    const auto& result = solver.solve(problem->initialStates(), problem->zeroControls());
    ASSERT_EQ(result.status, SolverStatus::Converged) << "seed " << seed;
    for (int t = 0; t < 4; ++t) {
      EXPECT_LE((solver.us()[t] - reference.x.segment(2 * t, 2)).cwiseAbs().maxCoeff(), 1e-8 * (1.0 + bound))
          << "seed " << seed << " node " << t;
      EXPECT_LE(solver.us()[t].cwiseAbs().maxCoeff(), bound);
    }
  }
  EXPECT_GT(active, 12);
}

// (d) An infeasible start (states unrelated to the controls) closes its gaps and reaches the same
// solution as the feasible start. Box-constrained, so several iterations are needed; agreement to
// 1e-8 relative, as above.
TEST(SolverBoxFddpLqr, InfeasibleStartClosesGapsAndMatchesFeasibleStart) {
  for (unsigned seed = 0; seed < 6; ++seed) {
    auto p = randomLqr(4, 2, 10, 500 + seed, -0.3, 0.3);
    auto problem = p.shootingProblem();
    BoxFddpSettings settings = exactSettings();
    settings.max_iterations = 100;
    BoxFddp feasible_solver(*problem, settings);
    std::vector<Eigen::VectorXd> xs = problem->initialStates(), us = problem->zeroControls();
    problem->rollout(us, xs);
    ASSERT_EQ(feasible_solver.solve(xs, us).status, SolverStatus::Converged);
    const auto reference_xs = feasible_solver.xs();
    const auto reference_us = feasible_solver.us();

    BoxFddp solver(*problem, settings);
    std::mt19937 rng(seed);
    for (auto& x : xs) x = randomVector(rng, 4, 5.0);
    for (auto& u : us) u = randomVector(rng, 2, 1.0);  // partly outside the box: projected
    problem->calc(xs, us);
    const auto& result = solver.solve(xs, us);
    ASSERT_EQ(result.status, SolverStatus::Converged) << "seed " << seed;
    EXPECT_TRUE(result.feasible);
    EXPECT_LE(result.feasibility_gap_norm, 1e-12);
    const double scale = std::max(scaleOf(reference_xs), scaleOf(reference_us));
    EXPECT_LE(maxDifference(solver.xs(), reference_xs), 1e-8 * scale) << "seed " << seed;
    EXPECT_LE(maxDifference(solver.us(), reference_us), 1e-8 * scale) << "seed " << seed;
  }
}

TEST(SolverBoxFddpLqr, StatusesForBadInputs) {
  const auto p = randomLqr(3, 2, 4, 600);
  auto problem = p.shootingProblem();
  BoxFddp solver(*problem);
  std::vector<Eigen::VectorXd> xs = problem->initialStates(), us = problem->zeroControls();
  std::vector<Eigen::VectorXd> short_us(us.begin(), us.end() - 1);
  EXPECT_EQ(solver.solve(xs, short_us).status, SolverStatus::InvalidInitialGuess);
  std::vector<Eigen::VectorXd> wrong_xs = xs;
  wrong_xs[2] = Eigen::VectorXd::Zero(5);
  EXPECT_EQ(solver.solve(wrong_xs, us).status, SolverStatus::InvalidInitialGuess);
  ASSERT_EQ(solver.solve(xs, us).status, SolverStatus::Converged);
  const std::vector<Eigen::VectorXd> solution = solver.us();
  xs[1](0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.solve(xs, us).status, SolverStatus::NonFinite);
  EXPECT_EQ(maxDifference(solver.us(), solution), 0.0);  // the NaN guess did not replace the iterate
  for (const auto& x : solver.xs()) EXPECT_TRUE(x.allFinite());
  problem->setInitialState(Eigen::VectorXd::Constant(3, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(solver.solve().status, SolverStatus::NonFinite);  // a NaN measurement
  EXPECT_THROW(BoxFddp(*problem, [] { BoxFddpSettings s; s.regularization_factor = 1.0; return s; }()),
               std::invalid_argument);
}

// An LQ node whose derivatives turn NaN on demand (the flag is shared with the test).
class NanDerivatives : public cfmpc::LqrAction {
 public:
  NanDerivatives(const cfmpc::LqrAction& inner, std::shared_ptr<bool> poisoned)
      : LqrAction(inner), poisoned_(std::move(poisoned)) {}
  void calcDiff(cfmpc::ActionData& d, const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::VectorXd>& u) const override {
    LqrAction::calcDiff(d, x, u);
    if (*poisoned_) d.Fu(0, 0) = std::numeric_limits<double>::quiet_NaN();
  }

 private:
  std::shared_ptr<bool> poisoned_;
};

// NaN derivatives end the solve with NonFinite (not after a futile climb of μ to its maximum), and
// leave nothing behind: the box-QP warm starts from the failed sweep are NaN, and the next solve,
// with finite derivatives, must still converge.
TEST(SolverBoxFddpLqr, NanDerivativesReportNonFiniteAndDoNotPoisonTheNextSolve) {
  auto p = randomLqr(4, 2, 5, 700, -0.5, 0.5);
  auto poisoned = std::make_shared<bool>(true);
  std::vector<std::shared_ptr<const cfmpc::ActionModel>> running(p.running.begin(), p.running.end());
  running[2] = std::make_shared<NanDerivatives>(*p.running[2], poisoned);
  cfmpc::ShootingProblem problem(p.x0, running, p.terminal);
  BoxFddp solver(problem, exactSettings());
  const auto& failed = solver.solve();
  EXPECT_EQ(failed.status, SolverStatus::NonFinite);
  EXPECT_EQ(failed.backward_pass_failures, 1);
  *poisoned = false;
  EXPECT_EQ(solver.solve().status, SolverStatus::Converged);
}

// Q_uu = −1 + F_uᵀV_xx F_u with F_u = 0: negative definite until μ > 1. With μ capped at 1e-3 the
// solver must stop with RegularizationLimit, not loop, not throw, and leave the guess untouched.
TEST(SolverBoxFddpLqr, IndefiniteControlHessianHitsRegularizationLimit) {
  const Eigen::MatrixXd I2 = Eigen::MatrixXd::Identity(2, 2);
  auto node = std::make_shared<cfmpc::LqrAction>(I2, Eigen::MatrixXd::Zero(2, 1), Eigen::VectorXd::Zero(2), I2,
                                                 -Eigen::MatrixXd::Identity(1, 1), Eigen::MatrixXd::Zero(2, 1),
                                                 Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(1));
  cfmpc::ShootingProblem problem(Eigen::VectorXd::Ones(2), {node, node},
                                 cfmpc::LqrAction::terminal(I2, Eigen::VectorXd::Zero(2)));
  BoxFddpSettings settings;
  settings.regularization_max = 1e-3;
  BoxFddp solver(problem, settings);
  const auto& result = solver.solve();
  EXPECT_EQ(result.status, SolverStatus::RegularizationLimit);
  EXPECT_EQ(result.iterations, 0);
  EXPECT_GE(result.backward_pass_failures, 6);  // 1e-9 → 1e-3 in factors of 10
  EXPECT_EQ(solver.us()[0](0), 0.0);
}

}  // namespace

// The projected-Newton box-QP against brute-force enumeration of active sets.

#include <gtest/gtest.h>

#include <random>

#include "cfmpc/solver/box_qp.hpp"
#include "solver_test_problems.hpp"

namespace {

using cfmpc::BoxQp;
using cfmpc::BoxQpStatus;
using cfmpc_test::bruteForceBoxQp;
using cfmpc_test::randomMatrix;
using cfmpc_test::randomVector;

constexpr double kInf = std::numeric_limits<double>::infinity();

struct RandomQp {
  Eigen::MatrixXd H;
  Eigen::VectorXd g, lower, upper;
};

// Condition numbers up to ~1e4, bounds that cut through the unconstrained minimizer about half the
// time, some variables unbounded on one or both sides, and some boxes that are a single point.
RandomQp randomQp(std::mt19937& rng, int n) {
  RandomQp qp;
  const Eigen::MatrixXd W = randomMatrix(rng, n, n);
  Eigen::VectorXd spectrum = Eigen::VectorXd::Zero(n);
  std::uniform_real_distribution<double> exponent(-2.0, 2.0), unit(0.0, 1.0);
  for (int i = 0; i < n; ++i) spectrum(i) = std::pow(10.0, exponent(rng));
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(W);
  const Eigen::MatrixXd U = qr.householderQ();
  qp.H = U * spectrum.asDiagonal() * U.transpose();
  qp.H = 0.5 * (qp.H + qp.H.transpose()).eval();
  qp.g = randomVector(rng, n, 3.0);
  qp.lower.resize(n);
  qp.upper.resize(n);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * unit(rng) - 1.5, width = 2.0 * unit(rng);
    const double kind = unit(rng);
    qp.lower(i) = kind < 0.1 ? -kInf : a;
    qp.upper(i) = (kind > 0.9) ? kInf : (kind > 0.85 ? a : a + width);
    if (kind > 0.95) qp.lower(i) = -kInf;
  }
  return qp;
}

// Many seeds and sizes 1…6: the solution must match the enumeration. Tolerance: the enumerated
// solution comes from an LDLT of the free block, the solver's from a Cholesky; both are backward
// stable, so they agree to κ(H_ff)·ε·‖x‖ ≈ 1e4 · 2e-16 · 10 ≈ 2e-11; 1e-9 leaves a margin and
// still catches a wrong active set, which moves x by O(1).
TEST(SolverBoxQp, MatchesBruteForceEnumeration) {
  int checked = 0, active_bounds = 0;
  for (int n = 1; n <= 6; ++n) {
    for (unsigned seed = 0; seed < 400; ++seed) {
      std::mt19937 rng(1000u * n + seed);
      const RandomQp qp = randomQp(rng, n);
      const auto reference = bruteForceBoxQp(qp.H, qp.g, qp.lower, qp.upper);
      ASSERT_EQ(reference.x.size(), n) << "enumeration found no KKT point, n = " << n << " seed " << seed;
      BoxQp solver(n);
      Eigen::VectorXd x = randomVector(rng, n, 2.0);  // arbitrary warm start, possibly outside the box
      const BoxQpStatus status = solver.solve(qp.H, qp.g, qp.lower, qp.upper, x);
      ASSERT_TRUE(status == BoxQpStatus::Converged || status == BoxQpStatus::SmallImprovement)
          << "n = " << n << " seed " << seed << " status " << static_cast<int>(status);
      EXPECT_LE((x - reference.x).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + reference.x.cwiseAbs().maxCoeff()))
          << "n = " << n << " seed " << seed;
      // Where the multipliers are clearly nonzero the free set is unambiguous: compare it too.
      if (reference.multiplier_margin > 1e-6) {
        for (int i = 0; i < n; ++i) {
          if (qp.lower(i) < qp.upper(i)) {
            EXPECT_EQ(solver.isFree(i), reference.state[i] == 0)
                << "variable " << i << ", n = " << n << " seed " << seed;
          }
        }
      }
      for (int i = 0; i < n; ++i) active_bounds += reference.state[i] != 0;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 2400);
  EXPECT_GT(active_bounds, 2000);  // the random boxes do bind: the test is not about unconstrained QPs
}

// The kept factor: H_ff⁻¹ on the free rows and zero on the clamped rows, as the gains need.
TEST(SolverBoxQp, FreeSolveInvertsTheFreeBlockAndZeroesClampedRows) {
  std::mt19937 rng(7);
  const int n = 5;
  const Eigen::MatrixXd W = randomMatrix(rng, n, n);
  const Eigen::MatrixXd H = W.transpose() * W + Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd g(n);
  g << 10.0, -10.0, 0.1, -0.2, 0.3;  // drives x_0 to its lower and x_1 to its upper bound
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(n, -1.0), upper = Eigen::VectorXd::Constant(n, 1.0);
  BoxQp solver(n);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  solver.solve(H, g, lower, upper, x);
  ASSERT_FALSE(solver.isFree(0));
  ASSERT_FALSE(solver.isFree(1));
  ASSERT_EQ(solver.freeCount(), 3);
  Eigen::MatrixXd rhs = randomMatrix(rng, n, 4);
  const Eigen::MatrixXd free_rhs = rhs.bottomRows(3);
  solver.solveFreeInPlace(rhs);
  EXPECT_TRUE(rhs.topRows(2).isZero(0.0));
  const Eigen::MatrixXd expected = H.bottomRightCorner(3, 3).llt().solve(free_rhs);
  EXPECT_LE((rhs.bottomRows(3) - expected).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SolverBoxQp, UnboundedProblemIsOneNewtonStep) {
  std::mt19937 rng(11);
  const int n = 6;
  const Eigen::MatrixXd W = randomMatrix(rng, n, n);
  const Eigen::MatrixXd H = W.transpose() * W + 0.5 * Eigen::MatrixXd::Identity(n, n);
  const Eigen::VectorXd g = randomVector(rng, n);
  BoxQp solver(n);
  Eigen::VectorXd x = randomVector(rng, n);
  EXPECT_EQ(solver.solve(H, g, Eigen::VectorXd::Constant(n, -kInf), Eigen::VectorXd::Constant(n, kInf), x),
            BoxQpStatus::Converged);
  EXPECT_LE(solver.iterations(), 1);
  EXPECT_LE((H * x + g).cwiseAbs().maxCoeff(), 1e-12);
  Eigen::VectorXd y(n);
  EXPECT_EQ(solver.solveUnconstrained(H, g, y), BoxQpStatus::Converged);
  EXPECT_LE((x - y).cwiseAbs().maxCoeff(), 1e-12);
}

// A warm start left NaN by an earlier failed solve must not poison this one.
TEST(SolverBoxQp, NonFiniteWarmStartIsDiscarded) {
  std::mt19937 rng(13);
  const RandomQp qp = randomQp(rng, 4);
  const auto reference = bruteForceBoxQp(qp.H, qp.g, qp.lower, qp.upper);
  BoxQp solver(4);
  Eigen::VectorXd x = Eigen::VectorXd::Constant(4, std::numeric_limits<double>::quiet_NaN());
  const BoxQpStatus status = solver.solve(qp.H, qp.g, qp.lower, qp.upper, x);
  EXPECT_TRUE(status == BoxQpStatus::Converged || status == BoxQpStatus::SmallImprovement);
  EXPECT_LE((x - reference.x).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + reference.x.cwiseAbs().maxCoeff()));
}

TEST(SolverBoxQp, ReportsIndefiniteHessian) {
  Eigen::Matrix2d H;
  H << 1.0, 0.0, 0.0, -1.0;
  const Eigen::Vector2d g(0.1, 0.1);
  BoxQp solver(2);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  EXPECT_EQ(solver.solve(H, g, Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1), x), BoxQpStatus::NotPositiveDefinite);
  EXPECT_EQ(solver.solveUnconstrained(H, g, x), BoxQpStatus::NotPositiveDefinite);
  Eigen::Matrix2d nan_hessian = Eigen::Matrix2d::Identity();
  nan_hessian(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.solveUnconstrained(nan_hessian, g, x), BoxQpStatus::NotPositiveDefinite);
}

TEST(SolverBoxQp, AllClampedAndEmpty) {
  const Eigen::Matrix2d H = Eigen::Matrix2d::Identity();
  const Eigen::Vector2d g(5.0, -5.0);
  BoxQp solver(2);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  EXPECT_EQ(solver.solve(H, g, Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1), x), BoxQpStatus::Converged);
  EXPECT_EQ(x, Eigen::Vector2d(-1, 1));
  EXPECT_EQ(solver.freeCount(), 0);
  BoxQp empty(0);
  Eigen::VectorXd none(0);
  EXPECT_EQ(empty.solve(Eigen::MatrixXd(0, 0), Eigen::VectorXd(0), Eigen::VectorXd(0), Eigen::VectorXd(0), none),
            BoxQpStatus::Converged);
}

}  // namespace

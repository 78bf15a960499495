// NonnegativeLeastSquares (estimation/nonnegative_least_squares.hpp) against problems whose
// solution is known: the unconstrained one where it is positive, max(b, 0) for A = I, a brute force
// over every active set, the KKT conditions, and a rank-deficient A (a contact on link 1).

#include "cfmpc/estimation/nonnegative_least_squares.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

namespace cfmpc {
namespace {

constexpr int kRows = 7;  // the LWR's joints: A is nv x m in the localizer

Eigen::MatrixXd gaussianMatrix(int rows, int cols, std::mt19937_64& random) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd A(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) A(i, j) = normal(random);
  return A;
}

double objective(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& x) {
  return 0.5 * (A * x - b).squaredNorm();
}

// The NNLS optimum by enumeration: for each set S of free columns the least-squares solution on S
// (the others 0), kept when it is ≥ 0; the best objective among those is the optimum (the optimum's
// support is one of the sets, and on it the optimum is that set's unconstrained solution).
struct BruteForce {
  Eigen::VectorXd x;
  double objective = std::numeric_limits<double>::infinity();
};

BruteForce bruteForce(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  const int m = static_cast<int>(A.cols());
  BruteForce best;
  best.x = Eigen::VectorXd::Zero(m);
  best.objective = objective(A, b, best.x);
  for (unsigned mask = 1; mask < (1u << m); ++mask) {
    std::vector<int> set;
    for (int j = 0; j < m; ++j)
      if (mask & (1u << j)) set.push_back(j);
    const int p = static_cast<int>(set.size());
    if (p > A.rows()) continue;  // more columns than rows: not a unique solution, covered by its subsets
    Eigen::MatrixXd As(A.rows(), p);
    for (int a = 0; a < p; ++a) As.col(a) = A.col(set[static_cast<size_t>(a)]);
    const Eigen::VectorXd z = As.colPivHouseholderQr().solve(b);
    if ((z.array() < 0.0).any()) continue;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(m);
    for (int a = 0; a < p; ++a) x(set[static_cast<size_t>(a)]) = z(a);
    const double f = objective(A, b, x);
    if (f < best.objective) best = {x, f};
  }
  return best;
}

TEST(NonnegativeLeastSquares, PositiveUnconstrainedSolutionIsTheLeastSquaresSolution) {
  std::mt19937_64 random(11);
  const int m = 4;
  const Eigen::MatrixXd A = gaussianMatrix(kRows, m, random);
  const Eigen::VectorXd x_true = (Eigen::VectorXd(m) << 0.5, 1.0, 2.0, 0.25).finished();
  std::normal_distribution<double> normal(0.0, 0.05);
  Eigen::VectorXd b = A * x_true;
  for (int i = 0; i < kRows; ++i) b(i) += normal(random);  // a residual, so the fit is not exact
  const Eigen::VectorXd x_ls = A.colPivHouseholderQr().solve(b);
  ASSERT_TRUE((x_ls.array() > 0.1).all()) << x_ls.transpose();  // the premise: well inside x > 0

  NonnegativeLeastSquares nnls(m);
  const Eigen::MatrixXd G = A.transpose() * A;
  const Eigen::VectorXd c = A.transpose() * b;
  const Eigen::VectorXd x = nnls.solve(G, c, m).head(m);
  // The ridge 1e-12·max G_jj moves x by ~1e-12·cond(G) relative; cond(G) of a 7x4 Gaussian is
  // O(10..100), so 1e-9 is far above that and far below any wrong active set (x ≥ 0.1).
  EXPECT_LT((x - x_ls).norm(), 1e-9 * x_ls.norm()) << x.transpose() << "\n" << x_ls.transpose();
}

TEST(NonnegativeLeastSquares, IdentityGivesThePositivePart) {
  const int m = 6;
  const Eigen::VectorXd b = (Eigen::VectorXd(m) << 1.5, -2.0, 0.0, 3.25, -1e-3, 0.7).finished();
  NonnegativeLeastSquares nnls(m);
  const Eigen::MatrixXd G = Eigen::MatrixXd::Identity(m, m);
  const Eigen::VectorXd x = nnls.solve(G, b, m).head(m);
  // x = max(b, 0) up to the ridge 1e-12 (x_j = b_j / (1 + 1e-12)): 1e-11 absolute.
  for (int j = 0; j < m; ++j) EXPECT_NEAR(x(j), std::max(b(j), 0.0), 1e-11) << "j = " << j;
  for (int j = 0; j < m; ++j) EXPECT_GE(x(j), 0.0);
}

TEST(NonnegativeLeastSquares, AllNegativeCorrelationGivesZero) {
  // c = Aᵀb ≤ 0 componentwise with G positive definite and diagonal-dominant: x = 0 is optimal.
  const int m = 3;
  Eigen::MatrixXd G(m, m);
  G << 2.0, 0.1, 0.0, 0.1, 2.0, 0.1, 0.0, 0.1, 2.0;
  const Eigen::VectorXd c = (Eigen::VectorXd(m) << -1.0, -0.5, -2.0).finished();
  NonnegativeLeastSquares nnls(m);
  const Eigen::VectorXd x = nnls.solve(G, c, m).head(m);
  EXPECT_EQ(x, Eigen::VectorXd::Zero(m));  // exactly: no column ever enters
}

// Random problems, n = 7 rows and m = 1..8 columns (the localizer's 1 or 2 contacts of 1 or 4
// edges), b with a random sign pattern so that some constraints are active: the solution meets the
// KKT conditions and the brute-force optimum.
TEST(NonnegativeLeastSquares, RandomProblemsMeetKktAndBruteForce) {
  std::mt19937_64 random(20240611);
  std::normal_distribution<double> normal(0.0, 1.0);
  int active_seen = 0, free_seen = 0;
  for (int m = 1; m <= 8; ++m) {
    NonnegativeLeastSquares nnls(8);  // sized for more than m: solve() uses the first m columns only
    for (int trial = 0; trial < 40; ++trial) {
      const Eigen::MatrixXd A = gaussianMatrix(kRows, m, random);
      Eigen::VectorXd b(kRows);
      for (int i = 0; i < kRows; ++i) b(i) = normal(random);
      // Padded with garbage beyond m, which solve() must not read.
      Eigen::MatrixXd G = Eigen::MatrixXd::Constant(8, 8, std::numeric_limits<double>::quiet_NaN());
      Eigen::VectorXd c = Eigen::VectorXd::Constant(8, std::numeric_limits<double>::quiet_NaN());
      G.topLeftCorner(m, m) = A.transpose() * A;
      c.head(m) = A.transpose() * b;
      const Eigen::VectorXd x = nnls.solve(G, c, m).head(m);
      ASSERT_TRUE(x.allFinite()) << "m = " << m << " trial " << trial;

      // KKT with w = Aᵀ(b − A x): x ≥ 0; w ≤ tol where x = 0; |w| ≤ tol where x > 0. The scale of
      // w is ‖A‖‖b‖ ~ √(7m)·√7 ≈ 20; the ridge perturbs w by ~1e-12·‖G‖·‖x‖ and the Cholesky by
      // ~1e-16·cond, so tol = 1e-8 absolute is 1e-9 relative with margin, and still a tight check.
      const Eigen::VectorXd w = A.transpose() * (b - A * x);
      const double tol = 1e-8;
      for (int j = 0; j < m; ++j) {
        EXPECT_GE(x(j), 0.0) << "m = " << m << " trial " << trial << " j " << j;
        if (x(j) > 0.0) {
          EXPECT_LT(std::abs(w(j)), tol) << "m = " << m << " trial " << trial << " j " << j << " x " << x(j);
          ++free_seen;
        } else {
          EXPECT_LT(w(j), tol) << "m = " << m << " trial " << trial << " j " << j;
          ++active_seen;
        }
      }

      const BruteForce best = bruteForce(A, b);
      // The objective to 1e-10 relative (it is ~1; the error of x enters it only to second order
      // at the optimum, so this is loose by orders of magnitude but catches a wrong active set,
      // which changes it by O(0.01..1)).
      EXPECT_NEAR(objective(A, b, x), best.objective, 1e-10 * std::max(1.0, best.objective))
          << "m = " << m << " trial " << trial;
      // For m ≤ 7 the Gaussian A has full column rank, the problem is strictly convex and x is
      // unique: it matches the enumeration to 1e-8 (cond(A) of a Gaussian 7 x 7 reaches ~1e3 in
      // 40 trials, times the 1e-12 ridge and rounding). With 8 columns in 7 rows the minimiser is a
      // set, and only the objective is compared.
      if (m <= kRows) {
        EXPECT_LT((x - best.x).norm(), 1e-8 * std::max(1.0, best.x.norm())) << "m = " << m << " trial " << trial;
      }
    }
  }
  // The cases exercised both kinds of constraint (else the KKT check would be half a check).
  EXPECT_GT(active_seen, 20);
  EXPECT_GT(free_seen, 20);
}

// A contact on link 1: every force maps into joint 1's torque only, so every column of A is a
// multiple of e1 (rank 1), and G = AᵀA is singular. The solution is not unique but the optimal
// residual is: b minus its e1 component where some column can push along it (a positive multiple),
// else b.
TEST(NonnegativeLeastSquares, RankDeficientColumnsGiveAFiniteOptimalFit) {
  const int m = 4;  // one friction pyramid
  const Eigen::VectorXd s = (Eigen::VectorXd(m) << 0.3, -0.5, 0.8, 0.1).finished();  // column j = s_j e1
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(kRows, m);
  A.row(0) = s.transpose();
  NonnegativeLeastSquares nnls(m);
  const Eigen::MatrixXd G = A.transpose() * A;
  for (double b1 : {2.0, -1.5}) {
    Eigen::VectorXd b = Eigen::VectorXd::Zero(kRows);
    b(0) = b1;
    b(3) = 0.7;  // a torque on joint 4 that no link-1 force can make
    const Eigen::VectorXd x = nnls.solve(G, A.transpose() * b, m).head(m);
    ASSERT_TRUE(x.allFinite()) << x.transpose();
    EXPECT_TRUE((x.array() >= 0.0).all()) << x.transpose();
    // Either sign of b1 is reachable (s has both signs): the optimal residual is 0.7² (joint 4).
    // To 1e-9: the ridge leaves b1 · 1e-12 of joint 1's torque unexplained.
    EXPECT_NEAR((A * x - b).squaredNorm(), 0.49, 1e-9) << "b1 = " << b1 << " x = " << x.transpose();
  }
  // All columns pushing the same way (s > 0) and b1 < 0: nothing helps, x = 0, residual ‖b‖².
  A.row(0) = s.cwiseAbs().transpose();
  Eigen::VectorXd b = Eigen::VectorXd::Zero(kRows);
  b(0) = -1.0;
  const Eigen::VectorXd x = nnls.solve(A.transpose() * A, A.transpose() * b, m).head(m);
  EXPECT_EQ(x, Eigen::VectorXd::Zero(m));
}

// The same solver object reused across problems of different sizes: no state carries over.
TEST(NonnegativeLeastSquares, ReuseDoesNotCarryState) {
  std::mt19937_64 random(5);
  const Eigen::MatrixXd A1 = gaussianMatrix(kRows, 8, random), A2 = gaussianMatrix(kRows, 3, random);
  Eigen::VectorXd b(kRows);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < kRows; ++i) b(i) = normal(random);
  NonnegativeLeastSquares fresh(3), reused(8);
  reused.solve(A1.transpose() * A1, A1.transpose() * b, 8);
  const Eigen::VectorXd x_reused = reused.solve(A2.transpose() * A2, A2.transpose() * b, 3).head(3);
  const Eigen::VectorXd x_fresh = fresh.solve(A2.transpose() * A2, A2.transpose() * b, 3).head(3);
  EXPECT_EQ(x_reused, x_fresh);  // the same arithmetic on the same inputs: bit-identical
  EXPECT_EQ(reused.maxColumns(), 8);
}

}  // namespace
}  // namespace cfmpc

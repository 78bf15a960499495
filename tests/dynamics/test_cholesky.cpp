// The Cholesky kernels (cfmpc/dynamics/cholesky.hpp) against the plain row-by-row loops they replaced at
// n = 7, bit for bit: forward dynamics and its derivatives, hence every scenario figure, rest on the two
// rounding alike. The loops below are those reference loops, kept verbatim; other sizes run them too.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "cfmpc/dynamics/cholesky.hpp"

namespace cfmpc {
namespace {

bool referenceFactor(const Eigen::MatrixXd& M, Eigen::MatrixXd& L) {
  const Eigen::Index n = M.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    double d = M(j, j);
    for (Eigen::Index k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double ljj = std::sqrt(d);
    L(j, j) = ljj;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double s = M(i, j);
      for (Eigen::Index k = 0; k < j; ++k) s -= L(i, k) * L(j, k);
      L(i, j) = s / ljj;
    }
  }
  return true;
}

void referenceForwardSolve(const Eigen::MatrixXd& L, Eigen::VectorXd& b) {
  for (Eigen::Index i = 0; i < L.rows(); ++i) {
    double s = b(i);
    for (Eigen::Index k = 0; k < i; ++k) s -= L(i, k) * b(k);
    b(i) = s / L(i, i);
  }
}

void referenceSolve(const Eigen::MatrixXd& L, Eigen::VectorXd& b) {
  const Eigen::Index n = L.rows();
  referenceForwardSolve(L, b);
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    double s = b(i);
    for (Eigen::Index k = i + 1; k < n; ++k) s -= L(k, i) * b(k);
    b(i) = s / L(i, i);
  }
}

void referenceInverse(const Eigen::MatrixXd& L, Eigen::MatrixXd& Linv, Eigen::MatrixXd& Minv) {
  const Eigen::Index n = L.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    Linv(j, j) = 1.0 / L(j, j);
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double s = 0.0;
      for (Eigen::Index k = j; k < i; ++k) s -= L(i, k) * Linv(k, j);
      Linv(i, j) = s / L(i, i);
    }
  }
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = j; i < n; ++i) {
      double s = 0.0;
      for (Eigen::Index k = i; k < n; ++k) s += Linv(k, i) * Linv(k, j);
      Minv(i, j) = s;
      Minv(j, i) = s;
    }
}

template <class A, class B>
bool bitwiseEqual(const A& a, const B& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

// A joint-space-inertia-like SPD matrix: entries over several decades, so that the order of the
// subtractions shows in the last bits.
Eigen::MatrixXd randomPositiveDefinite(Eigen::Index n, std::mt19937& rng) {
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0), exponent(-2.0, 1.0);
  Eigen::MatrixXd A(n, n);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) A(i, j) = mantissa(rng) * std::pow(10.0, exponent(rng));
  Eigen::MatrixXd M = A * A.transpose();
  M.diagonal().array() += 1e-3;
  return M;
}

void check(Eigen::Index n, std::mt19937& rng) {
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::MatrixXd M = randomPositiveDefinite(n, rng);
    // The strict upper triangle of L is left untouched: start both from the same garbage.
    Eigen::MatrixXd L = Eigen::MatrixXd::Constant(n, n, 7.0), L_reference = L;
    ASSERT_EQ(choleskyFactor(M, L), referenceFactor(M, L_reference));
    ASSERT_TRUE(bitwiseEqual(L, L_reference)) << "factor, n = " << n << ", trial " << trial;

    const Eigen::VectorXd b = Eigen::VectorXd::Random(n) * 10.0;
    Eigen::VectorXd x = b, x_reference = b;
    choleskyForwardSolveInPlace(L, x);
    referenceForwardSolve(L, x_reference);
    ASSERT_TRUE(bitwiseEqual(x, x_reference)) << "forward solve, n = " << n << ", trial " << trial;
    x = b;
    x_reference = b;
    choleskySolveInPlace(L, x);
    referenceSolve(L, x_reference);
    ASSERT_TRUE(bitwiseEqual(x, x_reference)) << "solve, n = " << n << ", trial " << trial;

    Eigen::MatrixXd Linv = Eigen::MatrixXd::Zero(n, n), Linv_reference = Linv;
    Eigen::MatrixXd Minv(n, n), Minv_reference(n, n);
    choleskyInverse(L, Linv, Minv);
    referenceInverse(L, Linv_reference, Minv_reference);
    ASSERT_TRUE(bitwiseEqual(Linv, Linv_reference)) << "L⁻¹, n = " << n << ", trial " << trial;
    ASSERT_TRUE(bitwiseEqual(Minv, Minv_reference)) << "M⁻¹, n = " << n << ", trial " << trial;
  }
}

TEST(Cholesky, RoundsAsThePlainLoopsBitForBit) {
  std::mt19937 rng(31);
  check(7, rng);  // the fixed-size kernels
  check(6, rng);
  check(1, rng);
}

TEST(Cholesky, RejectsWhatThePlainLoopsReject) {
  std::mt19937 rng(32);
  Eigen::MatrixXd M = randomPositiveDefinite(7, rng);
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(7, 7), L_reference = L;
  M(4, 4) = -1.0;
  EXPECT_EQ(choleskyFactor(M, L), referenceFactor(M, L_reference));
  EXPECT_FALSE(choleskyFactor(M, L));
  M(4, 4) = std::nan("");
  EXPECT_FALSE(choleskyFactor(M, L));
  EXPECT_FALSE(referenceFactor(M, L_reference));
}

}  // namespace
}  // namespace cfmpc

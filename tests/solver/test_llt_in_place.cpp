// detail::lltInPlace against Eigen's LLT, bit for bit: the box-QP's factor, and through it the solver's
// figures, rest on the two rounding alike.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstring>
#include <random>

#include "cfmpc/solver/detail/llt_in_place.hpp"

namespace cfmpc {
namespace {

Eigen::MatrixXd randomSpd(std::mt19937& rng, int n, double shift) {
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0), exponent(-2.0, 2.0);
  Eigen::MatrixXd B(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) B(i, j) = mantissa(rng) * std::pow(10.0, exponent(rng));
  Eigen::MatrixXd A = B * B.transpose();
  A.diagonal().array() += shift;
  return A;
}

TEST(LltInPlace, FactorIsEigensBitForBit) {
  std::mt19937 rng(5);
  for (int n = 1; n <= 10; ++n)
    for (int trial = 0; trial < 100; ++trial) {
      Eigen::MatrixXd A = randomSpd(rng, n, trial % 2 == 0 ? 1e-3 : 0.0);
      if (trial % 3 == 0 && n > 2) {  // the box-QP's masked matrix: identity rows and columns
        const int clamped = trial % n;
        A.row(clamped).setZero();
        A.col(clamped).setZero();
        A(clamped, clamped) = 1.0;
      }
      const Eigen::LLT<Eigen::MatrixXd> reference(A);
      ASSERT_EQ(reference.info(), Eigen::Success);
      Eigen::MatrixXd factor = A;
      ASSERT_TRUE(detail::lltInPlace(factor));
      const Eigen::MatrixXd expected = reference.matrixLLT();
      for (int j = 0; j < n; ++j)
        for (int i = j; i < n; ++i)
          ASSERT_EQ(std::memcmp(&factor(i, j), &expected(i, j), sizeof(double)), 0)
              << "n = " << n << ", trial " << trial << ", L(" << i << ", " << j << ") = " << factor(i, j) << " against "
              << expected(i, j);
      // The strict upper triangle is A's, as LLT leaves it.
      for (int j = 1; j < n; ++j)
        for (int i = 0; i < j; ++i) ASSERT_EQ(factor(i, j), A(i, j));
    }
}

template <int N>
void checkSolve(std::mt19937& rng) {
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0), exponent(-3.0, 3.0);
  for (int trial = 0; trial < 300; ++trial) {
    Eigen::MatrixXd A = randomSpd(rng, N, trial % 2 == 0 ? 1e-3 : 0.0);
    Eigen::VectorXd b(N);
    for (int i = 0; i < N; ++i) b(i) = mantissa(rng) * std::pow(10.0, exponent(rng));
    if (trial % 3 == 0 && N > 2) {  // the box-QP's masked matrix and a direction zero where clamped
      const int clamped = trial % N;
      A.row(clamped).setZero();
      A.col(clamped).setZero();
      A(clamped, clamped) = 1.0;
      b(clamped) = 0.0;
    }
    if (trial % 5 == 1) b(0) = 0.0;  // an exact zero Eigen's forward solve skips
    ASSERT_TRUE(detail::lltInPlace(A));
    Eigen::VectorXd expected = b, actual = b;
    A.triangularView<Eigen::Lower>().solveInPlace(expected);
    A.adjoint().triangularView<Eigen::Upper>().solveInPlace(expected);
    detail::lltSolveInPlace<N>(A, actual.data());
    ASSERT_EQ(std::memcmp(actual.data(), expected.data(), sizeof(double) * N), 0) << "n = " << N << ", trial " << trial;
  }
}

TEST(LltInPlace, VectorSolveIsEigensBitForBit) {
  std::mt19937 rng(6);
  checkSolve<1>(rng);
  checkSolve<2>(rng);
  checkSolve<3>(rng);
  checkSolve<4>(rng);
  checkSolve<5>(rng);
  checkSolve<6>(rng);
  checkSolve<7>(rng);
  checkSolve<8>(rng);
}

TEST(LltInPlace, FailsWhereEigenReportsANumericalIssueOrANaNPivot) {
  Eigen::MatrixXd indefinite(3, 3);
  indefinite << 4, 2, 0, 2, 1, 0, 0, 0, 1;  // second pivot exactly zero
  Eigen::MatrixXd factor = indefinite;
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(indefinite).info(), Eigen::NumericalIssue);
  EXPECT_FALSE(detail::lltInPlace(factor));

  Eigen::MatrixXd with_nan = Eigen::MatrixXd::Identity(3, 3);
  with_nan(1, 0) = with_nan(0, 1) = std::nan("");
  factor = with_nan;
  EXPECT_FALSE(detail::lltInPlace(factor));
}

}  // namespace
}  // namespace cfmpc

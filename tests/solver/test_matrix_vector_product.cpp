// detail::matrixVectorProduct against the Eigen product it replaces, bit for bit: the box-QP, the value
// update and the rollout use it in place of Eigen's dynamic matrix-vector kernel, and the solver's figures
// rest on the two rounding alike.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "cfmpc/solver/detail/matrix_vector_product.hpp"

namespace cfmpc {
namespace {

Eigen::MatrixXd randomMatrix(Eigen::Index rows, Eigen::Index cols, std::mt19937& rng) {
  // Magnitudes over several decades, so that the order of the additions shows in the last bits.
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0), exponent(-3.0, 3.0);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = mantissa(rng) * std::pow(10.0, exponent(rng));
  return m;
}

bool bitwiseEqual(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

void check(Eigen::Index rows, Eigen::Index cols, std::mt19937& rng) {
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::MatrixXd A = randomMatrix(rows, cols, rng);
    Eigen::VectorXd x = randomMatrix(cols, 1, rng);
    // Signed zeros and exact cancellations, where a sum's starting value shows in the sign of zero.
    if (trial % 4 == 1) x.setZero();
    if (trial % 4 == 2) x = -0.0 * x;
    const Eigen::VectorXd init = randomMatrix(rows, 1, rng);

    Eigen::VectorXd expected(rows), actual(rows);
    expected.noalias() = A * x;
    actual.setConstant(std::numeric_limits<double>::quiet_NaN());
    detail::matrixVectorProduct<false>(A, x, actual);
    ASSERT_TRUE(bitwiseEqual(actual, expected)) << rows << "x" << cols << " assign, trial " << trial;

    expected = init;
    expected.noalias() += A * x;
    actual = init;
    detail::matrixVectorProduct<true>(A, x, actual);
    ASSERT_TRUE(bitwiseEqual(actual, expected)) << rows << "x" << cols << " accumulate, trial " << trial;
  }
}

TEST(MatrixVectorProduct, RoundsAsEigenBitForBit) {
  std::mt19937 rng(21);
  // The fixed shapes (the arms' n x n, n x 2n, 2n x 2n for n = 7 and 6) and two that fall back to Eigen.
  check(7, 7, rng);
  check(7, 14, rng);
  check(14, 14, rng);
  check(6, 6, rng);
  check(6, 12, rng);
  check(12, 12, rng);
  check(5, 9, rng);
  check(1, 7, rng);
}

TEST(MatrixVectorProduct, PropagatesNaNAsEigen) {
  std::mt19937 rng(22);
  Eigen::MatrixXd A = randomMatrix(7, 7, rng);
  A(3, 2) = std::numeric_limits<double>::quiet_NaN();
  const Eigen::VectorXd x = randomMatrix(7, 1, rng);
  Eigen::VectorXd expected(7), actual(7);
  expected.noalias() = A * x;
  detail::matrixVectorProduct<false>(A, x, actual);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(std::isnan(actual(i)), std::isnan(expected(i))) << i;
}

}  // namespace
}  // namespace cfmpc

// detail::lazyProduct against the Eigen expression it replaces, bit for bit: the solver's figures rest on
// the two rounding alike (src/solver's kernels use it in place of Eigen's fixed-size lazyProduct).

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "cfmpc/solver/detail/lazy_product.hpp"

namespace cfmpc {
namespace {

template <int R, int C>
Eigen::Matrix<double, R, C> randomFixed(std::mt19937& rng) {
  // Magnitudes over several decades, so that the order of the additions shows in the last bits.
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0), exponent(-3.0, 3.0);
  Eigen::Matrix<double, R, C> m;
  for (int j = 0; j < C; ++j)
    for (int i = 0; i < R; ++i) m(i, j) = mantissa(rng) * std::pow(10.0, exponent(rng));
  return m;
}

template <class A, class B>
bool bitwiseEqual(const A& a, const B& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

template <int M, int K, int N>
void check(std::mt19937& rng) {
  using Out = Eigen::Matrix<double, M, N>;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Matrix<double, M, K> a = randomFixed<M, K>(rng);
    const Eigen::Matrix<double, K, N> b = randomFixed<K, N>(rng);
    const Eigen::Matrix<double, N, K> b_transposed = b.transpose();
    const Out init = randomFixed<M, N>(rng);
    Eigen::Map<const Eigen::Matrix<double, M, K>> A(a.data());
    Eigen::Map<const Eigen::Matrix<double, K, N>> B(b.data());
    Eigen::Map<const Eigen::Matrix<double, N, K>> Bt(b_transposed.data());

    Out expected, actual;
    Eigen::Map<Out> expected_map(expected.data()), actual_map(actual.data());
    expected_map.noalias() = A.lazyProduct(B);
    detail::lazyProduct<false>(actual_map, actual_map, A, B);
    ASSERT_TRUE(bitwiseEqual(actual, expected)) << M << "x" << K << "x" << N << " assign";

    expected = init;
    expected_map.noalias() += A.lazyProduct(B);
    actual = init;
    detail::lazyProduct<true>(actual_map, actual_map, A, B);
    ASSERT_TRUE(bitwiseEqual(actual, expected)) << M << "x" << K << "x" << N << " accumulate in place";

    expected = init;
    expected_map.noalias() += A.lazyProduct(Bt.transpose());
    actual.setZero();
    detail::lazyProduct<true>(actual_map, Eigen::Map<const Out>(init.data()), A, Bt.transpose());
    ASSERT_TRUE(bitwiseEqual(actual, expected)) << M << "x" << K << "x" << N << " accumulate, transposed rhs";
  }
}

TEST(LazyProduct, RoundsAsEigenLazyProductBitForBit) {
  std::mt19937 rng(11);
  // The backward pass's shapes for n = nu = 7 and 6 (odd row counts take Eigen's scalar reduction on
  // their last row), and a few others.
  check<14, 7, 14>(rng);
  check<14, 7, 7>(rng);
  check<14, 7, 1>(rng);
  check<7, 7, 7>(rng);
  check<7, 7, 1>(rng);
  check<12, 6, 12>(rng);
  check<12, 6, 6>(rng);
  check<6, 6, 1>(rng);
  check<5, 3, 4>(rng);
  check<3, 5, 2>(rng);
}

TEST(LazyProduct, DynamicSizesFallBackToEigen) {
  std::mt19937 rng(12);
  const Eigen::MatrixXd a = randomFixed<9, 4>(rng), b = randomFixed<4, 3>(rng), init = randomFixed<9, 3>(rng);
  Eigen::MatrixXd expected = init;
  expected.noalias() += a.lazyProduct(b);
  Eigen::MatrixXd actual(9, 3);
  detail::lazyProduct<true>(actual, init, a, b);
  EXPECT_TRUE(bitwiseEqual(actual, expected));
  detail::lazyProduct<false>(actual, actual, a, b);
  expected.noalias() = a.lazyProduct(b);
  EXPECT_TRUE(bitwiseEqual(actual, expected));
}

}  // namespace
}  // namespace cfmpc

// OriginInertia::of, written entry by entry in scalars, against the Eigen form it replaced, bit for bit: the
// composite inertias and M, hence every scenario figure, rest on the two rounding alike.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "cfmpc/spatial/inertia.hpp"

namespace cfmpc {
namespace {

OriginInertia referenceOf(const Inertia& I) {
  OriginInertia out;
  out.mass = I.mass;
  out.moment = I.mass * I.com;
  out.rotational = I.rotational_inertia - out.moment * I.com.transpose();
  out.rotational.diagonal().array() += out.moment.dot(I.com);
  return out;
}

TEST(OriginInertia, OfIsTheEigenFormBitForBit) {
  std::mt19937 rng(61);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0), exponent(-3.0, 2.0);
  const auto draw = [&] { return mantissa(rng) * std::pow(10.0, exponent(rng)); };
  for (int trial = 0; trial < 2000; ++trial) {
    Inertia I;
    I.mass = std::abs(draw());
    I.com = Eigen::Vector3d(draw(), draw(), draw());
    if (trial % 5 == 1) I.com.setZero();
    Eigen::Matrix3d R;
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) R(i, j) = draw();
    I.rotational_inertia = R * R.transpose();
    const OriginInertia expected = referenceOf(I), actual = OriginInertia::of(I);
    ASSERT_EQ(std::memcmp(&actual.mass, &expected.mass, sizeof(double)), 0);
    ASSERT_EQ(std::memcmp(actual.moment.data(), expected.moment.data(), sizeof(double) * 3), 0) << trial;
    ASSERT_EQ(std::memcmp(actual.rotational.data(), expected.rotational.data(), sizeof(double) * 9), 0) << trial;
  }
}

TEST(DotAsEigen, IsVector6dDotBitForBit) {
  std::mt19937 rng(62);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0), exponent(-4.0, 4.0);
  const auto draw = [&] { return mantissa(rng) * std::pow(10.0, exponent(rng)); };
  for (int trial = 0; trial < 20000; ++trial) {
    Vector6d a, b;
    for (int i = 0; i < 6; ++i) a(i) = draw(), b(i) = draw();
    if (trial % 3 == 1) a.head<3>().setZero();
    const double expected = a.dot(b), actual = dotAsEigen(a, b.data());
    ASSERT_EQ(std::memcmp(&actual, &expected, sizeof(double)), 0) << trial;
  }
}

}  // namespace
}  // namespace cfmpc

// detail::coriolisMatrix, written entry by entry in scalars, against the Eigen form it replaced, bit for bit:
// the derivatives, hence every scenario figure, rest on the two rounding alike. The reference below is that
// Eigen form, kept verbatim.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "cfmpc/dynamics/detail/rnea_derivatives_backward.hpp"

namespace cfmpc {
namespace {

void referenceCoriolisMatrix(const Inertia& I, const Vector6d& velocity, const Vector6d& momentum, Matrix6d& B) {
  const Eigen::Vector3d w = velocity.tail<3>();
  const Eigen::Vector3d c = I.com, c_dot = pointVelocityOf(velocity, I.com);
  Eigen::Matrix3d A;
  for (int j = 0; j < 3; ++j) A.col(j) = w.cross(I.rotational_inertia.col(j));
  Eigen::Matrix3d bottom_right = A + A.transpose() - I.mass * (c * c_dot.transpose() + c_dot * c.transpose());
  bottom_right.diagonal().array() += 2.0 * I.mass * c_dot.dot(c);
  bottom_right -= skew(momentum.tail<3>());
  const Eigen::Matrix3d mCdot = skew(I.mass * c_dot), F = skew(momentum.head<3>());
  B.topLeftCorner<3, 3>().setZero();
  B.topRightCorner<3, 3>() = -0.5 * (mCdot + F);
  B.bottomLeftCorner<3, 3>() = 0.5 * (mCdot - F);
  B.bottomRightCorner<3, 3>() = 0.5 * bottom_right;
}

TEST(CoriolisMatrix, IsTheEigenFormBitForBit) {
  std::mt19937 rng(51);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0), exponent(-3.0, 2.0);
  const auto draw = [&] { return mantissa(rng) * std::pow(10.0, exponent(rng)); };
  for (int trial = 0; trial < 2000; ++trial) {
    Inertia I;
    I.mass = std::abs(draw());
    I.com = Eigen::Vector3d(draw(), draw(), draw());
    Eigen::Matrix3d R;
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) R(i, j) = draw();
    I.rotational_inertia = R * R.transpose();  // symmetric, as a world inertia is
    Vector6d velocity, momentum;
    for (int i = 0; i < 6; ++i) velocity(i) = draw(), momentum(i) = draw();
    if (trial % 4 == 1) velocity.setZero();            // a link at rest: zeros everywhere, signs of zero show
    if (trial % 4 == 2) velocity.head<3>().setZero(), momentum.tail<3>().setZero();
    if (trial % 7 == 3) I.com.setZero();
    Matrix6d expected = Matrix6d::Constant(3.0), actual = Matrix6d::Constant(-3.0);
    referenceCoriolisMatrix(I, velocity, momentum, expected);
    detail::coriolisMatrix(I, velocity, momentum, actual);
    ASSERT_EQ(std::memcmp(actual.data(), expected.data(), sizeof(double) * 36), 0) << "trial " << trial << "\n"
                                                                                   << actual << "\n\n" << expected;
  }
}

Vector6d referenceInertiaTimes(const Inertia& I, const Vector6d& motion) {
  Vector6d out;
  out.head<3>() = I.mass * (motion.head<3>() - I.com.cross(motion.tail<3>()));
  out.tail<3>() = I.rotational_inertia * motion.tail<3>() + I.com.cross(out.head<3>());
  return out;
}

TEST(InertiaTimes, IsTheEigenFormBitForBit) {
  std::mt19937 rng(52);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0), exponent(-3.0, 2.0);
  const auto draw = [&] { return mantissa(rng) * std::pow(10.0, exponent(rng)); };
  for (int trial = 0; trial < 20000; ++trial) {
    Inertia I;
    I.mass = std::abs(draw());
    I.com = Eigen::Vector3d(draw(), draw(), draw());
    Eigen::Matrix3d R;
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) R(i, j) = draw();
    I.rotational_inertia = R * R.transpose();
    Vector6d motion;
    for (int i = 0; i < 6; ++i) motion(i) = draw();
    if (trial % 4 == 1) motion.tail<3>().setZero();
    const Vector6d expected = referenceInertiaTimes(I, motion), actual = detail::inertiaTimes(I, motion);
    ASSERT_EQ(std::memcmp(actual.data(), expected.data(), sizeof(double) * 6), 0) << "trial " << trial;
  }
}

}  // namespace
}  // namespace cfmpc

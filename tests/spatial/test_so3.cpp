// SO(3) exp, log and the right Jacobians over the whole range of angles, including exactly 0 and
// exactly π, against Eigen's AngleAxis (an implementation nobody here wrote) and against central
// finite differences.
//
// Tolerances. exp and log are accurate to a few ε on entries of order one: 1e-14 leaves a margin of
// ~20. Central differences with step h err by h² |f'''| / 6 (≈ 1e-13 at h = 1e-6) plus rounding
// ≈ ε |f| / h; |f| ≤ π, so the tolerance is 1e-9 + 8 ε π / h (≈ 6e-9 at h = 1e-6), with a
// margin of ~8 on the rounding bound. Near π a step along the rotation axis must stay below
// π − θ (else log jumps to the other side), so h shrinks there and the bound grows with 1/h.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "cfmpc/spatial/so3.hpp"

namespace cfmpc {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kRotationTolerance = 1e-14;

double differenceTolerance(double h) { return 1e-9 + 8.0 * kEps * M_PI / h; }

const std::vector<double>& testAngles() {
  static const std::vector<double> angles = {0.0,      1e-12, 1e-9,   1e-5, 0.999e-2, 1.001e-2, 0.3,
                                             M_PI / 2, 2.0,   3.0,    M_PI - 1e-5, M_PI - 1e-9, M_PI};
  return angles;
}

std::vector<Eigen::Vector3d> randomAxes(unsigned seed, int count) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  std::vector<Eigen::Vector3d> axes = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
  while (static_cast<int>(axes.size()) < count) axes.push_back(Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized());
  return axes;
}

double maxAbs(const Eigen::Matrix3d& M) { return M.cwiseAbs().maxCoeff(); }

TEST(So3, ExpMatchesEigenAngleAxis) {
  for (const Eigen::Vector3d& axis : randomAxes(1, 10))
    for (double angle : testAngles()) {
      const Eigen::Matrix3d R = so3::exp(angle * axis);
      const Eigen::Matrix3d expected = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
      EXPECT_LT(maxAbs(R - expected), kRotationTolerance) << "angle " << angle << " axis " << axis.transpose();
    }
}

TEST(So3, ExpOfLogIsIdentityOnRandomRotations) {
  std::mt19937 rng(2);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Quaterniond quaternion(normal(rng), normal(rng), normal(rng), normal(rng));
    const Eigen::Matrix3d R = quaternion.normalized().toRotationMatrix();
    const Eigen::Vector3d w = so3::log(R);
    EXPECT_LE(w.norm(), M_PI + 1e-15);
    EXPECT_LT(maxAbs(so3::exp(w) - R), kRotationTolerance) << "rotation " << i;
    // Eigen's own logarithm, via the quaternion; its angle is in [0, π] as well.
    const Eigen::AngleAxisd angle_axis(R);
    EXPECT_LT((w - angle_axis.angle() * angle_axis.axis()).norm(), 1e-13) << "rotation " << i;
  }
}

TEST(So3, ExpOfLogIsIdentityAtSpecialAngles) {
  for (const Eigen::Vector3d& axis : randomAxes(3, 10))
    for (double angle : testAngles()) {
      const Eigen::Matrix3d R = so3::exp(angle * axis);
      const Eigen::Vector3d w = so3::log(R);
      EXPECT_LT(maxAbs(so3::exp(w) - R), kRotationTolerance) << "angle " << angle;
      if (angle < M_PI) {
        // Below π the rotation vector itself is unique.
        EXPECT_LT((w - angle * axis).cwiseAbs().maxCoeff(), kRotationTolerance)
            << "angle " << angle << " axis " << axis.transpose() << " log " << w.transpose();
      } else {
        // At π, ±π a are both logarithms.
        EXPECT_NEAR(w.norm(), M_PI, 1e-14);
        EXPECT_NEAR(std::abs(w.normalized().dot(axis)), 1.0, 1e-14);
      }
    }
}

TEST(So3, LogAtExactlyPiAndExactlyIdentity) {
  for (const Eigen::Vector3d& axis : randomAxes(4, 10)) {
    // Exactly symmetric: R = 2 a aᵀ − I, a half turn; the antisymmetric part gives no sign at all.
    const Eigen::Matrix3d R = 2.0 * axis * axis.transpose() - Eigen::Matrix3d::Identity();
    const Eigen::Vector3d w = so3::log(R);
    EXPECT_NEAR(w.norm(), M_PI, 1e-14);
    EXPECT_NEAR(std::abs(w.normalized().dot(axis)), 1.0, 1e-14);
    EXPECT_LT(maxAbs(so3::exp(w) - R), kRotationTolerance);
  }
  EXPECT_EQ(so3::log(Eigen::Matrix3d::Identity()), Eigen::Vector3d::Zero());
  EXPECT_EQ(so3::exp(Eigen::Vector3d::Zero()), Eigen::Matrix3d::Identity());
  EXPECT_EQ(so3::inverseRightJacobian(Eigen::Vector3d::Zero()), Eigen::Matrix3d::Identity());
  EXPECT_EQ(so3::rightJacobian(Eigen::Vector3d::Zero()), Eigen::Matrix3d::Identity());
}

// log(R exp(δ)) ≈ log(R) + Jr⁻¹(log R) δ, differentiated along the axis a of R and two directions
// orthogonal to it. Orthogonal steps never reach π (they turn cos(θ/2) into cos(θ/2) cos(h/2)),
// so only the axial step is shortened near π. Exactly π is left out: log is discontinuous there.
TEST(So3, InverseRightJacobianMatchesCentralDifferencesOfLog) {
  for (const Eigen::Vector3d& axis : randomAxes(5, 8))
    for (double angle : testAngles()) {
      if (angle == M_PI) continue;
      const Eigen::Matrix3d R = so3::exp(angle * axis);
      const Eigen::Vector3d w = so3::log(R);
      const Eigen::Matrix3d Jinv = so3::inverseRightJacobian(w);
      Eigen::Matrix3d directions;
      directions.col(0) = axis;
      directions.col(1) = axis.unitOrthogonal();
      directions.col(2) = axis.cross(directions.col(1));
      for (int k = 0; k < 3; ++k) {
        const double h = k == 0 ? std::min(1e-6, 0.5 * (M_PI - angle)) : 1e-6;
        const Eigen::Vector3d d = directions.col(k);
        const Eigen::Vector3d numeric = (so3::log(R * so3::exp(h * d)) - so3::log(R * so3::exp(-h * d))) / (2.0 * h);
        EXPECT_LT((Jinv * d - numeric).cwiseAbs().maxCoeff(), differenceTolerance(h))
            << "angle " << angle << " axis " << axis.transpose() << " direction " << k << ": analytic "
            << (Jinv * d).transpose() << " numeric " << numeric.transpose();
      }
    }
}

// exp(ω + δ) ≈ exp(ω) exp(Jr(ω) δ); exp is smooth everywhere, so the steps need no care near π.
TEST(So3, RightJacobianMatchesCentralDifferencesOfExp) {
  const double h = 1e-6;
  for (const Eigen::Vector3d& axis : randomAxes(6, 8))
    for (double angle : testAngles()) {
      const Eigen::Vector3d w = angle * axis;
      const Eigen::Matrix3d R = so3::exp(w);
      const Eigen::Matrix3d J = so3::rightJacobian(w);
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d d = Eigen::Vector3d::Unit(k);
        const Eigen::Vector3d numeric =
            (so3::log(R.transpose() * so3::exp(w + h * d)) - so3::log(R.transpose() * so3::exp(w - h * d))) / (2.0 * h);
        EXPECT_LT((J * d - numeric).cwiseAbs().maxCoeff(), differenceTolerance(h)) << "angle " << angle << " column " << k;
      }
    }
}

TEST(So3, RightJacobianTimesInverseIsIdentity) {
  for (const Eigen::Vector3d& axis : randomAxes(7, 8))
    for (double angle : testAngles()) {
      const Eigen::Vector3d w = angle * axis;
      EXPECT_LT(maxAbs(so3::rightJacobian(w) * so3::inverseRightJacobian(w) - Eigen::Matrix3d::Identity()), 1e-14)
          << "angle " << angle;
    }
}

// The coefficient d of [ω]×² in Jr⁻¹ is continuous across the switch to its series at θ = 1e-2
// and equals 1/π² at θ = π (cot(π/2) = 0).
TEST(So3, InverseRightJacobianCoefficientAtTheSeriesSwitchAndAtPi) {
  const auto coefficient = [](double angle) {
    const Eigen::Vector3d w = angle * Eigen::Vector3d::UnitX();
    // For ω = θ x: [ω]×² = θ² (x xᵀ − I), so entry (1, 1) of Jr⁻¹ is 1 − d θ².
    return (1.0 - so3::inverseRightJacobian(w)(1, 1)) / (angle * angle);
  };
  // 1 − d θ² at θ = 1e-2 cancels to 8e-6, so d is read to ≈ ε / 8e-6 · d ≈ 3e-12.
  EXPECT_NEAR(coefficient(1e-2 * (1 - 1e-12)), coefficient(1e-2 * (1 + 1e-12)), 3e-11);
  EXPECT_NEAR(coefficient(M_PI), 1.0 / (M_PI * M_PI), 1e-15);
}

}  // namespace
}  // namespace cfmpc

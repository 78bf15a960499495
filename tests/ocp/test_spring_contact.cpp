// The spring contact of paper eqs. (5)–(9), two-sided as published and one-sided
// (ocp/spring_contact.hpp): the force it promises at the fed-back point, its shape away from it,
// and the slope φ'(δ) that scales ∂λ/∂q = −φ' K J, against central differences.

#include <gtest/gtest.h>

#include <cmath>

#include "cfmpc/ocp/spring_contact.hpp"

namespace cfmpc {
namespace {

const Transform kLink{Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(),
                      Eigen::Vector3d(0.3, -0.1, 0.5)};
const ContactFeedback kFeedback{3, Eigen::Vector3d(0.31, -0.05, 0.52), Eigen::Vector3d(-4.0, 9.0, 6.0)};
constexpr double kStiffness = 3500.0;

// Both forms give back λ̃ at r̃ (the paper's "when r_c = r̃, λ = λ̃"), to rounding.
TEST(SpringContact, PromisesTheFedBackForceAtTheFedBackPoint) {
  for (const double smoothing : {0.0, 0.5, 5.0, 50.0}) {
    const SpringContact c = SpringContact::fromFeedback(kFeedback, kLink, kStiffness, smoothing);
    EXPECT_EQ(c.oneSided(), smoothing > 0.0);
    EXPECT_LT((c.force(kFeedback.point) - kFeedback.force).norm(), 1e-12 * kFeedback.force.norm()) << smoothing;
    EXPECT_TRUE(c.point_in_link.isApprox(kLink.inverse().act(kFeedback.point), 1e-14));
  }
}

// The paper's spring is linear in r_c and pulls once the link has left; the one-sided spring pushes
// only, tends to it deep in contact and to zero away from it, and is k_env s / 2 where the paper's
// spring is relaxed (δ = 0).
TEST(SpringContact, OneSidedSpringPushesAndNeverPulls) {
  const double smoothing = 2.0, s = smoothing / kStiffness;
  const SpringContact paper = SpringContact::fromFeedback(kFeedback, kLink, kStiffness);
  const SpringContact one = SpringContact::fromFeedback(kFeedback, kLink, kStiffness, smoothing);
  const Eigen::Vector3d n = kFeedback.force.normalized();
  EXPECT_TRUE(one.normal().isApprox(n, 1e-14));
  const Eigen::Vector3d relaxed = one.environment_point;  // δ = 0
  EXPECT_NEAR(one.depth(relaxed), 0.0, 1e-15);
  EXPECT_NEAR(one.force(relaxed).norm(), 0.5 * smoothing, 1e-12);
  for (const double depth : {-100.0, -10.0, -1.0, 0.0, 1.0, 10.0, 100.0}) {
    const Eigen::Vector3d r = relaxed - depth * s * n;  // δ = depth · s
    const Eigen::Vector3d f = one.force(r);
    EXPECT_NEAR(f.cross(n).norm(), 0.0, 1e-12);  // along n
    EXPECT_GT(f.dot(n), 0.0);                    // pushes
    const double phi = 0.5 * (depth + std::hypot(depth, 1.0)) * s;
    EXPECT_NEAR(f.dot(n), kStiffness * phi, 1e-12 * (1.0 + kStiffness * phi));
  }
  // 100 s deep the two agree to k s²/(4δ) = k s/400, whose next term, −k s⁴/(16δ³), is 1.25e-7 N.
  const Eigen::Vector3d deep = one.environment_point - 100.0 * s * n;
  EXPECT_NEAR(one.force(deep).dot(n) - kStiffness * 100.0 * s, kStiffness * s / 400.0, 2e-7);
  const Eigen::Vector3d out = one.environment_point + 100.0 * s * n;
  EXPECT_LT(one.force(out).norm(), 0.0025 * smoothing);
  EXPECT_LT(paper.force(out + 0.01 * n).dot(n), 0.0);  // the paper's pulls
  // Sliding in the contact plane changes neither.
  const Eigen::Vector3d tangent = n.unitOrthogonal();
  EXPECT_LT((one.force(kFeedback.point + 0.1 * tangent) - kFeedback.force).norm(), 1e-12 * kFeedback.force.norm());
}

// d‖λ‖/dδ = k_env φ'(δ): forceSlope against a central difference (h = 1e-3 s; the ramp's third
// derivative is ≈ 1/s², so the error is ≈ h²/6 ≈ 2e-7).
TEST(SpringContact, ForceSlopeIsTheRampDerivative) {
  const double smoothing = 2.0, s = smoothing / kStiffness, h = 1e-3 * s;
  const SpringContact one = SpringContact::fromFeedback(kFeedback, kLink, kStiffness, smoothing);
  const Eigen::Vector3d n = one.normal();
  for (const double depth : {-5.0, -1.0, -0.3, 0.0, 0.3, 1.0, 5.0}) {
    const Eigen::Vector3d r = one.environment_point - depth * s * n;
    const double numeric = (one.force(r - h * n).dot(n) - one.force(r + h * n).dot(n)) / (2.0 * h * kStiffness);
    EXPECT_NEAR(one.forceSlope(r), numeric, 1e-6) << "δ/s = " << depth;
    EXPECT_GT(one.forceSlope(r), 0.0);
    EXPECT_LT(one.forceSlope(r), 1.0);
  }
  const SpringContact paper = SpringContact::fromFeedback(kFeedback, kLink, kStiffness);
  EXPECT_EQ(paper.forceSlope(kFeedback.point), 1.0);
}

}  // namespace
}  // namespace cfmpc

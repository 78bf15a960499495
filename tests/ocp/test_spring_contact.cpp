// The spring contact of paper eqs. (5)–(9), two-sided as published, one-sided and with friction
// (ocp/spring_contact.hpp): the force it promises at the fed-back point, its shape away from it,
// and the slope φ'(δ) that scales ∂λ/∂q = −φ' K J and the friction form's ∂λ/∂r_c, against central
// differences.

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

// The friction form (spring_contact.hpp): a normal 30° off λ̃ and μ = 1, so λ̃ lies at 58 % of the
// cone (tan 30° / 1), stuck.
const Eigen::Vector3d kNormal =
    Eigen::AngleAxisd(0.5236, kFeedback.force.unitOrthogonal()).toRotationMatrix() * kFeedback.force.normalized();
constexpr double kSmoothingForce = 1.0, kTangentialStiffness = 2000.0;

SpringContact frictional(double mu, const ContactFeedback& feedback = kFeedback) {
  return SpringContact::withFriction(feedback, kLink, kNormal, kStiffness, kSmoothingForce, kTangentialStiffness, mu, 0.9);
}

TEST(SpringContactFriction, PromisesTheFedBackForceAtTheFedBackPoint) {
  for (const double mu : {0.2, 0.5, 1.0, 3.0}) {
    const SpringContact c = frictional(mu);
    EXPECT_TRUE(c.frictional());
    EXPECT_TRUE(c.normal().isApprox(kNormal, 1e-14));
    EXPECT_LT((c.force(kFeedback.point) - kFeedback.force).norm(), 1e-12 * kFeedback.force.norm()) << mu;
    // A force beyond 0.9 of the model's cone (tan 30° = 0.577 > 0.9 μ for μ = 0.2, 0.5) raises the
    // spring's μ to put it at 0.9 of the cone; inside it μ stays.
    const double ratio = std::tan(0.5236);
    EXPECT_NEAR(c.friction_coefficient, std::max(mu, ratio / 0.9), 1e-4) << mu;
  }
}

// Stuck: a small tangential motion u from r̃ (here with r̃'s tangential force 0, the feedback along
// the normal) is resisted by k_t u; sliding: however far the point is dragged, |λ_t| stays below
// μ λ_n and tends to it.
TEST(SpringContactFriction, SticksBelowTheConeAndSlidesAtItsEdge) {
  const double mu = 0.5;
  const ContactFeedback along_normal{3, kFeedback.point, 12.0 * kNormal};
  const SpringContact c = frictional(mu, along_normal);
  const Eigen::Vector3d t = kNormal.unitOrthogonal();
  const Eigen::Vector3d small = c.force(along_normal.point + 1e-5 * t);
  EXPECT_NEAR(small.dot(t), -kTangentialStiffness * 1e-5, 1e-4 * kTangentialStiffness * 1e-5);
  EXPECT_NEAR(small.dot(kNormal), 12.0, 1e-9);
  double previous = 0.0;
  for (const double u : {1e-3, 3e-3, 1e-2, 3e-2, 0.1, 1.0}) {
    const Eigen::Vector3d f = c.force(along_normal.point + u * t);
    const double normal_force = f.dot(kNormal), tangential = (f - normal_force * kNormal).norm();
    EXPECT_NEAR(normal_force, 12.0, 1e-9) << u;
    EXPECT_LT(tangential, mu * normal_force) << u;
    EXPECT_GT(tangential, previous) << u;
    previous = tangential;
  }
  EXPECT_GT(previous, 0.9999 * mu * 12.0);  // 1 m: |f_s| = 333 c, |λ_t| = c (1 − 4.5e-6)
}

// ∂λ/∂r_c against central differences of λ (h = 1e-7 m: the saturation's third derivative is
// ≈ k_t / (c/k_t)² ≈ 1e10 N/m³ at the cone edge, so truncation h² ∂³λ / 6 ≈ 2e-5 N/m, and rounding
// ε |λ| / h ≈ 2e-8 N/m, both well under 1e-6 k_env), stuck, at the cone's edge (|f_s| = c), sliding
// (|f_s| = 10 c), each deep in contact and in the one-sided ramp's tail.
TEST(SpringContactFriction, ForceGradientMatchesCentralDifferences) {
  const SpringContact c = frictional(0.8);
  const Eigen::Vector3d t = kNormal.unitOrthogonal(), b = kNormal.cross(t);
  const double h = 1e-7;
  for (const double depth : {-3e-4, 0.0, 1e-3, 5e-3}) {           // δ [m]: the ramp's tail to deep
    for (const double stuck_over_cone : {0.0, 0.3, 1.0, 10.0}) {  // |f_s| / c: stuck to sliding
      Eigen::Vector3d r = c.environment_point - depth * kNormal;  // f_s = 0 here
      const double cone = c.friction_coefficient * c.force(r).dot(kNormal);
      r -= (stuck_over_cone * cone / kTangentialStiffness) * (0.6 * t + 0.8 * b);
      const Eigen::Matrix3d analytic = c.forceGradient(r);
      Eigen::Matrix3d numeric;
      for (int j = 0; j < 3; ++j) {
        const Eigen::Vector3d e = Eigen::Vector3d::Unit(j) * h;
        numeric.col(j) = (c.force(r + e) - c.force(r - e)) / (2.0 * h);
      }
      EXPECT_LT((analytic - numeric).cwiseAbs().maxCoeff(), 1e-6 * kStiffness)
          << "depth " << depth << ", |f_s|/c " << stuck_over_cone << "\n" << analytic << "\n" << numeric;
      // And the point is where it was meant to be on the cone.
      const Eigen::Vector3d f = c.force(r);
      const double normal_force = f.dot(kNormal);
      const double tangential = (f - normal_force * kNormal).norm();
      EXPECT_NEAR(tangential, cone * stuck_over_cone / std::sqrt(1.0 + stuck_over_cone * stuck_over_cone),
                  1e-9 * (1.0 + cone));
    }
  }
  // Without friction the gradient is the paper's −K, or −φ' K one-sided.
  const SpringContact paper = SpringContact::fromFeedback(kFeedback, kLink, kStiffness);
  EXPECT_TRUE(paper.forceGradient(kFeedback.point).isApprox(-paper.stiffness, 1e-15));
  EXPECT_FALSE(paper.frictional());
}

}  // namespace
}  // namespace cfmpc

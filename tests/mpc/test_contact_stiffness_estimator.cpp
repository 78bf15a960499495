// The online contact-stiffness estimate (mpc/contact_stiffness_estimator.hpp) on samples of known
// springs: c = (ε² c₀ − Σ δd δf)/(ε² + Σ δf²) in closed form, a rigid contact at the upper bound,
// no evidence at the prior, and force noise biasing towards stiff, never soft.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "cfmpc/mpc/contact_stiffness_estimator.hpp"

namespace cfmpc {
namespace {

const Eigen::Vector3d kNormal = Eigen::Vector3d(1.0, -2.0, 2.0) / 3.0;

// Samples of a spring f = k (s − d) along n: the anchor at depth coordinate d, the force k (s − d) n.
void press(ContactStiffnessEstimator& e, double k, double surface, double from, double to, int samples) {
  for (int i = 0; i < samples; ++i) {
    const double d = from + (to - from) * i / (samples - 1);
    e.add(d * kNormal + Eigen::Vector3d(0.2, 0.1, 0.0).cross(kNormal), k * (surface - d) * kNormal);
  }
}

TEST(ContactStiffnessEstimator, RecoversASpringAndWeighsThePriorByItsForce) {
  ContactStiffnessEstimator e;
  e.restart(Eigen::Vector3d(0.01, 0.0, 0.1), kNormal);
  press(e, 2.0e4, 0.3, 0.3, 0.299, 101);  // 0 → 20 N over 1 mm
  EXPECT_EQ(e.samples(), 101);
  // A vanishing prior: the regression alone, exact for an exact spring.
  EXPECT_NEAR(e.stiffness(3500.0, 1e-9, 1.0, 1e9), 2.0e4, 2.0e4 * 1e-9);
  // ε = 5 N against Σ δf² = 20² · 101 · (102/12/100) ≈ 3434 N²: the closed form.
  const double sum_ff = 20.0 * 20.0 * 101.0 * 102.0 / (12.0 * 100.0), sum_df = -sum_ff / 2.0e4;
  const double c = (25.0 / 3500.0 - sum_df) / (25.0 + sum_ff);
  EXPECT_NEAR(e.compliance(3500.0, 5.0), c, 1e-12 * c);
  EXPECT_NEAR(e.stiffness(3500.0, 5.0, 3500.0, 1e9), 1.0 / c, 1e-6 / c);
  // The clamp.
  EXPECT_EQ(e.stiffness(3500.0, 1e-9, 3500.0, 1.5e4), 1.5e4);
  EXPECT_EQ(e.stiffness(3500.0, 1e-9, 3.0e4, 1e9), 3.0e4);
}

TEST(ContactStiffnessEstimator, RigidContactReachesTheUpperBoundAndNoEvidenceKeepsThePrior) {
  ContactStiffnessEstimator rigid;
  rigid.restart(Eigen::Vector3d::Zero(), kNormal);
  press(rigid, 1.0e9, 0.0, 0.0, -4.0e-8, 20);  // 0 → 40 N, 40 nm of travel
  EXPECT_EQ(rigid.stiffness(3500.0, 5.0, 3500.0, 3.0e4), 3.0e4);

  ContactStiffnessEstimator still;
  still.restart(Eigen::Vector3d::Zero(), kNormal);
  for (int i = 0; i < 50; ++i) still.add(Eigen::Vector3d::Zero(), 12.0 * kNormal);  // no force variation
  EXPECT_NEAR(still.stiffness(3500.0, 5.0, 1000.0, 3.0e4), 3500.0, 1e-9);
  ContactStiffnessEstimator none;
  none.restart(Eigen::Vector3d::Zero(), kNormal);
  EXPECT_NEAR(none.stiffness(3500.0, 5.0, 1000.0, 3.0e4), 3500.0, 1e-9);
}

// Force noise σ on a soft spring inflates Σ δf² and not Σ δd δf on average: c shrinks by about
// var(f)/(var(f) + σ²), the estimate errs stiff. 2 N per axis (MCP-EP's two-contact figure, 1.15 N
// per axis, rounded up) on a 0 → 20 N press of 2000 samples: var(f) = 33 N², so ≈ 11 % stiffer.
TEST(ContactStiffnessEstimator, ForceNoiseErrsTowardsStiff) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 2.0);
  ContactStiffnessEstimator e;
  e.restart(Eigen::Vector3d::Zero(), kNormal);
  const double k = 1.0e3;
  for (int i = 0; i < 2000; ++i) {
    const double d = -0.02 * i / 1999.0;
    e.add(d * kNormal, -k * d * kNormal + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  const double estimate = e.stiffness(3500.0, 5.0, 1.0, 1e9);
  EXPECT_GT(estimate, k);
  EXPECT_LT(estimate, 1.2 * k);
}

}  // namespace
}  // namespace cfmpc

namespace cfmpc {
namespace {

// A hand pushing the link away: the force grows while the point retreats (d grows along n). No
// spring does that; the estimate falls back to the lowest bound (k_env), never to "rigid".
TEST(ContactStiffnessEstimator, APushingEnvironmentFallsBackToTheLowestBound) {
  ContactStiffnessEstimator e;
  e.restart(Eigen::Vector3d::Zero(), kNormal);
  for (int i = 0; i < 100; ++i) e.add(1e-4 * i * kNormal, 0.2 * i * kNormal);  // 0 → 20 N over 1 cm of retreat
  EXPECT_LT(e.compliance(3500.0, 5.0), 0.0);
  EXPECT_EQ(e.stiffness(3500.0, 5.0, 3500.0, 3.0e4), 3500.0);
}

}  // namespace
}  // namespace cfmpc

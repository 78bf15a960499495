// The second arm, models/iiwa14.urdf (KUKA LBR iiwa 14 R820): it loads as a 7-joint chain with the
// data sheet's limits, its flange where the data sheet puts it, a positive definite mass matrix, and
// the gravity torques of iiwa14.md §5 computed by hand from its masses and COMs.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/urdf.hpp"

namespace cfmpc {
namespace {

const std::string kIiwa = CFMPC_MODEL_DIR "/iiwa14.urdf";

TEST(UrdfIiwa14, ChainLimitsAndFrames) {
  const Model model = loadUrdf(kIiwa);
  ASSERT_EQ(model.nq(), 7);
  EXPECT_EQ(model.link(0).name, "world");
  for (int k = 1; k <= 7; ++k) EXPECT_EQ(model.link(k).name, "iiwa_link_" + std::to_string(k));
  EXPECT_EQ(model.frame(model.frameIndex("iiwa_flange")).link, 7);
  EXPECT_EQ(model.frame(model.frameIndex("iiwa_link_0")).link, 0);
  const Eigen::VectorXd effort = (Eigen::VectorXd(7) << 320, 320, 176, 176, 110, 40, 40).finished();
  EXPECT_TRUE(model.effortLimit().isApprox(effort));
  const double deg = M_PI / 180.0;
  const double position[7] = {170, 120, 170, 120, 170, 120, 175};
  const double velocity[7] = {85, 85, 100, 75, 130, 135, 135};
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(model.positionUpper()(i), position[i] * deg, 1e-8) << "joint " << i + 1;
    EXPECT_NEAR(model.positionLower()(i), -position[i] * deg, 1e-8) << "joint " << i + 1;
    EXPECT_NEAR(model.velocityLimit()(i), velocity[i] * deg, 1e-8) << "joint " << i + 1;
  }
  for (int k = 1; k <= 7; ++k) EXPECT_FALSE(model.link(k).collision_shapes.empty()) << "link " << k;
  double mass = 0.0;
  for (int k = 1; k <= 7; ++k) mass += model.link(k).inertia.mass;
  EXPECT_NEAR(mass, 25.61, 1e-9);  // iiwa14.md §3
}

// iiwa14.md §1: the flange 1.306 m up at q = 0; q2 = +90° lays the arm along +x (axis 2 is +y).
TEST(UrdfIiwa14, FlangePositionsFromTheDataSheet) {
  const Model model = loadUrdf(kIiwa);
  Data data(model);
  const int flange = model.frameIndex("iiwa_flange");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  forwardKinematics(model, data, q);
  EXPECT_LT((framePlacement(model, data, flange).translation - Eigen::Vector3d(0, 0, 1.306)).norm(), 1e-12);
  q(1) = M_PI / 2;
  forwardKinematics(model, data, q);
  EXPECT_LT((framePlacement(model, data, flange).translation - Eigen::Vector3d(0.946, 0, 0.36)).norm(), 1e-12);
}

TEST(UrdfIiwa14, MassMatrixPositiveDefinite) {
  const Model model = loadUrdf(kIiwa);
  Data data(model);
  std::mt19937 rng(7);
  for (int s = 0; s < 100; ++s) {
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) {
      std::uniform_real_distribution<double> u(model.positionLower()(i), model.positionUpper()(i));
      q(i) = u(rng);
    }
    const Eigen::MatrixXd M = crba(model, data, q);
    EXPECT_LT((M - M.transpose()).norm(), 1e-12);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 1e-4) << "sample " << s;
  }
}

// iiwa14.md §5: by hand, g2 = −9.81 Σ m_i (z_i − 0.36) over links 2–7 and g4 = 9.81 Σ m_i (z_i − 0.78)
// over links 4–7 with the arm horizontal (q2 = 90°), z_i the COM heights at q = 0. At q = 0 only the
// COMs' x offsets (0.3 mm, 0.1 mm) act.
TEST(UrdfIiwa14, GravityTorquesByHand) {
  const Model model = loadUrdf(kIiwa);
  Data data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  EXPECT_LT(gravityTorque(model, data, q).norm(), 0.05);
  q(1) = M_PI / 2;
  const Eigen::VectorXd g = gravityTorque(model, data, q);
  EXPECT_NEAR(g(1), -80.58, 0.01);
  EXPECT_NEAR(g(3), 24.22, 0.01);
}

}  // namespace
}  // namespace cfmpc

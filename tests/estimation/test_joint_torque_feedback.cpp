// The joint torque feedback (estimation/joint_torque_feedback.hpp): a constant loss between drive and
// sensor is learned as the low-pass's step response, exactly; the limit bounds it; a bad reading
// changes nothing; bad settings name themselves. In closed loop on the built-in plant with the LWR's
// joint damping, the link side then receives the command: τ_J follows u to within the damping's
// change over a period and the low-pass.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/estimation/joint_torque_feedback.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/sim/rigid_body_plant.hpp"

namespace cfmpc {
namespace {

TEST(JointTorqueFeedback, LearnsAConstantLossAsTheLowPassStepResponse) {
  JointTorqueFeedbackSettings s;
  s.time_constant = 0.004;
  s.sample_period = 1e-3;
  JointTorqueFeedback f(3, s);
  const Eigen::Vector3d applied(1.0, -2.0, 0.5), loss(0.3, -0.4, 5.0);
  const double a = 1.0 - std::exp(-0.25);
  for (int k = 1; k <= 40; ++k) {
    ASSERT_TRUE(f.update(applied, applied - loss));
    const double share = 1.0 - std::pow(1.0 - a, k);
    EXPECT_NEAR(f.compensation()(0), 0.3 * share, 1e-12) << k;
    EXPECT_NEAR(f.compensation()(1), -0.4 * share, 1e-12) << k;
    EXPECT_NEAR(f.compensation()(2), std::min(5.0 * share, s.limit), 1e-12) << k;  // the limit, 2 N m
  }
  const Eigen::Vector3d before = f.compensation();
  EXPECT_FALSE(f.update(Eigen::Vector3d(std::nan(""), 0, 0), applied));
  EXPECT_FALSE(f.update(Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()));
  EXPECT_EQ(f.compensation(), before);
  f.reset();
  EXPECT_EQ(f.compensation(), Eigen::Vector3d::Zero());
}

TEST(JointTorqueFeedback, BadSettingsNameThemselves) {
  const auto message = [](int n, JointTorqueFeedbackSettings s) {
    try {
      JointTorqueFeedback f(n, s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  JointTorqueFeedbackSettings s;
  s.limit = 0.0;
  EXPECT_NE(message(7, s).find("limit [N m] = 0"), std::string::npos) << message(7, s);
  s = {};
  s.time_constant = -1.0;
  EXPECT_NE(message(7, s).find("time_constant = -1"), std::string::npos) << message(7, s);
  EXPECT_NE(message(0, {}).find("nv = 0"), std::string::npos);
}

// The LWR with 0.5 N m s/rad on every joint, held by a PD and swung: without the feedback the link
// side misses d q̇ (1.5 N m here); with it τ_J is the command to a twentieth of that. What remains is
// the loss's change over the lag, about (τ_l + Δ) d q̈: the light wrist is swung gently, since at
// 400 rad/s² that alone is 0.6 N m.
TEST(JointTorqueFeedback, TheLinkSideReceivesTheCommandThroughTheJointsDamping) {
  const Model model = loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf");
  PlantSettings settings;
  settings.model_errors.joint_damping = Eigen::VectorXd::Constant(7, 0.5);
  const Eigen::VectorXd q0 = (Eigen::VectorXd(7) << 0.0, -0.4, 0.0, 1.4, 0.0, -0.6, 0.0).finished();
  double worst[2] = {0.0, 0.0}, square[2] = {0.0, 0.0};
  for (int with = 0; with < 2; ++with) {
    RigidBodyPlant plant(model, settings, JointStops{});
    plant.reset(q0, Eigen::VectorXd::Zero(7));
    JointTorqueFeedback feedback(7, {});
    Data data(model);
    for (int k = 0; k < 2000; ++k) {
      const double t = 1e-3 * k;
      // Gravity, a joint PD about q0 (scaled by M: 10 rad/s, critically damped) and a swing.
      Eigen::VectorXd u = gravityTorque(model, data, plant.q());
      u += crba(model, data, plant.q()) * (100.0 * (q0 - plant.q()) - 20.0 * plant.v());
      for (int i = 0; i < 7; ++i) u(i) += std::sin(3.0 * t + i) * (i < 4 ? 5.0 : 0.02);
      const Eigen::VectorXd applied = with ? Eigen::VectorXd(u + feedback.compensation()) : u;
      const PlantReport& report = plant.step(applied, nullptr);
      ASSERT_EQ(report.status, PlantStatus::Ok);
      feedback.update(report.applied_torque, report.joint_torque);
      if (k >= 200) worst[with] = std::max(worst[with], (report.joint_torque - u).cwiseAbs().maxCoeff());
      if (k >= 200) square[with] += (report.joint_torque - u).squaredNorm() / 1800.0;
    }
  }
  std::printf("largest |τ_J − u|: %.4f N m without, %.4f N m with the feedback; RMS %.4f / %.4f N m\n", worst[0],
              worst[1], std::sqrt(square[0]), std::sqrt(square[1]));
  EXPECT_GT(worst[0], 0.1);
  EXPECT_LT(worst[1], 0.05 * worst[0]);
}

}  // namespace
}  // namespace cfmpc

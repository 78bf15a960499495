// The MuJoCo plant's link-side joint torque (PlantReport::joint_torque) with the joint model errors
// (viscous damping, armature, friction loss) is what cfmpc's nominal rigid-body dynamics see driving
// the links: through the momentum balance the momentum observer relies on
// (estimation/momentum_observer.hpp),
//     p(t1) − p(t0) = ∫ (τ_J + β) dt,    p = M(q) v,  β = Cᵀ(q, v) v − g(q)  (nominal model),
// over one control period of free motion under a constant command. The armature's rotor torque and
// the friction loss are on the motor side of the sensor: were they missing from τ_J (or τ_J the
// command) the balance would be off by A q̈ and F, far above the tolerance. On each arm
// (tests/support/arms.hpp).

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "cfmpc/dynamics/coriolis_transpose.hpp"
#include "cfmpc/dynamics/crba.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/mujoco/mujoco_plant.hpp"
#include "support/arms.hpp"

namespace cfmpc {
namespace {

using test::Arm;

const Eigen::VectorXd kPose = (Eigen::VectorXd(7) << 0.0, 0.5, 0.0, -1.2, 0.0, 0.6, 0.0).finished();
constexpr int kStates = 20;

struct Balance {
  Eigen::ArrayXd worst = Eigen::ArrayXd::Zero(7);           // max |(p1 − p0)/Δ − (τ_J + β̄)| [N m]
  Eigen::ArrayXd worst_command = Eigen::ArrayXd::Zero(7);   // the same with the command for τ_J
  Eigen::ArrayXd worst_damping_step = Eigen::ArrayXd::Zero(7);  // max h D |q̈| [N m], see below
  Eigen::ArrayXd least_armature = Eigen::ArrayXd::Constant(7, INFINITY);  // min A |q̈| [N m]
};

// kStates periods, each from its own state near kPose (away from the position limits) moving at
// 0.5–1.5 rad/s per joint (so that friction loss slides and never sticks in 1 ms), under
// g(q0) plus a random constant torque. Fixed seed.
Balance balance(const Arm& arm, const MujocoPlantSettings& settings) {
  const Model& model = *arm.model();
  Data data(model);
  MujocoPlant plant(model, arm.urdf, Environment(), {}, settings);
  std::mt19937 random(5);
  std::uniform_real_distribution<double> offset(-0.3, 0.3), speed(0.5, 1.5), torque(-10.0, 10.0);
  std::bernoulli_distribution sign;
  const double period = plant.controlPeriod(), h = period / settings.plant.sub_steps;
  Balance b;
  Eigen::VectorXd beta0(7), beta1(7), coriolis(7);
  for (int s = 0; s < kStates; ++s) {
    Eigen::VectorXd q0 = arm.carried(kPose), v0(7), command(7);
    for (int i = 0; i < 7; ++i) {
      q0(i) += offset(random);
      v0(i) = (sign(random) ? 1.0 : -1.0) * speed(random);
    }
    command = gravityTorque(model, data, q0);
    for (int i = 0; i < 7; ++i) command(i) += torque(random);
    plant.reset(q0, v0);
    const Eigen::VectorXd p0 = crba(model, data, q0) * v0;
    coriolisTransposeTimesVelocity(model, data, q0, v0, coriolis);
    beta0 = coriolis - gravityTorque(model, data, q0);
    const PlantStep& step = plant.step(command);
    EXPECT_EQ(step.status, PlantStatus::Ok);
    EXPECT_FALSE(step.report->any_torque_clamped);
    EXPECT_FALSE(step.report->any_beyond_limit);
    EXPECT_TRUE(step.contacts.empty());
    const Eigen::VectorXd q1 = step.q, v1 = step.v;
    EXPECT_TRUE((v1.array() * v0.array() > 0.0).all()) << "a joint stopped: friction loss may have stuck";
    const Eigen::VectorXd p1 = crba(model, data, q1) * v1;
    coriolisTransposeTimesVelocity(model, data, q1, v1, coriolis);
    beta1 = coriolis - gravityTorque(model, data, q1);
    const Eigen::VectorXd rate = (p1 - p0) / period, mean_beta = 0.5 * (beta0 + beta1);
    b.worst = b.worst.max((rate - step.report->joint_torque - mean_beta).cwiseAbs().array());
    b.worst_command = b.worst_command.max((rate - command - mean_beta).cwiseAbs().array());
    const Eigen::ArrayXd acceleration = ((v1 - v0) / period).cwiseAbs().array();
    if (settings.plant.model_errors.joint_damping.size())
      b.worst_damping_step = b.worst_damping_step.max(h * settings.plant.model_errors.joint_damping.array() * acceleration);
    if (settings.plant.model_errors.armature.size())
      b.least_armature = b.least_armature.min(settings.plant.model_errors.armature.array() * acceleration);
  }
  return b;
}

std::string show(const Eigen::ArrayXd& a) {
  std::string out;
  char buffer[32];
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    std::snprintf(buffer, sizeof buffer, "%.2e ", a(i));
    out += buffer;
  }
  return out;
}

class MujocoJointTorque : public ::testing::TestWithParam<Arm> {};

TEST_P(MujocoJointTorque, BalancesTheNominalMomentumWithJointModelErrors) {
  MujocoPlantSettings settings;
  settings.plant.model_errors.joint_damping = (Eigen::VectorXd(7) << 4.0, 4.0, 2.0, 2.0, 1.0, 1.0, 0.5).finished();
  settings.plant.model_errors.armature = (Eigen::VectorXd(7) << 0.4, 0.4, 0.2, 0.2, 0.1, 0.1, 0.05).finished();
  settings.plant.model_errors.friction_loss = (Eigen::VectorXd(7) << 1.5, 1.5, 1.0, 1.0, 0.5, 0.5, 0.3).finished();
  const Balance coarse = balance(GetParam(), settings);  // 10 sub-steps, h = 0.1 ms
  MujocoPlantSettings fine_settings = settings;
  fine_settings.plant.sub_steps = 100;             // h = 10 µs
  const Balance fine = balance(GetParam(), fine_settings);
  std::printf("momentum balance, worst per joint [N m]\n  h = 0.1 ms:          %s\n  h = 10 us:           %s\n"
              "  command for tau_J:   %s\n  h D |qdd| (h = 0.1 ms): %s\n  least A |qdd|:       %s\n",
              show(coarse.worst).c_str(), show(fine.worst).c_str(), show(coarse.worst_command).c_str(),
              show(coarse.worst_damping_step).c_str(), show(coarse.least_armature).c_str());
  // What is left of the balance is the integration's, all first order in MuJoCo's step h:
  //  - its Euler integrator takes the damping implicitly, −D (v + h q̈), while qfrc_passive (in τ_J)
  //    holds −D v: h D |q̈| per joint (and the armature's share A q̈ uses the explicit q̈ of the same
  //    step, off by A h D q̈ / (M + A) ≤ h D |q̈|);
  //  - the semi-implicit Euler momentum change differs from ∫ (τ + β) by O(h) per unit time;
  // besides the trapezoid on β at the period's ends, Δ²/12 |β̈|, which does not shrink with h.
  // So the residual must shrink about as h does: at h/10 below a fifth of it (1e-6 N m for the
  // trapezoid, ≈ 1e-6 s² × |β̈| ≲ 10 N m/s² / 12) and at h within 2 h D |q̈| plus the same O(h)
  // discretization, taken from the fine run as 10 × its residual.
  for (int i = 0; i < 7; ++i) {
    EXPECT_LE(fine.worst(i), 0.2 * coarse.worst(i) + 1e-6) << "joint " << i + 1;
    const double tolerance = 2.0 * coarse.worst_damping_step(i) + 10.0 * fine.worst(i) + 1e-6;
    EXPECT_LE(coarse.worst(i), tolerance) << "joint " << i + 1;
    // The check can fail: the command (without the friction loss, the damping and the armature's
    // share) is off the balance by far more than the tolerance.
    EXPECT_GT(coarse.worst_command(i), 10.0 * tolerance) << "joint " << i + 1;
  }
  // The armature's share alone, which a sensor on the motor side would add, is far above the fine
  // run's residual on every joint (and friction loss is at least 0.3 N m on every joint).
  EXPECT_GT((coarse.least_armature / (fine.worst + 1e-6)).minCoeff(), 10.0);
}

INSTANTIATE_TEST_SUITE_P(Arms, MujocoJointTorque, ::testing::ValuesIn(test::arms()), test::ArmName());

}  // namespace
}  // namespace cfmpc

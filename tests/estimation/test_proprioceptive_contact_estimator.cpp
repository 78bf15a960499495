// ProprioceptiveContactEstimator (estimation/proprioceptive_contact_estimator.hpp) on the LWR, fed
// exact readings of an arm at rest: the obstacle scenario's push on link 3, which the joint torques
// alone cannot size (only τ₂ feels it) and the base sensor does; the tare of a sensor offset; the
// refusal of readings it cannot use; bad settings.

#include "cfmpc/estimation/proprioceptive_contact_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/urdf.hpp"

namespace cfmpc {
namespace {

const Model& lwr() {
  static const Model model = loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf");
  return model;
}

// The obstacle scenario's configuration at the impact, and its push: 15 N into link 3 where the box
// meets it.
struct Push {
  Eigen::VectorXd q = (Eigen::VectorXd(7) << 0.0, -0.568, 0.0, 1.109, 0.0, -0.021, 0.0).finished();
  Eigen::Vector3d point, force;
};

Push obstaclePush() {
  Push p;
  Data data(lwr());
  forwardKinematics(lwr(), data, p.q);
  ContactParticleFilter probe(lwr());
  const Transform& X = data.link_placement[3];
  const SurfacePoint s = probe.surface(3).project(X.rotation.transpose() * (Eigen::Vector3d(0.2263, 0.0, 0.5442) - X.translation));
  p.point = X.act(s.point);
  p.force = -15.0 * (X.rotation * s.outward_normal);
  return p;
}

// What the sensors of an arm at rest read under `force` at `point` (zero force: free): τ_J = g − Jᵀf
// (M q̈ + C q̇ + g = τ_J + Jᵀf with q̈ = q̇ = 0) and the base's W_s = W_g + (f; r × f), plus an offset.
struct Readings {
  Eigen::VectorXd torque;
  Vector6d wrench;
};

Readings atRest(const Eigen::VectorXd& q, int link, const Eigen::Vector3d& point, const Eigen::Vector3d& force,
                const Vector6d& offset) {
  const Model& model = lwr();
  Data data(model);
  Readings r;
  r.torque = gravityTorque(model, data, q);
  forwardKinematics(model, data, q);
  Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, 7);
  pointJacobian(data, link, data.link_placement[static_cast<size_t>(link)].inverse().act(point), J);
  r.torque -= J.transpose() * force;
  r.wrench.setZero();
  for (int k = 0; k < model.numLinks(); ++k) {
    const Inertia& I = model.link(k).inertia;
    const Eigen::Vector3d weight = I.mass * model.gravity(), at = data.link_placement[static_cast<size_t>(k)].act(I.com);
    r.wrench.head<3>() += weight;
    r.wrench.tail<3>() += at.cross(weight);
  }
  r.wrench.head<3>() += force;
  r.wrench.tail<3>() += point.cross(force);
  r.wrench += offset;
  return r;
}

ProprioceptiveContactEstimatorSettings settings(bool base_sensor) {
  ProprioceptiveContactEstimatorSettings s;
  s.base_sensor = base_sensor;
  s.tare_time = 0.2;
  return s;
}

// Runs the estimator on 0.3 s free, then `duration` s of the push; the last feedback.
std::vector<ContactFeedback> run(ProprioceptiveContactEstimator& estimator, const Push& p, const Vector6d& offset,
                                 double duration = 0.5) {
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  const Readings free = atRest(p.q, 3, p.point, Eigen::Vector3d::Zero(), offset);
  const Readings pushed = atRest(p.q, 3, p.point, p.force, offset);
  const int free_samples = 300, samples = free_samples + static_cast<int>(std::lround(duration / 1e-3));
  Span<ContactFeedback> out;
  for (int i = 0; i < samples; ++i) {
    const Readings& r = i < free_samples ? free : pushed;
    out = estimator.update(ArmSensorReadings{1e-3 * i, p.q, v, r.torque, &r.wrench});
    if (i < free_samples) EXPECT_EQ(out.size(), 0u) << "a contact reported at " << 1e-3 * i << " s";
  }
  return std::vector<ContactFeedback>(out.begin(), out.end());
}

TEST(ProprioceptiveContactEstimator, TheBaseSensorSizesThePushTheJointTorquesCannot) {
  const Push p = obstaclePush();
  Vector6d offset;
  offset << 3.0, -2.0, 1.5, 0.3, -0.2, 0.1;  // the base sensor's own offset: the tare takes it out
  ProprioceptiveContactEstimator with_base(lwr(), settings(true));
  const std::vector<ContactFeedback> found = run(with_base, p, offset);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(found[0].force.norm(), 15.0, 0.05 * 15.0);
  EXPECT_LE((found[0].force - p.force).norm(), 0.05 * 15.0);
  // The residual tends to W_s − W_g, the offset as well as the push. The tare is its mean through the
  // lag over samples 50..200 (settled at 5/K_O = 50 ms, ended at 0.2 s): r_i = offset (1 − pole^i).
  double lagged = 0.0;
  for (int i = 50; i <= 200; ++i) lagged += (1.0 - std::pow(0.9, i)) / 151.0;
  EXPECT_LE((with_base.baseTare() - lagged * offset).norm(), 1e-9);

  ProprioceptiveContactEstimator joints_only(lwr(), settings(false));
  const std::vector<ContactFeedback> guessed = run(joints_only, p, offset);
  ASSERT_EQ(guessed.size(), 1u);
  std::printf("[ obstacle push, 15 N on link 3 ] with the base sensor link %d %.2f N; joint torques alone link %d %.2f N\n",
              found[0].link, found[0].force.norm(), guessed[0].link, guessed[0].force.norm());
  // Alone, τ₂ is every push with its moment about joint 2: the size is the prior's choice, not 15 N.
  EXPECT_GT(std::abs(guessed[0].force.norm() - 15.0), 0.05 * 15.0);
}

TEST(ProprioceptiveContactEstimator, RefusesReadingsItCannotUse) {
  ProprioceptiveContactEstimator estimator(lwr(), settings(true));
  const Push p = obstaclePush();
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(7), torque = Eigen::VectorXd::Zero(7);
  const Vector6d wrench = Vector6d::Zero();
  EXPECT_FALSE(estimator.observe(ArmSensorReadings{0.0, p.q, v, torque, nullptr}));  // no base wrench
  EXPECT_FALSE(estimator.observe(ArmSensorReadings{0.0, p.q.head(6), v, torque, &wrench}));
  Eigen::VectorXd nan_q = p.q;
  nan_q(2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(estimator.observe(ArmSensorReadings{0.0, nan_q, v, torque, &wrench}));
  Eigen::VectorXd nan_torque = torque;
  nan_torque(5) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(estimator.observe(ArmSensorReadings{0.0, p.q, v, nan_torque, &wrench}));
  Vector6d nan_wrench = wrench;
  nan_wrench(3) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(estimator.observe(ArmSensorReadings{0.0, p.q, v, torque, &nan_wrench}));
  EXPECT_TRUE(estimator.observe(ArmSensorReadings{0.0, p.q, v, torque, &wrench}));
  ProprioceptiveContactEstimator joints_only(lwr(), settings(false));
  EXPECT_TRUE(joints_only.observe(ArmSensorReadings{0.0, p.q, v, torque, nullptr}));
}

TEST(ProprioceptiveContactEstimator, BadSettingsThrowNamingTheSetting) {
  struct Case {
    const char* name;
    void (*spoil)(ProprioceptiveContactEstimatorSettings&);
  };
  const Case cases[] = {
      {"position_noise", [](ProprioceptiveContactEstimatorSettings& s) { s.position_noise = -1.0; }},
      {"velocity_noise", [](ProprioceptiveContactEstimatorSettings& s) { s.velocity_noise = std::nan(""); }},
      {"torque_noise", [](ProprioceptiveContactEstimatorSettings& s) { s.torque_noise = -0.1; }},
      {"residual_floor", [](ProprioceptiveContactEstimatorSettings& s) { s.residual_floor = -0.1; }},
      {"base_force_noise", [](ProprioceptiveContactEstimatorSettings& s) { s.base_force_noise = -1.0; }},
      {"base_moment_noise", [](ProprioceptiveContactEstimatorSettings& s) { s.base_moment_noise = std::nan(""); }},
      {"base_force_floor", [](ProprioceptiveContactEstimatorSettings& s) { s.base_force_floor = -1.0; }},
      {"base_moment_floor", [](ProprioceptiveContactEstimatorSettings& s) { s.base_moment_floor = -1.0; }},
      {"base_force_floor", [](ProprioceptiveContactEstimatorSettings& s) {
         s.base_force_floor = s.base_force_noise = s.velocity_noise = 0.0;
       }},
      {"tare_time", [](ProprioceptiveContactEstimatorSettings& s) { s.tare_time = 0.01; }},
      {"gain", [](ProprioceptiveContactEstimatorSettings& s) { s.observer.gain = 5000.0; }},
  };
  for (const Case& c : cases) {
    ProprioceptiveContactEstimatorSettings s = settings(true);
    c.spoil(s);
    try {
      ProprioceptiveContactEstimator estimator(lwr(), s);
      ADD_FAILURE() << c.name << ": a bad value was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.name), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace cfmpc

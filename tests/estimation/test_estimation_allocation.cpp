// The estimators' updates allocate nothing once built, counted by tests/support/count_allocations:
// MomentumObserver::update over accepted samples and refused (non-finite) ones; DisturbanceEstimator::
// update with its gravity identification;
// ContactParticleFilter::update over runs with 0, 1 and 2 tracked contacts, the runs that find a
// contact, drop one, and refuse non-finite input; BaseWrenchObserver::update likewise; and
// ProprioceptiveContactEstimator::observe / localize with the base sensor (and without), through the
// tare and after it, with 0, 1 and 2 contacts and refused readings; the sensed state's
// JointEncoder::read (sim/) and JointVelocityFilter::update.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/estimation/base_wrench_observer.hpp"
#include "cfmpc/estimation/contact_particle_filter.hpp"
#include "cfmpc/estimation/disturbance_estimator.hpp"
#include "cfmpc/estimation/joint_torque_feedback.hpp"
#include "cfmpc/estimation/joint_velocity_filter.hpp"
#include "cfmpc/estimation/momentum_observer.hpp"
#include "cfmpc/estimation/proprioceptive_contact_estimator.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/sim/joint_encoder.hpp"
#include "support/count_allocations.hpp"

namespace cfmpc {
namespace {

// Allocation counting needs malloc interposed, which a sanitizer build cannot do (tests/CMakeLists.txt).
#ifndef CFMPC_TEST_NO_ALLOCATION_COUNTING
TEST(CountAllocations, SeesHeapAllocations) {
  test::CountAllocations counter;
  auto v = std::make_unique<Eigen::VectorXd>(100);
  EXPECT_GE(counter.count(), 2);  // the object and Eigen's storage
}
#endif

TEST(MomentumObserverAllocation, UpdateAllocatesNothing) {
#ifdef CFMPC_TEST_NO_ALLOCATION_COUNTING
  GTEST_SKIP() << "allocations cannot be counted in this build (see tests/CMakeLists.txt)";
#else
  const Model model = loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf");
  MomentumObserver observer(model);
  // Every input made before counting: a sampled trajectory, and one non-finite sample.
  const int samples = 200;
  Eigen::MatrixXd qs(7, samples), vs(7, samples), taus(7, samples);
  for (int k = 0; k < samples; ++k) {
    const double t = 1e-3 * k;
    for (int i = 0; i < 7; ++i) {
      qs(i, k) = 0.3 * std::sin(3.0 * t + i);
      vs(i, k) = 0.9 * std::cos(3.0 * t + i);
      taus(i, k) = 5.0 * std::sin(2.0 * t - i);
    }
  }
  Eigen::VectorXd bad = qs.col(0);
  bad(2) = std::numeric_limits<double>::quiet_NaN();
  observer.reset(qs.col(0), vs.col(0));
  long allocations = 0;
  bool refused = false, accepted = true;
  double checksum = 0.0;
  {
    test::CountAllocations counter;
    for (int k = 1; k < samples; ++k) {
      if (k == samples / 2) {
        observer.update(bad, vs.col(k), taus.col(k));
        refused = !observer.ok();
      }
      checksum += observer.update(qs.col(k), vs.col(k), taus.col(k)).sum();
      accepted = accepted && observer.ok();
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(refused);
  EXPECT_TRUE(accepted);
  EXPECT_TRUE(std::isfinite(checksum));
#endif
}

TEST(SensedStateAllocation, EncoderAndVelocityFilterAllocateNothing) {
#ifdef CFMPC_TEST_NO_ALLOCATION_COUNTING
  GTEST_SKIP() << "allocations cannot be counted in this build (see tests/CMakeLists.txt)";
#else
  JointEncoder encoder(7, JointEncoderSettings{1.745e-4, 1e-5, 3});
  JointVelocityFilter filter(7, JointVelocityFilterSettings{});
  const int samples = 200;
  Eigen::MatrixXd qs(7, samples);
  for (int k = 0; k < samples; ++k)
    for (int i = 0; i < 7; ++i) qs(i, k) = 0.3 * std::sin(3e-3 * k + i);
  Eigen::VectorXd bad = qs.col(0);
  bad(4) = std::numeric_limits<double>::quiet_NaN();
  filter.reset(encoder.read(qs.col(0)), Eigen::VectorXd::Zero(7));
  long allocations = 0;
  double checksum = 0.0;
  {
    test::CountAllocations counter;
    for (int k = 1; k < samples; ++k) {
      if (k == samples / 2) checksum += filter.update(bad).sum() + encoder.read(bad).head(4).sum();
      checksum += filter.update(encoder.read(qs.col(k))).sum();
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(std::isfinite(checksum));
#endif
}

TEST(BaseWrenchObserverAllocation, UpdateAllocatesNothing) {
#ifdef CFMPC_TEST_NO_ALLOCATION_COUNTING
  GTEST_SKIP() << "allocations cannot be counted in this build (see tests/CMakeLists.txt)";
#else
  const Model model = loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf");
  BaseWrenchObserver observer(model);
  // Every input made before counting, as for the joints' observer: a sampled trajectory, a sensor
  // reading that varies with it, and one non-finite sample.
  const int samples = 200;
  Eigen::MatrixXd qs(7, samples), vs(7, samples), wrenches(6, samples);
  for (int k = 0; k < samples; ++k) {
    const double t = 1e-3 * k;
    for (int i = 0; i < 7; ++i) {
      qs(i, k) = 0.3 * std::sin(3.0 * t + i);
      vs(i, k) = 0.9 * std::cos(3.0 * t + i);
    }
    for (int a = 0; a < 6; ++a) wrenches(a, k) = (a == 2 ? -200.0 : 0.0) + 5.0 * std::sin(2.0 * t - a);
  }
  Eigen::VectorXd bad = qs.col(0);
  bad(2) = std::numeric_limits<double>::quiet_NaN();
  observer.reset(qs.col(0), vs.col(0));
  Vector6d wrench;
  long allocations = 0;
  bool refused = false, accepted = true;
  double checksum = 0.0;
  {
    test::CountAllocations counter;
    for (int k = 1; k < samples; ++k) {
      wrench = wrenches.col(k);
      if (k == samples / 2) {
        observer.update(bad, vs.col(k), wrench);
        refused = !observer.ok();
      }
      checksum += observer.update(qs.col(k), vs.col(k), wrench).sum();
      accepted = accepted && observer.ok();
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(refused);
  EXPECT_TRUE(accepted);
  EXPECT_TRUE(std::isfinite(checksum));
#endif
}

// τ_ext of 10 N along the inward normal at sample `index` of `link`'s surface.
Eigen::VectorXd normalContactTorque(const ContactParticleFilter& filter, const Data& data, int link, size_t index) {
  const SurfacePoint& s = filter.surface(link).samples().at(index);
  const Eigen::Vector3d force = -10.0 * (data.link_placement[static_cast<size_t>(link)].rotation * s.outward_normal);
  Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, data.n);
  pointJacobian(data, link, s.point, J);
  return J.transpose() * force;
}

TEST(ContactParticleFilterAllocation, UpdateAllocatesNothing) {
#ifdef CFMPC_TEST_NO_ALLOCATION_COUNTING
  GTEST_SKIP() << "allocations cannot be counted in this build (see tests/CMakeLists.txt)";
#else
  const Model model = loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf");
  Data data(model);
  const Eigen::VectorXd q = (Eigen::VectorXd(7) << 0.3, 0.6, -0.4, -1.2, 0.5, 0.8, 0.2).finished();
  forwardKinematics(model, data, q);
  for (const double mu : {0.0, 0.3}) {  // 1 and 4 columns per contact
    ContactParticleFilterSettings settings;
    settings.friction_coefficient = mu;
    settings.residual_noise = 1e-3;
    ContactParticleFilter filter(model, settings);
    // Every input made before counting: noise only (0 contacts), one contact on link 7, the same
    // plus one on link 4 (the filter then tracks 2 contacts, see test_contact_particle_filter's
    // (c)), then noise again (contacts dropped), and a non-finite sample.
    const int runs = 150;
    const Eigen::VectorXd one = normalContactTorque(filter, data, 7, 0);
    const Eigen::VectorXd two = one + normalContactTorque(filter, data, 4, 137);
    std::mt19937_64 random(3);
    std::normal_distribution<double> noise(0.0, 1e-3);
    Eigen::MatrixXd inputs(7, 4 * runs);
    for (int k = 0; k < 4 * runs; ++k) {
      const int phase = k / runs;
      inputs.col(k) = phase == 1 ? one : phase == 2 ? two : Eigen::VectorXd::Zero(7);
      for (int j = 0; j < 7; ++j) inputs(j, k) += noise(random);
    }
    Eigen::VectorXd bad = one;
    bad(2) = std::numeric_limits<double>::quiet_NaN();
    int seen[3] = {0, 0, 0};
    long allocations = 0;
    {
      test::CountAllocations counter;
      for (int k = 0; k < 4 * runs; ++k) {
        if (k == runs + runs / 2) filter.update(q, bad, 1e-3);
        filter.update(q, inputs.col(k), 1e-3);
        ++seen[std::min<size_t>(filter.contacts().size(), 2)];
      }
      allocations = counter.count();
    }
    EXPECT_EQ(allocations, 0) << "mu = " << mu;
    // The counted runs did track 0, 1 and 2 contacts (else the count would not cover them).
    EXPECT_GT(seen[0], runs / 2) << "mu = " << mu;
    EXPECT_GT(seen[1], runs / 2) << "mu = " << mu;
    EXPECT_GT(seen[2], runs / 2) << "mu = " << mu;
  }
#endif
}

// ProprioceptiveContactEstimator::observe and localize over a whole run: the tare on the free arm at
// rest (0.2 s), then one push (link 7), two (links 7 and 5), none again, with the estimator's noise
// figures on the readings and refused ones among them (no base wrench, a non-finite q, a non-finite
// wrench), with the base sensor and without. (Links 7 and 4, the filter's pair above at σ = 1e-3,
// are seen as one contact from the joint torques alone at σ = 0.05 N m.)
TEST(ProprioceptiveContactEstimatorAllocation, ObserveAndLocalizeAllocateNothing) {
#ifdef CFMPC_TEST_NO_ALLOCATION_COUNTING
  GTEST_SKIP() << "allocations cannot be counted in this build (see tests/CMakeLists.txt)";
#else
  const Model model = loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf");
  Data data(model);
  const Eigen::VectorXd q = (Eigen::VectorXd(7) << 0.3, 0.6, -0.4, -1.2, 0.5, 0.8, 0.2).finished();
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  // At rest: τ_J = g(q) − Σ J_iᵀ f_i and W_s = W_g(q) + Σ (f_i; r_i × f_i).
  const Eigen::VectorXd gravity = gravityTorque(model, data, q);
  forwardKinematics(model, data, q);
  Vector6d weight = Vector6d::Zero();
  for (int k = 0; k < model.numLinks(); ++k) {
    const Inertia& I = model.link(k).inertia;
    const Eigen::Vector3d w = I.mass * model.gravity(), at = data.link_placement[static_cast<size_t>(k)].act(I.com);
    weight.head<3>() += w;
    weight.tail<3>() += at.cross(w);
  }
  for (const bool base_sensor : {true, false}) {
    ProprioceptiveContactEstimatorSettings settings;
    settings.base_sensor = base_sensor;
    settings.tare_time = 0.2;
    ProprioceptiveContactEstimator estimator(model, settings);
    const auto pushTorque = [&](int link, size_t index) { return normalContactTorque(estimator.localizer(), data, link, index); };
    const auto pushWrench = [&](int link, size_t index) {
      const SurfacePoint& s = estimator.localizer().surface(link).samples().at(index);
      const Transform& X = data.link_placement[static_cast<size_t>(link)];
      const Eigen::Vector3d force = -10.0 * (X.rotation * s.outward_normal), point = X.act(s.point);
      Vector6d w;
      w << force, point.cross(force);
      return w;
    };
    const Eigen::VectorXd one = pushTorque(7, 0), two = one + pushTorque(5, 137);
    const Vector6d one_wrench = pushWrench(7, 0), two_wrench = one_wrench + pushWrench(5, 137);
    // Every reading made before counting: the tare's and the free phase's, one push, two, free.
    const int tare = 300, runs = 150, samples = tare + 3 * runs;
    std::mt19937_64 random(5);
    std::normal_distribution<double> normal(0.0, 1.0);
    Eigen::MatrixXd torques(7, samples), wrenches(6, samples);
    for (int k = 0; k < samples; ++k) {
      const int phase = k < tare ? 0 : 1 + (k - tare) / runs;
      torques.col(k) = gravity - (phase == 1 ? one : phase == 2 ? two : Eigen::VectorXd::Zero(7));
      wrenches.col(k) = weight + (phase == 1 ? one_wrench : phase == 2 ? two_wrench : Vector6d::Zero());
      for (int i = 0; i < 7; ++i) torques(i, k) += settings.torque_noise * normal(random);
      for (int a = 0; a < 6; ++a) wrenches(a, k) += (a < 3 ? settings.base_force_noise : settings.base_moment_noise) * normal(random);
    }
    Eigen::VectorXd bad_q = q;
    bad_q(2) = std::numeric_limits<double>::quiet_NaN();
    Vector6d wrench, bad_wrench = weight;
    bad_wrench(4) = std::numeric_limits<double>::infinity();
    const Vector6d* no_wrench = nullptr;
    int seen[3] = {0, 0, 0}, refused = 0, accepted = 0, reported_in_tare = 0;
    bool tared_in_count = false;
    long allocations = 0;
    {
      test::CountAllocations counter;
      for (int k = 0; k < samples; ++k) {
        const double time = 1e-3 * k;
        if (k == tare / 2 || k == tare + runs / 2 || k == tare + runs + runs / 2) {  // in the tare, with 1 and with 2
          refused += !estimator.observe(ArmSensorReadings{time, bad_q, v, torques.col(k), &wrench});
          if (base_sensor) {
            refused += !estimator.observe(ArmSensorReadings{time, q, v, torques.col(k), &bad_wrench});
            refused += !estimator.observe(ArmSensorReadings{time, q, v, torques.col(k), no_wrench});
          }
        }
        wrench = wrenches.col(k);
        accepted += estimator.observe(ArmSensorReadings{time, q, v, torques.col(k), base_sensor ? &wrench : no_wrench});
        const size_t found = estimator.localize(time).size();
        if (k < tare) {
          reported_in_tare += !estimator.tared() && found > 0;
          tared_in_count = tared_in_count || estimator.tared();
        } else {
          ++seen[std::min<size_t>(found, 2)];
        }
      }
      allocations = counter.count();
    }
    const std::string sensors = base_sensor ? "with the base sensor" : "joint torques alone";
    EXPECT_EQ(allocations, 0) << sensors;
    EXPECT_TRUE(tared_in_count) << sensors;  // the tare ended inside the count
    EXPECT_EQ(reported_in_tare, 0) << sensors;
    EXPECT_EQ(refused, base_sensor ? 9 : 3) << sensors;
    EXPECT_EQ(accepted, samples) << sensors;
    // The counted runs did report 0, 1 and 2 contacts (else the count would not cover them).
    EXPECT_GT(seen[0], runs / 2) << sensors;
    EXPECT_GT(seen[1], runs / 2) << sensors;
    EXPECT_GT(seen[2], runs / 2) << sensors;
  }
#endif
}

// DisturbanceEstimator::update over the tare and after it, every link identified from a calibration
// with a payload on link 7, the remainder on, a contact fed back for a while (learning held) and a
// non-finite reading; and the joint torque feedback beside it.
#ifndef CFMPC_TEST_NO_ALLOCATION_COUNTING
TEST(DisturbanceEstimatorAllocation, UpdateAllocatesNothing) {
  const Model model = loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf");
  DisturbanceEstimatorSettings settings;
  settings.gravity.links = {2, 3, 4, 5, 6, 7};
  settings.gravity.payload_link = 7;
  for (int i = 0; i < 3; ++i)
    settings.gravity.calibration.push_back(
        {Eigen::VectorXd::Constant(7, 0.3 * i), Eigen::VectorXd::Constant(7, 0.1 * (i + 1))});
  settings.remainder_time_constant = 0.5;
  JointTorqueFeedback feedback(7, {});
  Eigen::VectorXd applied(7);
  DisturbanceEstimator estimator(model, settings);
  Data data(model);
  const Eigen::VectorXd q = (Eigen::VectorXd(7) << 0.3, 0.6, -0.4, -1.2, 0.5, 0.8, 0.2).finished();
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  const Eigen::VectorXd tau = gravityTorque(model, data, q) + Eigen::VectorXd::Constant(7, 0.2);
  forwardKinematics(model, data, q);
  const std::vector<ContactFeedback> contact{{4, pointPosition(data, 4, Eigen::Vector3d(0.0, 0.06, 0.1)),
                                             Eigen::Vector3d(0.0, -10.0, 0.0)}};
  Eigen::VectorXd bad = tau;
  bad(3) = std::numeric_limits<double>::quiet_NaN();
  estimator.reset(q, v, 0.0);
  int learned = 0, refused = 0;
  long allocations = 0;
  {
    test::CountAllocations counter;
    for (int k = 1; k <= 3000; ++k) {
      const bool touching = k > 2000 && k < 2500;
      estimator.update(1e-3 * k, q, v, k == 2700 ? bad : tau,
                       touching ? Span<ContactFeedback>(contact) : Span<ContactFeedback>());
      learned += estimator.learning();
      refused += !estimator.ok();
      applied = tau + feedback.compensation();
      feedback.update(applied, tau);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(learned, 1000);  // the counted updates learned, and held
  EXPECT_EQ(refused, 1);
}
#endif

}  // namespace
}  // namespace cfmpc

// The estimators' updates allocate nothing once built, counted by tests/support/count_allocations:
// MomentumObserver::update over accepted samples and refused (non-finite) ones; DisturbanceEstimator::
// update with its gravity identification;
// ContactParticleFilter::update over runs with 0, 1 and 2 tracked contacts, the runs that find a
// contact, drop one, and refuse non-finite input.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/estimation/contact_particle_filter.hpp"
#include "cfmpc/estimation/disturbance_estimator.hpp"
#include "cfmpc/estimation/joint_torque_feedback.hpp"
#include "cfmpc/estimation/momentum_observer.hpp"
#include "cfmpc/model/urdf.hpp"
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

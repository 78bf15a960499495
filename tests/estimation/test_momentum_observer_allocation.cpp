// MomentumObserver::update allocates nothing once the observer is built and reset, counted by
// tests/support/count_allocations over accepted samples and refused (non-finite) ones.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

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

}  // namespace
}  // namespace cfmpc

// The warm start's horizon shift (solver/warm_start.hpp): the guess moved one node forward in place.

#include <gtest/gtest.h>

#include <vector>

#include "cfmpc/solver/warm_start.hpp"

namespace {

TEST(SolverWarmStart, ShiftDropsFirstNodeAndDuplicatesLast) {
  std::vector<Eigen::VectorXd> xs, us;
  for (int t = 0; t <= 3; ++t) xs.push_back(Eigen::VectorXd::Constant(2, t));
  for (int t = 0; t < 3; ++t) us.push_back(Eigen::VectorXd::Constant(1, 10 + t));
  const double* storage = xs[0].data();
  cfmpc::shiftHorizon(xs, us);
  EXPECT_EQ(xs[0](0), 1.0);
  EXPECT_EQ(xs[2](0), 3.0);
  EXPECT_EQ(xs[3](0), 3.0);
  EXPECT_EQ(us[0](0), 11.0);
  EXPECT_EQ(us[1](0), 12.0);
  EXPECT_EQ(us[2](0), 12.0);
  EXPECT_EQ(xs[0].data(), storage);  // copied into place, not reallocated
}

}  // namespace

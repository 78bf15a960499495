// solve() allocates nothing, by Eigen's own account: this binary is compiled with
// EIGEN_RUNTIME_NO_MALLOC, and every Eigen heap allocation checks set_is_malloc_allowed(). That
// check is an eigen_assert, compiled out in Release builds, so eigen_assert is redirected to a
// counter (support/eigen_assert_counter.hpp) before Eigen is included — which also turns on Eigen's size and index assertions for
// the whole solver run, a free debug-build check of its dimensions.

#include "support/eigen_assert_counter.hpp"  // first: it redefines eigen_assert

#include <gtest/gtest.h>

#include "real_time_scenarios.hpp"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "this test must be compiled with EIGEN_RUNTIME_NO_MALLOC"
#endif

namespace {

// The hook itself must fire, or a zero would prove nothing.
TEST(SolverRealTime, EigenCheckFiresOnAllocation) {
  cfmpc_test::eigen_assertion_failures = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  Eigen::VectorXd v(100);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_GE(cfmpc_test::eigen_assertion_failures.load(), 1);
  EXPECT_EQ(v.size(), 100);
}

TEST(SolverRealTime, SolveAllocatesNothingPerEigen) {
  cfmpc_test::eigen_assertion_failures = 0;
  cfmpc_test::RealTimeScenarios scenarios;
  EXPECT_EQ(cfmpc_test::eigen_assertion_failures.load(), 0);  // Eigen's size checks, during set-up
  Eigen::internal::set_is_malloc_allowed(false);
  const cfmpc_test::RealTimeOutcome outcome = scenarios.run();
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(cfmpc_test::eigen_assertion_failures.load(), 0);
  EXPECT_TRUE(cfmpc_test::exercisedEveryBranch(outcome));
}

}  // namespace

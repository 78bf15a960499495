// solve() allocates nothing: every malloc-family call of this binary is counted by
// tests/support/count_allocations.cpp (malloc, calloc, realloc and the aligned variants interposed,
// forwarding to glibc's own allocator), and the count between the markers must be zero. Eigen
// allocates through malloc, the standard library's operator new ends in malloc too; both are
// covered. The scenarios cover every branch of the solver (see real_time_scenarios.hpp).

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "real_time_scenarios.hpp"
#include "support/count_allocations.hpp"

namespace {

// The counter itself must see allocations, or a zero would prove nothing.
TEST(SolverRealTime, CounterSeesAllocations) {
  long seen = 0;
  {
    cfmpc::test::CountAllocations counter;
    auto vector = std::make_unique<std::vector<double>>(100);
    Eigen::VectorXd eigen_vector(1000);
    seen = counter.count();
    EXPECT_GT(eigen_vector.size(), 0);
  }
  EXPECT_GE(seen, 3);  // the vector object, its buffer, Eigen's buffer
}

TEST(SolverRealTime, SolveAllocatesNothing) {
  cfmpc_test::RealTimeScenarios scenarios;
  long allocations = 0;
  cfmpc_test::RealTimeOutcome outcome;
  {
    cfmpc::test::CountAllocations counter;
    outcome = scenarios.run();
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(cfmpc_test::exercisedEveryBranch(outcome));
}

}  // namespace

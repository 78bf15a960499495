// Controller::update allocates nothing by Eigen's own account, the second witness beside the
// malloc counter of test_controller_real_time.cpp: this binary is compiled with
// EIGEN_RUNTIME_NO_MALLOC, so every Eigen heap allocation checks set_is_malloc_allowed(). That check
// is an eigen_assert, compiled out under NDEBUG (Release), so eigen_assert is redirected to a
// counter before Eigen is included (support/eigen_assert_counter.hpp, shared with
// tests/solver/test_box_fddp_eigen_no_malloc.cpp). It also turns on Eigen's size and index checks for
// every update: a dimension mismatch anywhere in the controller, the OCP or the solver counts too.

#include "support/eigen_assert_counter.hpp"  // first: it redefines eigen_assert

#include <gtest/gtest.h>

#include "controller_cases.hpp"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "this test must be compiled with EIGEN_RUNTIME_NO_MALLOC"
#endif

namespace cfmpc::test {
namespace {

// The hook itself must fire, or a zero would prove nothing.
TEST(ControllerEigenNoMalloc, CheckFiresOnAllocation) {
  cfmpc_test::eigen_assertion_failures = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  Eigen::VectorXd v(100);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_GE(cfmpc_test::eigen_assertion_failures.load(), 1);
  EXPECT_EQ(v.size(), 100);
}

class ControllerEigenNoMallocOnEachArm : public ::testing::TestWithParam<Arm> {};

TEST_P(ControllerEigenNoMallocOnEachArm, EveryUpdateAllocatesNothingPerEigen) {
  cfmpc_test::eigen_assertion_failures = 0;
  ControllerRig rig(GetParam());
  EXPECT_EQ(cfmpc_test::eigen_assertion_failures.load(), 0);  // Eigen's size checks, during construction
  Eigen::VectorXd u(7);
  for (int i = 0; i < kScriptedUpdates; ++i) {
    const ScriptedUpdate step = scriptedUpdate(rig, i);
    cfmpc_test::eigen_assertion_failures = 0;
    Eigen::internal::set_is_malloc_allowed(false);
    const Command& command = rig.controller->update(1e-3 * i, step.state, step.feedback);
    rig.controller->computePolicyTorque(command, step.state, u);
    Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_EQ(cfmpc_test::eigen_assertion_failures.load(), 0) << "update " << i << " (" << step.what << ")";
    EXPECT_EQ(command.status, step.expected_status) << "update " << i << " (" << step.what << ")";
    ASSERT_TRUE(rig.plantStep(command.torque)) << "update " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Arms, ControllerEigenNoMallocOnEachArm, ::testing::ValuesIn(arms()), ArmName());

}  // namespace
}  // namespace cfmpc::test

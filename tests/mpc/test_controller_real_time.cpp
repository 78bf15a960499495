// Controller::update allocates nothing and throws nothing once the controller is constructed, for
// every single update, from the first one: the allocation counter (tests/support, malloc
// interposed) is read around each update, not over the whole run, so one allocating update among
// hundreds cannot hide. The script (controller_cases.hpp) has 0, 1, 2 and 7 contacts appearing,
// moving to another point and to another link and vanishing, a reference switching segments, and
// faults (non-finite feedback, unknown links, non-finite states, a NaN reference), in closed loop
// with a forward-dynamics plant. On each arm (tests/support/arms.hpp): nothing here is one arm's.

#include <gtest/gtest.h>

#include <limits>

#include <exception>

#include "controller_cases.hpp"
#include "support/count_allocations.hpp"

namespace cfmpc::test {
namespace {

// The counter must see allocations, or its zeros would prove nothing.
TEST(ControllerRealTime, CounterSeesAllocations) {
  long seen = 0;
  {
    CountAllocations counter;
    auto vector = std::make_unique<std::vector<double>>(100);
    Eigen::VectorXd eigen_vector(1000);
    seen = counter.count();
    EXPECT_EQ(eigen_vector.size(), 1000);
  }
  EXPECT_GE(seen, 3);  // the vector object, its buffer, Eigen's buffer
}

class ControllerRealTimeOnEachArm : public ::testing::TestWithParam<Arm> {};

TEST_P(ControllerRealTimeOnEachArm, EveryUpdateAllocatesNothingAndThrowsNothing) {
  ControllerRig rig(GetParam());
  Eigen::VectorXd u(7);
  std::vector<ControllerStatus> seen_status;
  int max_contacts = 0, updates_with_seven = 0;
  for (int i = 0; i < kScriptedUpdates; ++i) {
    const ScriptedUpdate step = scriptedUpdate(rig, i);
    const Command* command = nullptr;
    bool threw = false;
    long allocations = 0;
    {
      CountAllocations counter;
      try {
        command = &rig.controller->update(1e-3 * i, step.state, step.feedback);
        rig.controller->computePolicyTorque(*command, step.state, u);
      } catch (...) {
        threw = true;
      }
      allocations = counter.count();
    }
    ASSERT_FALSE(threw) << "update " << i << " (" << step.what << ") threw";
    EXPECT_EQ(allocations, 0) << "update " << i << " (" << step.what << ")";
    EXPECT_EQ(command->status, step.expected_status) << "update " << i << " (" << step.what << ")";
    if (step.expected_contacts >= 0)
      EXPECT_EQ(command->active_contacts, step.expected_contacts) << "update " << i << " (" << step.what << ")";
    EXPECT_TRUE(rig.withinLimits(command->torque)) << "update " << i;
    EXPECT_TRUE(rig.withinLimits(u)) << "update " << i;
    max_contacts = std::max(max_contacts, command->active_contacts);
    if (command->active_contacts == 7) ++updates_with_seven;
    seen_status.push_back(command->status);
    ASSERT_TRUE(rig.plantStep(command->torque)) << "update " << i;
  }
  // The script exercised what it claims to: seven springs at once and every fault status.
  EXPECT_EQ(max_contacts, 7);
  EXPECT_GE(updates_with_seven, 6);
  for (ControllerStatus s : {ControllerStatus::Ok, ControllerStatus::FeedbackRejected, ControllerStatus::NonFiniteState,
                             ControllerStatus::InvalidReference})
    EXPECT_NE(std::find(seen_status.begin(), seen_status.end(), s), seen_status.end()) << toString(s);
}

// The offset-free update: a known joint torque each update (changing, and once not finite), and an
// identified payload's inertia put into the controller's model every tenth update, take the same
// allocation-free, throw-free path.
TEST_P(ControllerRealTimeOnEachArm, OffsetFreeUpdatesAllocateNothing) {
  ControllerRig rig(GetParam());
  Eigen::VectorXd d(7), bad = Eigen::VectorXd::Constant(7, std::numeric_limits<double>::quiet_NaN());
  const Inertia nominal = rig.model->link(7).inertia;
  const Inertia with_payload = nominal + Inertia{0.8, Eigen::Vector3d(0.0, 0.01, 0.12), Eigen::Matrix3d::Zero()};
  int non_finite = 0;
  for (int i = 0; i < 300; ++i) {
    const ScriptedUpdate step = scriptedUpdate(rig, i);
    for (int j = 0; j < 7; ++j) d(j) = 0.5 * std::sin(0.01 * i + j);
    const Command* command = nullptr;
    bool threw = false, set = true;
    long allocations = 0;
    {
      CountAllocations counter;
      try {
        if (i % 10 == 0) set = rig.controller->setLinkInertia(7, i % 20 == 0 ? with_payload : nominal);
        command = &rig.controller->update(1e-3 * i, step.state, step.feedback, i == 150 ? bad : d);
      } catch (...) {
        threw = true;
      }
      allocations = counter.count();
    }
    ASSERT_FALSE(threw) << "update " << i;
    EXPECT_TRUE(set) << "update " << i;
    EXPECT_EQ(allocations, 0) << "update " << i << " (" << step.what << ")";
    if (i == 150) EXPECT_EQ(command->status, ControllerStatus::NonFiniteState);
    if (command->status == ControllerStatus::NonFiniteState) ++non_finite;
    EXPECT_TRUE(rig.withinLimits(command->torque)) << "update " << i;
    ASSERT_TRUE(rig.plantStep(command->torque)) << "update " << i;
  }
  EXPECT_GE(non_finite, 1);
}

// A solve that fails (a state so fast the rollout overflows, let through by switching off the
// plausibility check) and a solve cut by its time budget take the same allocation-free path.
TEST_P(ControllerRealTimeOnEachArm, FailedAndTimeLimitedSolvesAllocateNothing) {
  ControllerRig rig(GetParam());
  BoxFddpSettings budget = rig.settings.solver;
  budget.max_iterations = 10;
  budget.time_budget = 1e-9;
  ControllerSettings limited = rig.settings;
  limited.solver = budget;
  limited.velocity_factor = std::numeric_limits<double>::infinity();
  Controller timed(rig.model, limited, rig.reference);
  Eigen::VectorXd fast = rig.x;
  fast.tail(7).setConstant(1e200);  // finite, but v² overflows in the dynamics
  std::vector<ContactFeedback> none;
  timed.update(0.0, rig.x, none);
  for (int i = 0; i < 20; ++i) {
    long allocations = 0;
    ControllerStatus status = ControllerStatus::Ok;
    SolverStatus solver_status = SolverStatus::Converged;
    {
      CountAllocations counter;
      const Command& c = timed.update(1e-3 * (i + 1), i % 4 == 1 ? fast : rig.x, none);
      status = c.status;
      solver_status = c.solver_status;
      allocations = counter.count();
    }
    EXPECT_EQ(allocations, 0) << "update " << i;
    if (i % 4 == 1) {
      EXPECT_EQ(status, ControllerStatus::SolverFailed) << "update " << i;
    } else {
      EXPECT_EQ(status, ControllerStatus::Ok) << "update " << i;
      EXPECT_EQ(solver_status, SolverStatus::TimeBudget) << "update " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Arms, ControllerRealTimeOnEachArm, ::testing::ValuesIn(arms()), ArmName());

}  // namespace
}  // namespace cfmpc::test

// Simulator::step allocates nothing once built, counted by tests/support/count_allocations while
// the simulator steps through contacts of every kind (GJK/EPA, closed forms, friction, the hand)
// with the estimator channel's noise, and again with the proprioceptive channel (its momentum
// observer every period, its contact particle filter at its rate) while the hand presses the arm.

#include <gtest/gtest.h>

#include <memory>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/sim/simulator.hpp"
#include "support/count_allocations.hpp"
#include "support/plant_allocation.hpp"

namespace cfmpc {
namespace {

TEST(SimulatorAllocation, CounterSeesAllocations) {
  test::CountAllocations counter;
  auto vector = std::make_unique<Eigen::VectorXd>(100);
  EXPECT_GE(counter.count(), 2);
}

TEST(SimulatorAllocation, StepAllocatesNothing) {
  const Model model = loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf");
  ContactMaterial rough;
  rough.friction_coefficient = 0.4;
  Data data(model);
  forwardKinematics(model, data, test::saggingStart());
  const Eigen::Vector3d link3 = data.link_placement[3].act(Eigen::Vector3d(0, 0, 0.1));
  ContactMaterial hand_material;
  hand_material.stiffness = 1e3;
  const HumanHand hand(model, 3, 0.04, hand_material,
                       {{0.0, link3 + Eigen::Vector3d(0, 0.2, 0)}, {1.0, link3 + Eigen::Vector3d(0, 0.08, 0)}});
  Simulator sim(model, test::obstaclesOfEveryKind(rough), {hand}, SimulatorSettings{});
  const test::StepAllocations steps = test::countStepAllocations(sim, 1500);
  EXPECT_EQ(steps.allocations, 0);
  EXPECT_TRUE(steps.all_ok);
  EXPECT_GE(steps.most_contacts, 2u);  // the steps exercised several contacts at once
  EXPECT_GT(steps.feedback, 0u);
}

TEST(SimulatorAllocation, ProprioceptiveStepAllocatesNothing) {
  const Model model = loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf");
  Data data(model);
  forwardKinematics(model, data, test::saggingStart());
  const Eigen::Vector3d link3 = data.link_placement[3].act(Eigen::Vector3d(0, 0, 0.1));
  ContactMaterial hand_material;
  hand_material.stiffness = 1e3;
  // After the channel's tare (0.3 s, which runs too), the hand comes 2.5 cm inside link 3's cylinder
  // (r = 0.065 m + 0.04 m): the filter has a contact to track from 0.45 s on.
  const HumanHand hand(model, 3, 0.04, hand_material,
                       {{0.0, link3 + Eigen::Vector3d(0, 0.2, 0)},
                        {0.35, link3 + Eigen::Vector3d(0, 0.2, 0)},
                        {0.45, link3 + Eigen::Vector3d(0, 0.08, 0)}});
  SimulatorSettings settings;
  settings.feedback.mode = FeedbackMode::Proprioceptive;
  Simulator sim(model, test::obstaclesOfEveryKind(ContactMaterial{}), {hand}, settings);
  const test::StepAllocations steps = test::countStepAllocations(sim, 1500);
  EXPECT_EQ(steps.allocations, 0);
  EXPECT_TRUE(steps.all_ok);
  EXPECT_GE(steps.most_contacts, 1u);
  EXPECT_GT(steps.feedback, 0u);  // the filter found and reported contacts: its whole path ran
}

}  // namespace
}  // namespace cfmpc

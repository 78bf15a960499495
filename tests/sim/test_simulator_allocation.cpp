// Simulator::step allocates nothing once built, counted by tests/support/count_allocations while
// the simulator steps through contacts of every kind (GJK/EPA, closed forms, friction, the hand)
// with the estimator channel's noise, and again with the proprioceptive channel (its momentum
// observer every period, its contact particle filter at its rate) while the hand presses the arm.
// LWR-only: the world (support/plant_allocation.hpp) is placed about the LWR's sagging arm and links.

#include <gtest/gtest.h>

#include <cmath>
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

// A hand (r = 0.04 m, 1e3 N/m) that comes in on link 3 (r = 0.065 m) within a second of the
// proprioceptive channel's tare, in which the arm must be free, and ends 2.5 cm inside it: the
// contact begins about 0.8 s after the tare.
const double kHandStart = ProprioceptiveFeedbackSettings{}.tare_time;
const int kSteps = static_cast<int>(std::lround(1e3 * (kHandStart + 1.5)));  // 1 ms periods

HumanHand approachingHand(const Model& model) {
  Data data(model);
  forwardKinematics(model, data, test::saggingStart());
  const Eigen::Vector3d link3 = data.link_placement[3].act(Eigen::Vector3d(0, 0, 0.1));
  ContactMaterial material;
  material.stiffness = 1e3;
  return HumanHand(model, 3, 0.04, material,
                   {{0.0, link3 + Eigen::Vector3d(0, 0.2, 0)}, {kHandStart, link3 + Eigen::Vector3d(0, 0.2, 0)},
                    {kHandStart + 1.0, link3 + Eigen::Vector3d(0, 0.08, 0)}});
}

TEST(SimulatorAllocation, StepAllocatesNothing) {
  const Model model = loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf");
  ContactMaterial rough;
  rough.friction_coefficient = 0.4;
  Simulator sim(model, test::obstaclesOfEveryKind(rough), {approachingHand(model)}, SimulatorSettings{});
  const test::StepAllocations steps = test::countStepAllocations(sim, kSteps);
  EXPECT_EQ(steps.allocations, 0);
  EXPECT_TRUE(steps.all_ok);
  EXPECT_GE(steps.most_contacts, 2u);  // the steps exercised several contacts at once
  EXPECT_GT(steps.feedback, 0u);
}

TEST(SimulatorAllocation, ProprioceptiveStepAllocatesNothing) {
  const Model model = loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf");
  SimulatorSettings settings;
  settings.plant.feedback.mode = FeedbackMode::Proprioceptive;
  // The tare runs first, then the filter tracks the hand's contact.
  Simulator sim(model, test::obstaclesOfEveryKind(ContactMaterial{}), {approachingHand(model)}, settings);
  const test::StepAllocations steps = test::countStepAllocations(sim, kSteps);
  EXPECT_EQ(steps.allocations, 0);
  EXPECT_TRUE(steps.all_ok);
  EXPECT_GE(steps.most_contacts, 1u);
  EXPECT_GT(steps.feedback, 0u);  // the filter found and reported contacts: its whole path ran
}

}  // namespace
}  // namespace cfmpc

// MujocoPlant::step allocates nothing once built — mj_step included: MuJoCo takes its memory from
// the arena mj_makeData allocated, and its malloc goes through the interposed one as everything
// else does (tests/support/count_allocations). The steps go through contacts of every kind the
// plant makes (box, sphere, plane, a hand on its mocap body), with friction, joint friction loss and
// the estimator channel's noise.
// LWR-only: the world (support/plant_allocation.hpp) is placed about the LWR's sagging arm and links.

#include <gtest/gtest.h>

#include "cfmpc/model/urdf.hpp"
#include "cfmpc/mujoco/mujoco_plant.hpp"
#include "support/plant_allocation.hpp"

namespace cfmpc {
namespace {

TEST(MujocoPlantAllocation, StepAllocatesNothing) {
  const Model model = loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf");
  ContactMaterial rough;
  rough.friction_coefficient = 0.8;
  ContactMaterial hand_material;
  hand_material.stiffness = 1e3;
  HumanHand hand(model, 3, 0.04, hand_material, {{0.0, Eigen::Vector3d(0, 0.2, 0)}, {1.0, Eigen::Vector3d(0, 0.08, 0)}});
  hand.setRelativeToLink(Eigen::Vector3d(0, 0, 0.1), 0.2);  // anchored inside a step
  MujocoPlantSettings settings;
  settings.plant.model_errors.friction_loss = Eigen::VectorXd::Constant(7, 0.5);
  MujocoPlant plant(model, CFMPC_MODEL_DIR "/lwr4plus.urdf", test::obstaclesOfEveryKind(rough), {hand}, settings);
  const test::StepAllocations steps = test::countStepAllocations(plant, 1500);
  EXPECT_EQ(steps.allocations, 0);
  EXPECT_TRUE(steps.all_ok);
  EXPECT_GE(steps.most_contacts, 2u);  // the steps exercised several contacts at once
  EXPECT_GT(steps.feedback, 0u);
}

}  // namespace
}  // namespace cfmpc

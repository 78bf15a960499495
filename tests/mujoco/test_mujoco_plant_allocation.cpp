// MujocoPlant::step allocates nothing once built — mj_step included: MuJoCo takes its memory from
// the arena mj_makeData allocated, and its malloc goes through the interposed one as everything
// else does (tests/support/count_allocations). The steps go through contacts of every kind the
// plant makes (box, sphere, plane, a hand on its mocap body), with friction, joint friction loss and
// the estimator channel's noise.

#include <gtest/gtest.h>

#include <algorithm>

#include "cfmpc/dynamics/kinematics.hpp"
#include "cfmpc/dynamics/rnea.hpp"
#include "cfmpc/model/urdf.hpp"
#include "cfmpc/mujoco/mujoco_plant.hpp"
#include "support/count_allocations.hpp"

namespace cfmpc {
namespace {

TEST(MujocoPlantAllocation, StepAllocatesNothing) {
  const Model model = loadUrdf(CFMPC_MODEL_DIR "/lwr4plus.urdf");
  ContactMaterial rough;
  rough.friction_coefficient = 0.8;
  Environment environment;
  environment.add(Obstacle::box("table", Eigen::Vector3d(-0.6, 0.0, 0.25), Eigen::Matrix3d::Identity(),
                                Eigen::Vector3d(0.3, 0.4, 0.25), rough));
  environment.add(Obstacle::sphere("ball", Eigen::Vector3d(-0.45, 0.25, 0.6), 0.1, rough));
  environment.add(Obstacle::plane("floor", Eigen::Vector3d(0, 0, -0.5), Eigen::Vector3d::UnitZ(), rough));
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q(1) = 0.9;
  q(3) = -0.3;
  Data data(model);
  forwardKinematics(model, data, q);
  const Eigen::Vector3d link3 = data.link_placement[3].act(Eigen::Vector3d(0, 0, 0.1));
  ContactMaterial hand_material;
  hand_material.stiffness = 1e3;
  HumanHand hand(model, 3, 0.04, hand_material, {{0.0, Eigen::Vector3d(0, 0.2, 0)}, {1.0, Eigen::Vector3d(0, 0.08, 0)}});
  hand.setRelativeToLink(Eigen::Vector3d(0, 0, 0.1), 0.2);  // anchored inside a step
  MujocoPlantSettings settings;
  settings.model_errors.friction_loss = Eigen::VectorXd::Constant(7, 0.5);
  MujocoPlant plant(model, CFMPC_MODEL_DIR "/lwr4plus.urdf", environment, {hand}, settings);
  plant.reset(q, Eigen::VectorXd::Zero(7));
  Eigen::VectorXd command(7);
  size_t contacts = 0, feedback = 0;
  long allocations = 0;
  for (int i = 0; i < 1500; ++i) {
    command = 0.8 * gravityTorque(model, data, plant.last().q);  // sags onto the table, against the ball
    const PlantStep* s;
    {
      test::CountAllocations counter;
      s = &plant.step(command);
      allocations += counter.count();
    }
    ASSERT_EQ(s->status, PlantStatus::Ok);
    contacts = std::max(contacts, s->contacts.size());
    feedback += s->feedback.size();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GE(contacts, 2u);  // the steps exercised several contacts at once
  EXPECT_GT(feedback, 0u);
}

}  // namespace
}  // namespace cfmpc

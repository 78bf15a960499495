// The paper's §IV figures on the MuJoCo plant (mujoco/mujoco_plant.hpp): the same shortened runs as
// test_scenario_figures.cpp, through MuJoCo's contacts and joint model, against the same bounds, the
// paper's own figures.
//
// The obstacle runs with friction μ = 1 on the box (MuJoCo's soft friction, and its own rigid contact
// that grips). The hybrid runs with the wall and the hand
// frictionless, the contact the controller's spring model (eqs. 6–9) and the paper assume: with
// μ = 1 the circle drags the end effector along the wall and the hand drags link 3, and the
// shortened hybrid (twice the paper's speed) leaves the paper's bounds — README.md, "On MuJoCo",
// has those figures and those of the LWR's model errors, which leave them too.

#include <gtest/gtest.h>

#include <iostream>

#include "cfmpc/scenario/scenario.hpp"
#include "cfmpc/scenario/scenario_runner.hpp"
#include "paper_scenarios.hpp"

namespace cfmpc {
namespace {

using test::kHybrid;
using test::kObstacle;

std::vector<std::string> onMujoco(std::vector<std::string> overrides) {
  overrides.push_back("plant.engine=mujoco");
  return overrides;
}

std::vector<std::string> onAFrictionalBox(std::vector<std::string> overrides) {
  overrides.push_back("world.obstacles.0.material.friction_coefficient=1");
  return overrides;
}

TEST(MujocoScenarioFigures, ObstacleWithFeedbackStaysBelowTheBarrier) {
  const ScenarioSummary s = runScenario(loadScenario(kObstacle, onAFrictionalBox(onMujoco(test::shortObstacle()))));
  std::cout << toText(s);
  EXPECT_EQ(s.plant, "mujoco");
  test::expectObstacleBelowTheBarrier(s);
}

TEST(MujocoScenarioFigures, ObstacleWithoutFeedbackPushesHard) {
  auto overrides = onAFrictionalBox(onMujoco(test::shortObstacle()));
  overrides.push_back("controller.use_contact_feedback=false");
  const ScenarioSummary s = runScenario(loadScenario(kObstacle, overrides));
  std::cout << toText(s);
  ASSERT_FALSE(s.plant_failed);
  EXPECT_EQ(s.max_contact_force_link, 3);
  EXPECT_GE(s.max_contact_force_N, 40.0);  // paper: 65.87 N
}

// An unknown kilogram at the flange, its center 5 cm out: the controller's model is that much too
// light. With the offset-free MPC (as shipped) the payload is identified from the joint torque sensors
// in the load-data determination before the task and the obstacle stays below the barrier, every
// update Ok; without it the sagging arm meets the box early and bounces on it far past 15 N.
TEST(MujocoScenarioFigures, ObstacleWithAnUnknownKilogramAtTheFlange) {
  auto overrides = onAFrictionalBox(onMujoco(test::shortObstacle()));
  overrides.push_back("plant.payload={mass: 1.0, center: [0, 0, 0.05], frame: lwr_flange}");
  auto with = overrides;
  with.push_back("disturbance.enabled=true");
  const ScenarioSummary s = runScenario(loadScenario(kObstacle, with));
  std::cout << toText(s);
  ASSERT_FALSE(s.plant_failed);
  EXPECT_LE(s.onset.max_after_impact_N, 15.0);
  EXPECT_LE(s.max_contact_force_N, 15.0);
  ASSERT_EQ(s.status_counts.size(), 1u);
  EXPECT_EQ(s.status_counts[0].first, "ok");
  ASSERT_TRUE(s.disturbance.present);
  ASSERT_FALSE(s.disturbance.at_end.empty());
  EXPECT_EQ(s.disturbance.at_end.back().link, 7);
  EXPECT_NEAR(s.disturbance.at_end.back().mass, 1.0, 0.05);
  overrides.push_back("disturbance.enabled=false");
  const ScenarioSummary without = runScenario(loadScenario(kObstacle, overrides));
  EXPECT_GT(without.max_contact_force_N, 30.0);
}

// MuJoCo's own rigid contact (solref 0.02 s) with μ = 1: the box grips link 3 at its edge. With the
// controller's friction model (contact_model.friction_coefficient = 0.5, README's) the contact is
// predicted stuck and the link rests below the barrier after the impact's 50 ms, every update Ok;
// with normal-only springs the link chatters along the edge far past it (99.8 N on the full run).
// Shortened by its end (10 s instead of 14 s), not by its speed as test::shortObstacle is: twice as
// fast, the rigid box's impact (29 N) has not decayed 50 ms later (17.7 N), which is the rigid-contact
// campaign's subject, not friction's.
TEST(MujocoScenarioFigures, ObstacleOnMujocosRigidContactThatGripsStaysBelowTheBarrier) {
  auto overrides = onMujoco({"duration=10.0", "reference.segments.2.end=10.0"});
  overrides.push_back("world.obstacles.0.material={stiffness: mujoco_default, friction_coefficient: 1}");
  overrides.push_back("controller.contact_model.friction_coefficient=0.5");
  const ScenarioSummary s = runScenario(loadScenario(kObstacle, overrides));
  std::cout << toText(s);
  ASSERT_FALSE(s.plant_failed);
  EXPECT_EQ(s.onset.link, 3);
  EXPECT_GT(s.onset.impact_peak_N, 10.0) << "the arm must really reach the box";
  EXPECT_LE(s.onset.max_after_impact_N, 15.0);
  EXPECT_GT(s.onset.max_after_impact_N, 10.0) << "the arm must really lean on the box";
  ASSERT_EQ(s.status_counts.size(), 1u);
  EXPECT_EQ(s.status_counts[0].first, "ok");
  overrides.push_back("controller.contact_model.friction_coefficient=0");
  const ScenarioSummary normal_only = runScenario(loadScenario(kObstacle, overrides));
  std::cout << toText(normal_only);
  EXPECT_GT(normal_only.onset.max_after_impact_N, 30.0);
}

// The second arm's obstacle (iiwa_obstacle.yaml, its box as the file gives it), shortened as the
// LWR's: link 3 below the barrier with feedback, far above it without.
TEST(MujocoScenarioFigures, IiwaObstacleWithFeedbackStaysBelowTheBarrier) {
  const ScenarioSummary s = runScenario(loadScenario(test::kIiwaObstacle, onMujoco(test::shortObstacle())));
  std::cout << toText(s);
  EXPECT_EQ(s.plant, "mujoco");
  test::expectObstacleBelowTheBarrier(s);
}

TEST(MujocoScenarioFigures, IiwaObstacleWithoutFeedbackPushesHard) {
  auto overrides = onMujoco(test::shortObstacle());
  overrides.push_back("controller.use_contact_feedback=false");
  const ScenarioSummary s = runScenario(loadScenario(test::kIiwaObstacle, overrides));
  std::cout << toText(s);
  ASSERT_FALSE(s.plant_failed);
  EXPECT_EQ(s.max_contact_force_link, 3);
  EXPECT_GE(s.max_contact_force_N, 40.0);
}

TEST(MujocoScenarioFigures, FrictionlessHybridReachesThePaperFigures) {
  auto overrides = onMujoco(test::shortHybrid());
  overrides.push_back("world.obstacles.0.material.friction_coefficient=0");
  overrides.push_back("world.hands.0.material.friction_coefficient=0");
  const ScenarioSummary s = runScenario(loadScenario(kHybrid, overrides));
  std::cout << toText(s);
  test::expectHybridWithinThePaper(s);
}

}  // namespace
}  // namespace cfmpc

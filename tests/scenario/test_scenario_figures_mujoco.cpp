// The paper's §IV figures on the MuJoCo plant (mujoco/mujoco_plant.hpp): the same shortened runs as
// test_scenario_figures.cpp, through MuJoCo's contacts and joint model, against the same bounds, the
// paper's own figures.
//
// The obstacle runs with friction μ = 1 on the box. The hybrid runs with the wall and the hand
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

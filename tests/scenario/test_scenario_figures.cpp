// The figures of the paper's §IV, reached by the scenario files in closed loop with the simulator.
// The runs are shortened by overrides (a faster approach in scenario 1, faster laps and shorter holds
// in scenario 2) but go through the same contacts: link 3 on the box; the wall at the end effector
// and the hand on link 3. The bounds are the paper's own figures.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "cfmpc/scenario/scenario.hpp"
#include "cfmpc/scenario/scenario_runner.hpp"
#include "paper_scenarios.hpp"

namespace cfmpc {
namespace {

using test::kHybrid;
using test::kObstacle;
using test::shortHybrid;
using test::shortObstacle;

TEST(ScenarioFigures, ObstacleWithFeedbackStaysBelowTheBarrier) {
  const Scenario scenario = loadScenario(kObstacle, shortObstacle());
  const ScenarioSummary s = runScenario(scenario);
  std::cout << toText(s);  // the figures reached, in the test's log
  test::expectObstacleBelowTheBarrier(s);
}

TEST(ScenarioFigures, ObstacleWithoutFeedbackPushesHard) {
  const Scenario scenario = loadScenario(kObstacle, [] {
    auto o = shortObstacle();
    o.push_back("controller.use_contact_feedback=false");
    return o;
  }());
  const ScenarioSummary s = runScenario(scenario);
  std::cout << toText(s);  // the figures reached, in the test's log
  ASSERT_FALSE(s.plant_failed);
  EXPECT_EQ(s.max_contact_force_link, 3);
  EXPECT_GE(s.max_contact_force_N, 40.0);  // paper: 65.87 N
}

TEST(ScenarioFigures, ObstacleInRealTimeEmulationStaysBelowTheBarrier) {
  auto overrides = shortObstacle();
  overrides.push_back("controller.update_mode=real_time");
  overrides.push_back("controller.feedback_policy=true");
  const ScenarioSummary s = runScenario(loadScenario(kObstacle, overrides));
  std::cout << toText(s);  // the figures reached, in the test's log
  ASSERT_FALSE(s.plant_failed);
  EXPECT_GT(s.max_contact_force_N, 10.0);
  EXPECT_LE(s.max_contact_force_N, 15.0);
}

// The controller on what a real arm measures (plant.sensing): encoder readings of 1e-5 rad and their
// difference low-passed at 100 Hz. Every state it was given lies on the encoders' grid and its
// velocity is not the plant's, yet link 3 leans on the box below the barrier.
TEST(ScenarioFigures, ObstacleOnEncoderReadingsStaysBelowTheBarrier) {
  auto overrides = shortObstacle();
  overrides.push_back("plant.sensing={resolution: 1.0e-5, velocity_cutoff: 100}");
  const Scenario scenario = loadScenario(kObstacle, overrides);
  long off_grid = 0, velocity_differs = 0, periods = 0;
  RunOptions options;
  options.observer = [&](const PeriodRecord& r) {
    const Eigen::VectorXd& x = *r.measured_state;
    for (int i = 0; i < 7; ++i) {
      const double steps = x(i) / 1e-5;
      if (std::abs(steps - std::round(steps)) > 1e-6) ++off_grid;
    }
    if (r.tick > 0 && (x.tail(7) - r.step->v).norm() > 1e-9) ++velocity_differs;
    ++periods;
  };
  const ScenarioSummary s = runScenario(scenario, options);
  std::cout << toText(s);  // the figures reached, in the test's log
  EXPECT_EQ(off_grid, 0);
  EXPECT_GT(velocity_differs, periods / 2);
  test::expectObstacleBelowTheBarrier(s);
}

TEST(ScenarioFigures, HybridReachesThePaperFigures) {
  const ScenarioSummary s = runScenario(loadScenario(kHybrid, shortHybrid()));
  std::cout << toText(s);  // the figures reached, in the test's log
  test::expectHybridWithinThePaper(s);
}

// Without feedback the OCP has no spring: the 20 N are not regulated, which the force RMSE shows.
TEST(ScenarioFigures, HybridWithoutFeedbackDoesNotRegulateTheForce) {
  auto overrides = shortHybrid();
  overrides.push_back("controller.use_contact_feedback=false");
  const ScenarioSummary s = runScenario(loadScenario(kHybrid, overrides));
  std::cout << toText(s);  // the figures reached, in the test's log
  ASSERT_FALSE(s.plant_failed);
  EXPECT_GT(s.phase("constant_pose")->force_rmse_N, 5.0);
}

// The second arm: its files share the LWR files' segment layout, so the same shortening applies to
// the obstacle; the hybrid runs at full length (its laps are not the LWR's, 6 s of wall time).
TEST(ScenarioFigures, IiwaObstacleWithFeedbackStaysBelowTheBarrier) {
  const ScenarioSummary s = runScenario(loadScenario(test::kIiwaObstacle, shortObstacle()));
  std::cout << toText(s);  // the figures reached, in the test's log
  test::expectObstacleBelowTheBarrier(s);
}

TEST(ScenarioFigures, IiwaHybridReachesThePaperFigures) {
  const ScenarioSummary s = runScenario(loadScenario(test::kIiwaHybrid, {}));
  std::cout << toText(s);  // the figures reached, in the test's log
  test::expectHybridWithinThePaper(s);
}

}  // namespace
}  // namespace cfmpc

namespace cfmpc {
namespace {

// Rigid obstacles (README.md, "Rigid obstacles"): the obstacle scenario stopped about 3 s after its
// contact (the approach as in the file) on boxes of 1e4, 1e6 and 1e7 N/m with the box's damping ratio
// as shipped (d ∝ √k: 50 N s/m at 1e4), the plant sub-stepped as each needs. After the 50 ms of the
// impact the link's force stays within λ_max + 10 %; every update is Ok; the contact, once it has
// lasted 0.5 s, is not lost again. (The faster 4 s approach of shortObstacle does not stay within it
// at 1e7 N/m: docs/notes/rigid-contacts.md has the figures.)
struct RigidCase {
  const char* name;
  double stiffness, damping;
  int sub_steps;
};
class RigidObstacle : public ::testing::TestWithParam<RigidCase> {};

TEST_P(RigidObstacle, ForceStaysGentleAfterTheImpact) {
  const RigidCase c = GetParam();
  std::vector<std::string> overrides{"duration=8.2"};
  overrides.push_back("world.obstacles.0.material.stiffness=" + std::to_string(c.stiffness));
  overrides.push_back("world.obstacles.0.material.damping=" + std::to_string(c.damping));
  overrides.push_back("plant.sub_steps=" + std::to_string(c.sub_steps));
  const ScenarioSummary s = runScenario(loadScenario(kObstacle, overrides));
  std::cout << toText(s);
  ASSERT_FALSE(s.plant_failed);
  ASSERT_EQ(s.onset.link, 3);
  EXPECT_GT(s.onset.max_after_impact_N, 10.0) << "the arm must really lean on the box";
  EXPECT_LE(s.onset.max_after_impact_N, 16.5);  // λ_max = 15 N + 10 %
  ASSERT_EQ(s.status_counts.size(), 1u);
  EXPECT_EQ(s.status_counts[0].first, "ok");
  EXPECT_FALSE(std::isnan(s.onset.settled_time_s));
  EXPECT_EQ(s.onset.losses_after_settling, 0);
}

INSTANTIATE_TEST_SUITE_P(Stiffness, RigidObstacle,
                         ::testing::Values(RigidCase{"foam_1e4", 1e4, 50.0, 10}, RigidCase{"hard_1e6", 1e6, 500.0, 20},
                                           RigidCase{"steel_1e7", 1e7, 1581.0, 40}),
                         [](const ::testing::TestParamInfo<RigidCase>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace cfmpc

#pragma once
// The paper's two scenarios shortened by overrides, through the same contacts (link 3 on the box;
// the wall at the end effector and the hand on link 3), and the paper's figures as bounds on them:
// what the figure tests run and check, on either plant.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cfmpc/scenario/scenario_summary.hpp"

namespace cfmpc::test {

inline const std::string kObstacle = CFMPC_SCENARIO_DIR "/obstacle.yaml";
inline const std::string kHybrid = CFMPC_SCENARIO_DIR "/hybrid.yaml";
// The same two experiments on the second arm, the KUKA LBR iiwa 14 (models/iiwa14.md).
inline const std::string kIiwaObstacle = CFMPC_SCENARIO_DIR "/iiwa_obstacle.yaml";
inline const std::string kIiwaHybrid = CFMPC_SCENARIO_DIR "/iiwa_hybrid.yaml";

// Scenario 1 in 7 s: the line to the unreachable target takes 4 s instead of 8, so contact comes earlier.
inline std::vector<std::string> shortObstacle() {
  return {"duration=7.0", "reference.segments.1.end=5.0", "reference.segments.2.start=5.0",
          "reference.segments.2.end=7.0"};
}

// Scenario 2 in 20 s: laps of 6.25 s instead of 12.5 s (twice the speed, so a harder test of the
// tracking), the hand on link 3 during the second lap, then the constant pose.
inline std::vector<std::string> shortHybrid() {
  const std::string start = "[0.597, 0.0, 0.564274]";
  const std::string circle = "center: [0.597, 0.0, 0.514274], radius: 0.05, phase: 1.5707963267948966, laps: 1";
  return {
      "duration=20.0",
      "reference.segments=[{kind: hold, start: 0.0, end: 0.5, position: [0.565232, 0.0, 0.564274]},"
      " {kind: line, start: 0.5, end: 3.5, from: [0.565232, 0.0, 0.564274], to: " + start + "},"
      " {kind: hold, start: 3.5, end: 4.5, position: " + start + "},"
      " {kind: circle, start: 4.5, end: 10.75, " + circle + "},"
      " {kind: hold, start: 10.75, end: 11.25, position: " + start + "},"
      " {kind: circle, start: 11.25, end: 17.5, " + circle + "},"
      " {kind: hold, start: 17.5, end: 20.0, position: " + start + "}]",
      "world.hands.0.path=[{time: 0.0, position: [0.089, 0.40, 0.597]}, {time: 11.5, position: [0.089, 0.25, 0.597]},"
      " {time: 13.0, position: [0.089, 0.085, 0.597]}, {time: 15.5, position: [0.089, 0.085, 0.597]},"
      " {time: 17.0, position: [0.089, 0.40, 0.597]}]",
      "metrics.phases=[{name: circle, start: 4.5, end: 10.75, position_axes: [y, z], force_link: 7, force_axes: [x]},"
      " {name: circle_with_human, start: 11.25, end: 17.5, position_axes: [y, z], force_link: 7, force_axes: [x], human_link: 3},"
      " {name: constant_pose, start: 18.5, end: 20.0, position_axes: [y, z], force_link: 7, force_axes: [x]}]",
  };
}

// Scenario 1 with feedback: link 3 leans on the box, below the barrier's λ_max, every update Ok.
inline void expectObstacleBelowTheBarrier(const ScenarioSummary& s) {
  ASSERT_FALSE(s.plant_failed);
  EXPECT_EQ(s.max_contact_force_link, 3);  // the box touches link 3, as in the paper
  EXPECT_GT(s.max_contact_force_N, 10.0) << "the arm must really lean on the box";
  EXPECT_LE(s.max_contact_force_N, 15.0);  // paper: 14.74 N against λ_max = 15 N
  ASSERT_EQ(s.status_counts.size(), 1u);
  EXPECT_EQ(s.status_counts[0].first, "ok");
}

// Scenario 2 with feedback: the paper's RMSEs per phase, the hand pressing link 3 and kept below 15 N.
inline void expectHybridWithinThePaper(const ScenarioSummary& s) {
  ASSERT_FALSE(s.plant_failed);
  const PhaseSummary* circle = s.phase("circle");
  const PhaseSummary* human = s.phase("circle_with_human");
  const PhaseSummary* still = s.phase("constant_pose");
  ASSERT_TRUE(circle && human && still);
  EXPECT_LE(circle->position_rmse_cm, 0.86);
  EXPECT_LE(circle->force_rmse_N, 0.58);
  EXPECT_LE(human->position_rmse_cm, 1.14);
  EXPECT_LE(human->force_rmse_N, 0.89);
  EXPECT_GT(human->max_human_force_N, 5.0) << "the hand must really press link 3";
  EXPECT_LE(human->max_human_force_N, 15.0);
  EXPECT_LE(s.max_contact_force_N, 15.0);  // links 1..6
  EXPECT_LE(still->position_rmse_cm, 0.20);
  EXPECT_LE(still->force_rmse_N, 0.10);
}

}  // namespace cfmpc::test

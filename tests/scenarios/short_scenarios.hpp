#pragma once
// The paper's two scenarios shortened by overrides, through the same contacts (link 3 on the box;
// the wall at the end effector and the hand on link 3): what the figure tests run, on either plant.

#include <string>
#include <vector>

namespace cfmpc::test {

inline const std::string kObstacle = CFMPC_SCENARIO_DIR "/obstacle.yaml";
inline const std::string kHybrid = CFMPC_SCENARIO_DIR "/hybrid.yaml";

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

}  // namespace cfmpc::test

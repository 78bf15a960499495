#!/usr/bin/env bash
# Runs the paper's two scenarios (each with and without contact feedback) with two builds of
# cfmpc_scenario, each on its own source tree's scenario files, and compares their summary.json
# (without its wall-clock fields) and log.csv (without its solve_time_ms column) byte for byte.
# Exits 1 if any differs. For a change that must not change the figures (a restructuring):
#
#   git worktree add /tmp/base <commit> && cmake -S /tmp/base -B /tmp/base/build && cmake --build /tmp/base/build --target cfmpc_scenario
#   scripts/compare-scenarios.sh /tmp/base/build build
#   scripts/compare-scenarios.sh --all /tmp/base/build build   # also: feedback from the joint torques,
#                                                              # and both files on MuJoCo (μ = 1)
set -euo pipefail
all=0
[ "${1:-}" = --all ] && { all=1; shift; }
[ $# -eq 2 ] || { echo "usage: $0 [--all] OLD_BUILD_DIR NEW_BUILD_DIR" >&2; exit 2; }
source_of() { sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$1/CMakeCache.txt"; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# Without the wall-clock fields, and without the offset-free MPC's "disturbance" section, which an
# older build does not write (the commas of the lines before it dropped alike on both sides).
strip_summary() { grep -v '"solve_time_median_ms"\|"solve_time_max_ms"\|^  "disturbance"' "$1" | sed 's/,$//'; }
strip_log() {  # drop the solve_time_ms column
  awk -F, -v OFS=, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "solve_time_ms") c = i }
                    { line = ""; for (i = 1; i <= NF; ++i) if (i != c) line = line (line == "" ? "" : OFS) $i; print line }' "$1"
}
status=0
cases=("obstacle:obstacle.yaml" "obstacle_without_feedback:obstacle.yaml --no-contact-feedback"
       "hybrid:hybrid.yaml" "hybrid_without_feedback:hybrid.yaml --no-contact-feedback")
if [ "$all" = 1 ]; then
  mu1="--set world.obstacles.0.material.friction_coefficient=1"
  cases+=("obstacle_proprioceptive:obstacle.yaml --set feedback.mode=proprioceptive"
          "hybrid_proprioceptive:hybrid.yaml --set feedback.mode=proprioceptive"
          "obstacle_mujoco:obstacle.yaml --plant mujoco $mu1"
          "hybrid_mujoco:hybrid.yaml --plant mujoco $mu1 --set world.hands.0.material.friction_coefficient=1"
          "hybrid_mujoco_proprioceptive:hybrid.yaml --plant mujoco --set feedback.mode=proprioceptive $mu1 --set world.hands.0.material.friction_coefficient=1")
fi
for case in "${cases[@]}"; do
  name=${case%%:*}
  read -r -a args <<< "${case#*:}"
  for side in old new; do
    build=$1; [ "$side" = new ] && build=$2
    "$build/cfmpc_scenario" "$(source_of "$build")/examples/scenarios/${args[0]}" "${args[@]:1}" --no-plots \
      --out "$out/$side/$name" > "$out/$side-$name.txt" 2>&1 &
  done
  wait
  for side in old new; do
    [ -s "$out/$side/$name/summary.json" ] && [ -s "$out/$side/$name/log.csv" ] ||
      { echo "$name: the $side build wrote no summary.json or log.csv:"; cat "$out/$side-$name.txt"; exit 1; }
  done
  for file in summary.json log.csv; do
    strip=strip_summary; [ "$file" = log.csv ] && strip=strip_log
    if cmp -s <($strip "$out/old/$name/$file") <($strip "$out/new/$name/$file"); then
      echo "$name: $file identical (but its wall-clock times)"
    else
      echo "$name: $file DIFFERS"; status=1
    fi
  done
done
exit "$status"

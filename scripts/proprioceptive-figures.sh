#!/usr/bin/env bash
# Contact feedback from the joint torques alone (README.md, "Feedback from the joint torques"): both
# scenario files at full length with feedback.mode: proprioceptive, on the built-in plant (three
# seeds of the sensor noise and the filter) and, where cfmpc_scenario has it, on MuJoCo (friction
# μ = 1; μ = 1 with the LWR's model errors; the hybrid also frictionless), beside the same runs with the MCP-EP-like channel
# (feedback.mode: estimator) for the estimation-accuracy table.
#
#   scripts/proprioceptive-figures.sh [BUILD_DIR] [OUT_DIR]   # defaults: build, out/proprioceptive-figures
#
# Writes OUT_DIR/<variant>_<scenario>/ and the tables OUT_DIR/table.md.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-out/proprioceptive-figures}
mkdir -p "$out"
proprioceptive=(--set feedback.mode=proprioceptive)
frictionless=(--set world.obstacles.0.material.friction_coefficient=0 --set world.hands.0.material.friction_coefficient=0)
frictional() {  # scenario: μ = 1 on its box or wall, and on the hybrid's hand
  echo --set world.obstacles.0.material.friction_coefficient=1
  [ "$1" = hybrid ] && echo --set world.hands.0.material.friction_coefficient=1
  return 0
}
# The LWR's model errors, as scripts/mujoco-figures.sh applies them.
errors=(--set plant.joint_damping=0.5 --set plant.armature=0.05 --set plant.friction_loss=0.5 --set plant.mass_scale=1.05)

run() {  # variant scenario flags...
  local variant=$1 scenario=$2
  shift 2
  local dir="$out/${variant}_${scenario}"
  "$build/cfmpc_scenario" "examples/scenarios/$scenario.yaml" --out "$dir" --no-plots "$@" > "$dir.txt" 2>&1 ||
    { echo "failed: $dir (see $dir.txt)"; cat "$dir.txt"; exit 1; }
  echo "$dir: $(grep -o 'max contact force on the body: [0-9.]* N' "$dir.txt")"
}

mujoco=0
compgen -G "$build/libcfmpc_mujoco*" > /dev/null && mujoco=1
for scenario in obstacle hybrid; do
  run builtin_estimator "$scenario" &
  run builtin_proprioceptive "$scenario" "${proprioceptive[@]}"
  wait
  run builtin_proprioceptive_seed2 "$scenario" "${proprioceptive[@]}" --set feedback.seed=2 &
  run builtin_proprioceptive_seed3 "$scenario" "${proprioceptive[@]}" --set feedback.seed=3
  wait
  if [ "$mujoco" = 1 ]; then
    mapfile -t mu1 < <(frictional "$scenario" | tr ' ' '\n')
    run mujoco_estimator "$scenario" --plant mujoco "${mu1[@]}" &
    run mujoco_proprioceptive "$scenario" --plant mujoco "${mu1[@]}" "${proprioceptive[@]}"
    wait
    run mujoco_lwr_errors_estimator "$scenario" --plant mujoco "${mu1[@]}" "${errors[@]}" &
    run mujoco_lwr_errors_proprioceptive "$scenario" --plant mujoco "${mu1[@]}" "${errors[@]}" "${proprioceptive[@]}"
    wait
    if [ "$scenario" = hybrid ]; then
      run mujoco_frictionless_estimator "$scenario" --plant mujoco "${frictionless[@]}" &
      run mujoco_frictionless_proprioceptive "$scenario" --plant mujoco "${frictionless[@]}" "${proprioceptive[@]}"
      wait
    fi
  fi
done
/usr/bin/python3 scripts/proprioceptive_figures_report.py "$out"

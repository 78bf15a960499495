#!/usr/bin/env bash
# Contact feedback from the arm's own sensors (README.md, "Feedback from the arm's own sensors"):
# both scenario files at full length with feedback.mode: proprioceptive, from the joint torques
# alone and from the joint torques with the base force/torque sensor, on the built-in plant and,
# where cfmpc_scenario has it, on MuJoCo (friction μ = 1), seeds 1–5 of the sensor noise and the
# filter; MuJoCo μ = 1 with the LWR's model errors and the hybrid also frictionless (seed 1); the
# hybrid with the base sensor and no link_penalty prior; beside the same runs with the MCP-EP-like
# channel (feedback.mode: estimator) for the estimation-accuracy table.
#
#   scripts/proprioceptive-figures.sh [BUILD_DIR] [OUT_DIR]   # defaults: build, out/proprioceptive-figures
#
# Writes OUT_DIR/<variant>_<scenario>/ and the tables OUT_DIR/table.md. About 3 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-out/proprioceptive-figures}
seeds=${SEEDS:-1 2 3 4 5}
mkdir -p "$out"
joints=(--set feedback.mode=proprioceptive)
base=(--set feedback.mode=proprioceptive --set feedback.proprioceptive.base_sensor=true)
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
  mapfile -t mu1 < <(frictional "$scenario" | tr ' ' '\n')
  run builtin_estimator "$scenario" &
  [ "$mujoco" = 1 ] && run mujoco_estimator "$scenario" --plant mujoco "${mu1[@]}"
  wait
  for seed in $seeds; do
    run "builtin_joints_seed$seed" "$scenario" "${joints[@]}" --set feedback.seed="$seed" &
    run "builtin_base_seed$seed" "$scenario" "${base[@]}" --set feedback.seed="$seed"
    wait
    if [ "$mujoco" = 1 ]; then
      run "mujoco_joints_seed$seed" "$scenario" --plant mujoco "${mu1[@]}" "${joints[@]}" --set feedback.seed="$seed" &
      run "mujoco_base_seed$seed" "$scenario" --plant mujoco "${mu1[@]}" "${base[@]}" --set feedback.seed="$seed"
      wait
    fi
  done
  if [ "$mujoco" = 1 ]; then
    run mujoco_lwr_errors_estimator "$scenario" --plant mujoco "${mu1[@]}" "${errors[@]}" &
    run mujoco_lwr_errors_joints "$scenario" --plant mujoco "${mu1[@]}" "${errors[@]}" "${joints[@]}"
    wait
    run mujoco_lwr_errors_base "$scenario" --plant mujoco "${mu1[@]}" "${errors[@]}" "${base[@]}"
    if [ "$scenario" = hybrid ]; then
      run mujoco_frictionless_estimator "$scenario" --plant mujoco "${frictionless[@]}" &
      run mujoco_frictionless_joints "$scenario" --plant mujoco "${frictionless[@]}" "${joints[@]}"
      wait
      run mujoco_frictionless_base "$scenario" --plant mujoco "${frictionless[@]}" "${base[@]}"
    fi
  fi
  if [ "$scenario" = hybrid ]; then  # the base sensor without the task's prior on where its contact is
    unpenalized=(--set "feedback.proprioceptive.link_penalty=[0, 0, 0, 0, 0, 0, 0]")
    run builtin_base_no_link_penalty "$scenario" "${base[@]}" "${unpenalized[@]}" &
    [ "$mujoco" = 1 ] && run mujoco_base_no_link_penalty "$scenario" --plant mujoco "${mu1[@]}" "${base[@]}" "${unpenalized[@]}"
    wait
  fi
done
/usr/bin/python3 scripts/proprioceptive_figures_report.py "$out"

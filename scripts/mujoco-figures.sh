#!/usr/bin/env bash
# The paper's table on the MuJoCo plant (README.md, "On MuJoCo"): both scenario files at full length
# on the built-in plant and on MuJoCo, with friction μ = 1 on every contact (the box, the wall, the
# hand) and frictionless (as shipped: a material without friction_coefficient has none), and on
# MuJoCo with μ = 1 and the model errors a real LWR has (damping 0.5 N m s/rad, armature
# 0.05 kg m², friction loss 0.5 N m on every joint, masses +5 %).
#
#   scripts/mujoco-figures.sh [BUILD_DIR] [OUT_DIR]      # defaults: build, out/mujoco-figures
#
# Writes OUT_DIR/<variant>_{obstacle,obstacle_no_feedback,hybrid}/ and the table OUT_DIR/table.md.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-out/mujoco-figures}
mkdir -p "$out"
frictional=(--set world.obstacles.0.material.friction_coefficient=1)
frictionless=(--set world.obstacles.0.material.friction_coefficient=0)
errors=(--set plant.joint_damping=0.5 --set plant.armature=0.05 --set plant.friction_loss=0.5 --set plant.mass_scale=1.05)

run() {  # variant scenario extra-flags...
  local variant=$1 scenario=$2
  shift 2
  local dir="$out/${variant}_${scenario}"
  [[ " $* " == *" --no-contact-feedback "* ]] && dir="${dir}_no_feedback"
  local flags=("$@")
  [ "$scenario" = hybrid ] && [[ " $* " == *"friction_coefficient=0"* ]] && flags+=(--set world.hands.0.material.friction_coefficient=0)
  [ "$scenario" = hybrid ] && [[ " $* " == *"friction_coefficient=1"* ]] && flags+=(--set world.hands.0.material.friction_coefficient=1)
  "$build/cfmpc_scenario" "examples/scenarios/$scenario.yaml" --out "$dir" --no-plots "${flags[@]}" > "$dir.txt" 2>&1 ||
    { echo "failed: $dir (see $dir.txt)"; cat "$dir.txt"; exit 1; }
  echo "$dir: $(grep -o 'max contact force on the body: [0-9.]* N' "$dir.txt")"
}

for scenario in obstacle hybrid; do
  for feedback in "" --no-contact-feedback; do
    [ "$scenario" = hybrid ] && [ -n "$feedback" ] && continue
    run builtin "$scenario" $feedback &
    run mujoco "$scenario" --plant mujoco $feedback "${frictional[@]}"
    wait
    run mujoco_frictionless "$scenario" --plant mujoco $feedback "${frictionless[@]}" &
    run mujoco_lwr_errors "$scenario" --plant mujoco $feedback "${frictional[@]}" "${errors[@]}"
    wait
  done
done
/usr/bin/python3 scripts/mujoco_figures_report.py "$out"

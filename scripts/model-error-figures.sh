#!/usr/bin/env bash
# The arm's own model errors (README.md, "Model errors: the offset-free MPC"): both scenario files at
# full length on both plants and in both feedback modes, with the offset-free MPC's disturbance
# estimate on (`--set disturbance.enabled=true`, the shipped files' `disturbance:` settings) and off (as shipped),
# for the arm as modelled, the LWR's errors, payloads of 0.3 and 1 kg at the flange, and five test
# points drawn once across the range (seed 2412: a payload of 0.2-2 kg with its center anywhere within
# 10 cm of the flange, each link's mass off by up to ±10 %, the LWR's joint errors on some).
#
#   scripts/model-error-figures.sh [BUILD_DIR] [OUT_DIR]    # defaults: build, out/model-error-figures
#   VARIANTS="nominal p1" MODES=estimator PLANTS=mujoco scripts/model-error-figures.sh   # a subset
#   FEATURES=on EXTRA="--set disturbance.memory=60" scripts/model-error-figures.sh   # only "on", more flags
#
# On MuJoCo the obstacle's box has friction μ = 1, as the runs that found the failures had; the hybrid
# runs frictionless there, as on the built-in plant (friction at the contact is another matter). The
# built-in plant models joint damping but no rotor inertia or friction loss: its "LWR's errors" are the
# damping and the masses. Writes OUT_DIR/<plant>_<mode>_<variant>_<scenario>_<on|off>/ and OUT_DIR/table.md.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-out/model-error-figures}
mkdir -p "$out"
variants=${VARIANTS:-"nominal lwr p03 p1 tp1 tp2 tp3 tp4 tp5"}
modes=${MODES:-"estimator proprioceptive"}
plants=${PLANTS:-"builtin mujoco"}
features=${FEATURES:-"on off"}
read -r -a extra <<< "${EXTRA:-}"

payload() {  # mass center...: a payload at the flange, its center in the flange's frame
  echo "--set" "plant.payload={mass: $1, center: [$2, $3, $4], frame: lwr_flange}"
}
joints() {  # plant: the LWR's joint errors the plant can model
  if [ "$1" = mujoco ]; then
    echo --set plant.joint_damping=0.5 --set plant.armature=0.05 --set plant.friction_loss=0.5
  else
    echo --set plant.joint_damping=0.5
  fi
}
flags_of() {  # variant plant
  case "$1" in
    nominal) ;;
    lwr) echo "$(joints "$2") --set plant.mass_scale=1.05" ;;
    p03) payload 0.3 0 0 0.05 ;;
    p1) payload 1.0 0 0 0.05 ;;
    tp1) echo "$(payload 0.81 -0.013 -0.032 0.085) --set plant.link_mass_scale=[1.01,0.99,1.072,1.064,0.906,0.92,1.098]" ;;
    tp2) echo "$(payload 1.15 -0.015 -0.05 -0.062) --set plant.link_mass_scale=[0.938,1.053,0.952,1.093,1.002,0.959,1.097] $(joints "$2")" ;;
    tp3) echo "$(payload 0.45 -0.039 0.012 0.045) --set plant.link_mass_scale=[1.09,1.021,0.96,1.063,0.932,0.962,1.041]" ;;
    tp4) echo "$(payload 1.24 0.065 0.011 -0.06) --set plant.link_mass_scale=[1.01,0.985,1.093,1.084,0.947,1.08,1.082]" ;;
    tp5) echo "$(payload 2.0 0 0.0707 0.0707) --set plant.link_mass_scale=[1.1,1.1,1.1,1.1,1.1,1.1,1.1] $(joints "$2")" ;;
    # Four more, drawn after the design was fixed (seed 2512), to check it where it was not tuned:
    # VARIANTS="fp1 fp2 fp3 fp4".
    fp1) echo "$(payload 1.5 -0.076 -0.004 0.029) --set plant.link_mass_scale=[0.907,1.03,0.988,1.016,1.025,1.066,1.09] $(joints "$2")" ;;
    fp2) echo "$(payload 1.89 0.055 0.04 -0.037) --set plant.link_mass_scale=[0.923,0.939,1.066,0.933,0.913,0.945,0.972]" ;;
    fp3) echo "$(payload 0.48 -0.057 0.009 0.06) --set plant.link_mass_scale=[1.063,1.058,1.002,0.938,1.098,0.988,1.035] $(joints "$2")" ;;
    fp4) echo "$(payload 0.65 -0.044 -0.007 -0.084) --set plant.link_mass_scale=[1.022,0.983,1.057,0.998,1.059,1.048,0.95] $(joints "$2")" ;;
    *) echo "model-error-figures.sh: unknown variant $1" >&2; exit 2 ;;
  esac
}

run() {  # plant mode variant scenario on|off
  local plant=$1 mode=$2 variant=$3 scenario=$4 feature=$5
  local dir="$out/${plant}_${mode}_${variant}_${scenario}_${feature}"
  local -a flags
  read -r -a flags <<< "$(flags_of "$variant" "$plant")"
  # The payload's map holds spaces: rebuild it as one argument.
  local -a args=()
  local i=0
  while [ $i -lt ${#flags[@]} ]; do
    if [ "${flags[$i]}" = --set ] && [[ "${flags[$((i + 1))]}" == plant.payload=* ]]; then
      local value="${flags[$((i + 1))]}"
      i=$((i + 2))
      while [[ "$value" != *"}" ]]; do value="$value ${flags[$i]}"; i=$((i + 1)); done
      args+=(--set "$value")
    else
      args+=("${flags[$i]}")
      i=$((i + 1))
    fi
  done
  [ "$plant" = mujoco ] && args+=(--plant mujoco)
  [ "$plant" = mujoco ] && [ "$scenario" = obstacle ] && args+=(--set world.obstacles.0.material.friction_coefficient=1)
  [ "$mode" = proprioceptive ] && args+=(--set feedback.mode=proprioceptive)
  args+=(--set "disturbance.enabled=$([ "$feature" = on ] && echo true || echo false)" "${extra[@]}")
  "$build/cfmpc_scenario" "examples/scenarios/$scenario.yaml" --out "$dir" --no-plots "${args[@]}" > "$dir.txt" 2>&1 ||
    { echo "failed: $dir (see $dir.txt)"; cat "$dir.txt"; exit 1; }
}

mujoco=0
compgen -G "$build/libcfmpc_mujoco*" > /dev/null && mujoco=1
for plant in $plants; do
  [ "$plant" = mujoco ] && [ "$mujoco" = 0 ] && { echo "no MuJoCo plant in $build: skipping it"; continue; }
  for mode in $modes; do
    for variant in $variants; do
      for scenario in obstacle hybrid; do
        for feature in $features; do run "$plant" "$mode" "$variant" "$scenario" "$feature" & done
        [ "$features" = on ] || wait
      done
      wait
      echo "done: $plant $mode $variant"
    done
  done
done
/usr/bin/python3 scripts/model_error_figures_report.py "$out"

#!/usr/bin/env bash
# The obstacle scenario on boxes from soft foam to steel (README.md, "Rigid obstacles"): true
# stiffness 1e3 ... 1e7 N/m, with and without contact feedback, in two damping conventions:
#   ratio: the shipped box's damping ratio kept (d = 50 N s/m · √(k / 1e4); restitution ≈ 0.8 on the
#          10.9 kg that link 3's contact normal sees), as a real object's damping grows with its stiffness;
#   fixed: the shipped 50 N s/m whatever the stiffness (restitution → 0.99 at 1e7 N/m).
# The plant's sub-step is refined where the stiffest materials need it (the simulator refuses a
# material it cannot integrate and says how many sub-steps it needs).
#
#   scripts/stiffness-sweep.sh [BUILD_DIR] [OUT_DIR]      # defaults: build, out/stiffness-sweep
#   PLANT=mujoco scripts/stiffness-sweep.sh ...           # on the MuJoCo plant, with friction μ = 1
#                                                         # on the box, and its own rigid contact
#                                                         # (stiffness: mujoco_default) too
#   FRICTION=μ ...                                        # the box's friction (default: none built
#                                                         # in, 1 on MuJoCo)
#
# Writes OUT_DIR/<damping>_<stiffness>_{feedback,no_feedback}/ (summary.json, log.csv), the table
# OUT_DIR/sweep.md and the plot OUT_DIR/stiffness_sweep.png (gnuplot).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-out/stiffness-sweep}
mkdir -p "$out"
scenario=examples/scenarios/obstacle.yaml
plant=${PLANT:-builtin}
friction=${FRICTION:-$([ "$plant" = mujoco ] && echo 1 || echo 0)}

sub_steps() {  # stiffness damping-convention → plant sub-steps per 1 ms
  case "$1:$2" in
    1e6:ratio) echo 20 ;;
    1e7:ratio) echo 40 ;;
    1e7:fixed) echo 20 ;;
    *) echo 10 ;;
  esac
}

for convention in ratio fixed; do
  for k in 1e3 1e4 1e5 1e6 1e7; do
    if [ "$convention" = ratio ]; then
      d=$(awk -v k="$k" 'BEGIN { printf "%.4g", 50 * sqrt(k / 1e4) }')
    else
      d=50
    fi
    for feedback in feedback no_feedback; do
      dir="$out/${convention}_${k}_${feedback}"
      flags=()
      [ "$feedback" = no_feedback ] && flags+=(--no-contact-feedback)
      "$build/cfmpc_scenario" "$scenario" --plant "$plant" "${flags[@]}" --out "$dir" --no-plots \
        --set "world.obstacles.0.material.stiffness=$k" --set "world.obstacles.0.material.damping=$d" \
        --set "world.obstacles.0.material.friction_coefficient=$friction" \
        --set "plant.sub_steps=$(sub_steps "$k" "$convention")" --set log_every=2 > "$dir.txt" 2>&1 ||
        { echo "failed: $dir (see $dir.txt)"; cat "$dir.txt"; exit 1; }
      echo "$convention k=$k d=$d $feedback: $(grep -o 'onset on link.*' "$dir.txt" || echo 'no contact')"
    done
  done
done
if [ "$plant" = mujoco ]; then
  for feedback in feedback no_feedback; do
    dir="$out/rigid_default_${feedback}"
    flags=()
    [ "$feedback" = no_feedback ] && flags+=(--no-contact-feedback)
    "$build/cfmpc_scenario" "$scenario" --plant mujoco "${flags[@]}" --out "$dir" --no-plots \
      --set "world.obstacles.0.material={stiffness: mujoco_default, friction_coefficient: $friction}" --set log_every=2 > "$dir.txt" 2>&1 ||
      { echo "failed: $dir (see $dir.txt)"; cat "$dir.txt"; exit 1; }
    echo "MuJoCo's rigid default $feedback: $(grep -o 'onset on link.*' "$dir.txt" || echo 'no contact')"
  done
fi
/usr/bin/python3 scripts/stiffness_sweep_report.py "$out"
if command -v gnuplot > /dev/null; then
  (cd "$out" && gnuplot stiffness_sweep.gp) && echo "wrote $out/stiffness_sweep.png"
fi

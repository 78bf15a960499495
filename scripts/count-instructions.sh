#!/usr/bin/env bash
# Instructions executed by ONE MPC update (cfmpc::Controller::update on the benchmark OCP, the protocol
# of cfmpc_bench_mpc), counted by callgrind: the mean over the 299 warm-started updates of an episode,
# after its cold first update. Instruction counts do not depend on the clock, the cache or other
# processes, so unlike timings they compare across machines and noisy runs (for the same compiler,
# flags and libraries).
#
# Usage: scripts/count-instructions.sh [BUILD_DIR]        (default: build)
#   needs valgrind (Debian: apt-get install valgrind) and BUILD_DIR/benchmarks/cfmpc_count_update
#   (cmake --build BUILD_DIR --target cfmpc_count_update), best from a Release build.
set -euo pipefail

build_dir="${1:-build}"
driver="$build_dir/benchmarks/cfmpc_count_update"
command -v valgrind > /dev/null || { echo "valgrind not found (Debian: apt-get install valgrind)" >&2; exit 1; }
[[ -x "$driver" ]] || { echo "$driver not found: cmake --build $build_dir --target cfmpc_count_update" >&2; exit 1; }

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# Instructions per counted update, and the mean solver iterations, for CONTACTS and MAX_ITERATIONS.
count() {
  local out="$work/callgrind.$1.$2"
  valgrind --tool=callgrind --callgrind-out-file="$out" --toggle-collect='*countedUpdate*' \
    "$driver" "$1" "$2" > "$work/stdout" 2> "$work/stderr" || { cat "$work/stderr" >&2; exit 1; }
  local updates iterations total
  updates="$(awk '/^counted_updates/ {print $2}' "$work/stdout")"
  iterations="$(awk '/^mean_solver_iterations/ {print $2}' "$work/stdout")"
  total="$(awk '/^(summary|totals):/ {print $2; exit}' "$out")"
  echo "$((total / updates)) $iterations"
}

echo "instructions per MPC update (callgrind Ir, mean of 299 warm updates; $driver)"
echo "| contacts | one Box-FDDP iteration | converged (≤ 10 iterations) | mean iterations, converged |"
echo "|---|---|---|---|"
for contacts in 0 1 2; do
  read -r one _ < <(count "$contacts" 1)
  read -r converged iterations < <(count "$contacts" 10)
  echo "| $contacts | $one | $converged | $iterations |"
done

#!/usr/bin/env bash
# Builds the real-time runner's tests with ThreadSanitizer and runs them; any report fails the run.
#
#   scripts/test-tsan.sh [BUILD_DIR]     (default: build-tsan in the source tree)
#
# JOBS sets the build parallelism (default: all cores). The closed-loop tests run in real time, a few
# seconds each, so the whole run takes about as long as building the library with TSan.
set -euo pipefail

source_dir="$(cd "$(dirname "$0")/.." && pwd)"
build_dir="${1:-$source_dir/build-tsan}"
jobs="${JOBS:-$(nproc)}"

mkdir -p "$build_dir"
cmake -S "$source_dir" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCFMPC_SANITIZE=thread \
  -DCFMPC_BUILD_BENCHMARKS=OFF -DCFMPC_BUILD_EXAMPLES=OFF > "$build_dir/configure.log" 2>&1 ||
  { cat "$build_dir/configure.log"; exit 1; }
cmake --build "$build_dir" --target test_mpc_real_time_runner -j "$jobs"

# halt_on_error: the first race fails the run; second_deadlock_stack: both stacks of a lock inversion.
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 ${TSAN_OPTIONS:-}"
"$build_dir/tests/mpc/test_mpc_real_time_runner" --gtest_brief=0
echo "test-tsan: no ThreadSanitizer report"

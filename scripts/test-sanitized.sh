#!/usr/bin/env bash
# Builds the library and the tests of everything cfmpc takes from outside or runs in real time with
# AddressSanitizer (with LeakSanitizer) and UndefinedBehaviorSanitizer, runs them, and fails on any
# failed test or any sanitizer report. See docs/notes/sanitizers.md for what is built and why.
#
#   scripts/test-sanitized.sh [BUILD_DIR]      (default: build-asan; reused if it exists)
#
# Environment: JOBS (default 2) for the build and for ctest; FUZZ_SECONDS (default 0): when > 0,
# the libFuzzer targets are then run that long each (scripts/run-fuzzers.sh) on the same
# instrumented build. Clang builds it (libFuzzer needs it), so the library is instrumented once for
# the sanitized tests and the fuzzers; CI runs both that way.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build-asan}
jobs=${JOBS:-2}
fuzz_seconds=${FUZZ_SECONDS:-0}
if [ -f "$build_dir/CMakeCache.txt" ] && ! grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang' "$build_dir/CMakeCache.txt"; then
  echo "test-sanitized.sh: $build_dir was configured with another compiler than Clang; remove it or name another" >&2
  exit 2
fi

# The inputs from outside (URDF and scenario loaders, the fuzz corpora and regressions, the scenario
# binary on good and bad files), the dynamics' argument-size checks (their death tests need a build
# without NDEBUG) and the real-time path (solver, box-QP, node model with contacts,
# controller faults and its Eigen no-malloc run, simulator, the multi-threaded runner, the contact
# estimator: momentum observer, least squares, particle filter, the proprioceptive channel; the
# offset-free MPC: the gravity identification, the disturbance estimate, the joint torque feedback).
# Not here: the dynamics-vs-KDL/MuJoCo comparisons, the cost and scenario-figure tests, the examples
# and the load-data determination's (offline, 165 s instrumented: minutes of simulated holds), whose
# code these already run, so that CI stays within its time (docs/notes/sanitizers.md).
test_binaries=(
  test_model_urdf test_scenario_loader test_dynamics_argument_size
  test_solver_box_qp test_solver_box_fddp test_ocp_contact_dynamics_action
  test_mpc_controller_faults test_mpc_controller_eigen_no_malloc test_mpc_real_time_runner test_sim_simulator
  test_estimation_momentum_observer test_estimation_nonnegative_least_squares test_estimation_contact_particle_filter
  test_estimation_gravity_parameter_estimator test_estimation_disturbance_estimator test_estimation_joint_torque_feedback
  test_sim_proprioceptive_feedback
)
other_targets=(fuzz_replay_urdf fuzz_replay_scenario fuzz_replay_contact_feedback cfmpc_scenario cfmpc_fuzzers)
all_targets="$(IFS=';'; echo "${test_binaries[*]};${other_targets[*]}")"

# -O1 without -g: an instrumented translation unit of this code base compiles about 2x slower than
# the Release one at -O1, 5x at -O2 -g (the controller's TU: 110 s at -O1 -DNDEBUG, 240 s at -O1 -g, against 50 s
# Release), and reports still name the functions. No -DNDEBUG: assert() and Eigen's index and size
# assertions stay on; they catch out-of-range accesses inside fixed-size Eigen objects, which ASan
# cannot see (they stay inside one object).
CC=clang CXX=clang++ cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1" \
  -DCFMPC_SANITIZE=address,undefined -DCFMPC_BUILD_FUZZERS=ON -DCFMPC_BUILD_BENCHMARKS=OFF -DCFMPC_BUILD_EXAMPLES=OFF \
  "-DCFMPC_SANITIZED_TARGETS=$all_targets" > /dev/null

# Reports go to files as well as failing the process: a test that expects its binary to fail
# (WILL_FAIL) or a binary run by a CMake script would otherwise hide a report behind its exit code.
# The build runs the test binaries too (gtest_discover_tests lists their tests), so this covers it.
reports=$PWD/$build_dir/sanitizer-reports
rm -rf "$reports"
mkdir -p "$reports"
export ASAN_OPTIONS="log_path=$reports/asan:detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="log_path=$reports/ubsan:print_stacktrace=1:halt_on_error=1"

cmake --build "$build_dir" -j"$jobs" --target cfmpc_sanitized_targets

status=0
for name in "${test_binaries[@]}"; do
  binary=$(find "$build_dir/tests" -type f -name "$name" -perm -u+x | head -n 1)
  [[ -n "$binary" ]] || { echo "test-sanitized.sh: $name was not built" >&2; exit 1; }
  echo "== $name"
  "$binary" --gtest_brief=1 || status=1
done
echo "== fuzz replays and the scenario binary"
ctest --test-dir "$build_dir" --output-on-failure -j"$jobs" -R '^(FuzzReplay|ScenarioBinary)\.' || status=1
if [ "$fuzz_seconds" -gt 0 ]; then
  echo "== the fuzzers, ${fuzz_seconds} s each"
  # With libFuzzer's own reporting, as scripts/run-fuzzers.sh runs them alone: a finding fails the
  # run and leaves its input; the log_path above would also turn the warnings that urdfdom's
  # messages cause (it passes text from the file to console_bridge as a printf format) into reports.
  env -u ASAN_OPTIONS -u UBSAN_OPTIONS bash scripts/run-fuzzers.sh "$fuzz_seconds" "$build_dir" || status=1
fi

if compgen -G "$reports/*" > /dev/null; then
  echo "test-sanitized.sh: sanitizer reports:" >&2
  for f in "$reports"/*; do
    echo "==== $f" >&2
    cat "$f" >&2
  done
  status=1
fi
if [ "$status" -ne 0 ]; then
  echo "test-sanitized.sh: FAILED" >&2
else
  echo "test-sanitized.sh: all sanitized tests passed, no sanitizer reports"
fi
exit "$status"

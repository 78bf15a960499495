#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with Clang, AddressSanitizer and UBSan, and runs each for
# SECONDS (default 60) on a copy of its seed corpus. Fails if any target finds a crash, an invariant
# violation, a leak or a timeout; the input is left in BUILD_DIR/findings/<target>/.
#
#   scripts/run-fuzzers.sh [SECONDS] [BUILD_DIR]
#
# BUILD_DIR (default build-fuzz) is configured for the fuzzers if it has no CMake cache yet; an
# existing one must have been configured with CFMPC_BUILD_FUZZERS=ON (scripts/test-sanitized.sh's
# is: CI builds the instrumented library once for both).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
build="${2:-build-fuzz}"
if [ ! -f "$build/CMakeCache.txt" ]; then
  # -O1 without -g, as scripts/test-sanitized.sh: instrumented Eigen code compiles slowly, and the
  # fuzzer needs coverage, not line numbers (rebuild with -g to debug a finding).
  CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1" \
    -DCFMPC_BUILD_FUZZERS=ON -DCFMPC_SANITIZE=address,undefined \
    -DCFMPC_BUILD_TESTS=OFF -DCFMPC_BUILD_BENCHMARKS=OFF -DCFMPC_BUILD_EXAMPLES=OFF > /dev/null
elif ! grep -q '^CFMPC_BUILD_FUZZERS:BOOL=ON' "$build/CMakeCache.txt"; then
  echo "run-fuzzers.sh: $build was configured without CFMPC_BUILD_FUZZERS=ON; remove it or name another" >&2
  exit 2
fi
cmake --build "$build" -j2 --target cfmpc_fuzzers

status=0
for target in urdf:urdf scenario:scenario contact_feedback:feedback; do
  name="${target%%:*}"
  corpus="${target##*:}"
  work="$build/corpus/$name"
  findings="$build/findings/$name"
  rm -rf "$work" "$findings"
  mkdir -p "$work" "$findings"
  cp fuzz/corpus/"$corpus"/* "$work"/
  echo "== fuzz_$name for ${seconds} s"
  # -timeout: no input may take 10 s (a scenario that reads for ever, a runaway solve).
  if ! "$build/fuzz/fuzz_$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$findings/" "$work" 2> "$build/fuzz_$name.log"; then
    status=1
    echo "fuzz_$name FAILED; input in $findings/, log in $build/fuzz_$name.log:"
    tail -n 40 "$build/fuzz_$name.log"
  else
    grep -E "^(stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb)" "$build/fuzz_$name.log" || true
    grep -E "^#[0-9]+[[:space:]]+DONE" "$build/fuzz_$name.log" || true
  fi
done
exit "$status"

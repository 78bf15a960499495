#!/usr/bin/env bash
# On a fresh Debian 12 machine: install what the main job needs, build only it (the library and
# cfmpc_scenario, Release; no tests, benchmarks or examples) and run it: the obstacle scenario,
# whose log, summary and plots land in out/obstacle/. The tests are README.md's other command.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-dependencies.sh main
cmake -S . -B build-main -DCMAKE_BUILD_TYPE=Release \
  -DCFMPC_BUILD_TESTS=OFF -DCFMPC_BUILD_BENCHMARKS=OFF -DCFMPC_BUILD_EXAMPLES=OFF
cmake --build build-main -j2 --target cfmpc_scenario
./build-main/cfmpc_scenario examples/scenarios/obstacle.yaml --out out/obstacle

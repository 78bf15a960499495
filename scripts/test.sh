#!/usr/bin/env bash
# README.md's test command. On a fresh Debian 12 machine: installs what the tests need on top of the
# main job (scripts/install-dependencies.sh all: GoogleTest, Google Benchmark, Orocos KDL, MuJoCo,
# EGL, clang), builds everything (Release, in build/) and runs every test. CI (.ci/run) runs this.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-dependencies.sh all
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
ctest --test-dir build --output-on-failure -j2

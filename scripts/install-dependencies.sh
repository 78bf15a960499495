#!/usr/bin/env bash
# Debian 12 packages that cfmpc builds, tests and plots with (clang and its libFuzzer runtime for
# scripts/run-fuzzers.sh). Run as root (or with sudo).
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
  build-essential cmake \
  libeigen3-dev liburdfdom-dev libconsole-bridge-dev \
  libgtest-dev libbenchmark-dev \
  liborocos-kdl-dev libmujoco-dev libqhull-dev \
  libyaml-cpp-dev gnuplot-nox \
  clang libclang-rt-14-dev \
  > /dev/null

#!/usr/bin/env bash
# The Debian 12 packages cfmpc needs. Run as root (or with sudo).
#
#   scripts/install-dependencies.sh main   what the main job needs: build the library and
#                                           cfmpc_scenario, run a scenario and plot it
#   scripts/install-dependencies.sh        (or `all`) that, and what the tests need: GoogleTest and
#                                           Google Benchmark, the reference implementations (Orocos
#                                           KDL), MuJoCo and EGL with Mesa's software rasterizer (the
#                                           MuJoCo plant and its headless rendering), clang and its
#                                           libFuzzer runtime, pybind11 and NumPy (the Python bindings),
#                                           pytest and matplotlib (their tests and example)
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
what=${1:-all}
main_packages=(build-essential cmake libeigen3-dev liburdfdom-dev libconsole-bridge-dev libyaml-cpp-dev gnuplot-nox)
test_packages=(libgtest-dev libbenchmark-dev liborocos-kdl-dev libmujoco-dev libqhull-dev libegl-dev libgl1-mesa-dri clang libclang-rt-14-dev
               pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib)
case "$what" in
  main) packages=("${main_packages[@]}") ;;
  all) packages=("${main_packages[@]}" "${test_packages[@]}") ;;
  *) echo "install-dependencies.sh: unknown set '$what', expected main or all" >&2; exit 2 ;;
esac
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${packages[@]}" > /dev/null

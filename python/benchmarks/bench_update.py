#!/usr/bin/env python3
"""The binding's overhead on Controller.update: the same sequence of updates (the hold of
python/tests/cpp_reference.cpp: t = k ms, the arm at rest at its reference) timed from Python and
in C++ (cfmpc_python_reference --updates N), per update.

    PYTHONPATH=build/python /usr/bin/python3 python/benchmarks/bench_update.py [--updates 2000]

Three figures: the Python call (argument conversion, GIL release, the C++ update, the Command's
copy, reading its torque as NumPy), the C++ update's own wall time as it reports it (Command.solve_time, the same calls),
and the C++ program's loop. Python minus the C++ figures is the binding's cost.
"""

import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import time

import numpy as np

import cfmpc

HERE = pathlib.Path(__file__).resolve()
sys.path.insert(0, str(HERE.parents[1] / "tests"))
from reference_inputs import Q, hold_controller  # noqa: E402

SOURCE_DIR = HERE.parents[2]


def python_timings(model, updates, repeats):
    """Median over `repeats` fresh controllers of (µs per Python call, µs per C++ update() inside it)."""
    per_call, per_update = [], []
    x = np.concatenate([Q, np.zeros(7)])
    for _ in range(repeats):
        controller, _ = hold_controller(cfmpc, model)
        solve_times = 0.0
        start = time.perf_counter()
        for k in range(updates):
            command = controller.update(1e-3 * k, x)
            torque = command.torque  # what a loop reads: part of the cost
            solve_times += command.solve_time
        assert torque.shape == (7,)
        per_call.append(1e6 * (time.perf_counter() - start) / updates)
        per_update.append(1e6 * solve_times / updates)
    return statistics.median(per_call), statistics.median(per_update)


def cpp_timing(program, model_path, updates, repeats):
    runs = []
    for _ in range(repeats):
        out = subprocess.run([program, model_path, "--updates", str(updates)], check=True, capture_output=True, text=True)
        runs.append(1e6 * json.loads(out.stdout)["update_seconds_mean"])
    return statistics.median(runs)


def main():
    parser = argparse.ArgumentParser(description="Controller.update from Python against C++")
    parser.add_argument("--updates", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--reference-program", default=os.environ.get(
        "CFMPC_CPP_REFERENCE", str(SOURCE_DIR / "build" / "python" / "cfmpc_python_reference")))
    args = parser.parse_args()

    model_path = str(SOURCE_DIR / "models" / "lwr4plus.urdf")
    model = cfmpc.load_urdf(model_path)
    python_call, inside = python_timings(model, args.updates, args.repeats)
    cpp_loop = cpp_timing(args.reference_program, model_path, args.updates, args.repeats)
    print(f"Controller.update, hold, {args.updates} updates x {args.repeats} repeats (medians):")
    print(f"  Python call                    {python_call:8.1f} us")
    print(f"  C++ update() inside that call  {inside:8.1f} us  (Command.solve_time)")
    print(f"  C++ program's loop             {cpp_loop:8.1f} us")
    print(f"  binding overhead               {python_call - inside:8.1f} us per call ({python_call / cpp_loop - 1:+.1%} against C++)")


if __name__ == "__main__":
    main()

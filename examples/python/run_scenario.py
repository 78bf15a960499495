#!/usr/bin/env python3
"""Runs a scenario file from Python, plots its contact force and end effector, prints the summary.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/run_scenario.py \
        examples/scenarios/obstacle.yaml --out out/python/obstacle

writes OUT/contact_force.png, OUT/end_effector.png and the runner's log.csv and summary.json, and
prints the summary (the same figures as cfmpc_scenario's, as JSON). The obstacle takes about 4 s
here; --set duration=2 --set disturbance.enabled=false makes a quick check of it.
"""

import argparse
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # files only: no display on a build machine
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import cfmpc  # noqa: E402


def plot_contact_force(record, body_links, path):
    time = record["time"]
    magnitude = np.linalg.norm(record["contact_force"], axis=2)  # (N, n+1)
    figure, axes = plt.subplots(figsize=(8, 4))
    for link in body_links:
        if magnitude[:, link].max() > 0.0:
            axes.plot(time, magnitude[:, link], label=f"link {link}, true")
            axes.plot(time, np.linalg.norm(record["feedback_force"][:, link], axis=1), "--", label=f"link {link}, feedback")
    axes.set_xlabel("t [s]")
    axes.set_ylabel("|λ| [N]")
    axes.set_title("body contact force")
    if axes.lines:
        axes.legend()
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def plot_end_effector(record, path):
    time = record["time"]
    figure, axes = plt.subplots(3, 1, figsize=(8, 6), sharex=True)
    for a, name in enumerate("xyz"):
        axes[a].plot(time, record["end_effector"][:, a], label="end effector")
        axes[a].plot(time, record["reference_position"][:, a], "--", label="reference")
        axes[a].set_ylabel(f"{name} [m]")
    axes[0].legend()
    axes[-1].set_xlabel("t [s]")
    figure.suptitle("end effector against the reference")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="as cfmpc_scenario --set")
    parser.add_argument("--out", default="out/python", help="directory of the PNGs, log.csv and summary.json")
    parser.add_argument("--record-every", type=int, default=5, help="control periods between recorded samples")
    args = parser.parse_args(argv)

    scenario = cfmpc.load_scenario(args.scenario, args.set)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    run = cfmpc.run_scenario(scenario, output_directory=str(out), record_every=args.record_every, progress=True)

    plot_contact_force(run.record, scenario.body_links, out / "contact_force.png")
    plot_end_effector(run.record, out / "end_effector.png")
    print(json.dumps(run.summary.to_dict(), indent=2))
    print(f"wrote {out / 'contact_force.png'} and {out / 'end_effector.png'}")
    return 1 if run.summary.plant_failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

"""Friction at the contact: both scenario files on friction that sticks, with and without the
controller's friction model, tabled against the paper's bounds.

    /usr/bin/python3 scripts/friction-figures.py [--build build] [--out out/friction] [--jobs 2]
                     [--mu 0.3,0.5,1.0] [--feedback estimator,proprioceptive] [--scenarios obstacle,hybrid]
                     [--surfaces mujoco_default,mapping,mapping_noslip,builtin] [--set KEY=VALUE]...

Surfaces: MuJoCo's own rigid contact (`stiffness: mujoco_default`, on the box or the wall); MuJoCo on
the scenario's material (its k and d, mujoco_plant.hpp's mapping), its friction soft as shipped
(`mapping`) or made to stick by MuJoCo's noslip solver (`mapping_noslip`,
plant.mujoco.noslip_iterations = 10); and the built-in plant with its stick-slip law. Every one with
friction mu on the box or wall and on the hand. Model: the
controller's friction model on (contact_model.friction_coefficient = 0.5) or off
(0: normal-only springs). Bounds (the paper's figures): obstacle <= 15 N after the 50 ms impact;
hybrid per-phase position / force RMSE <= 0.86 cm / 0.58 N (circle), 1.14 cm / 0.89 N (circle with
the hand), 0.20 cm / 0.10 N (constant pose), hand <= 15 N; every status Ok. Writes OUT/table.md and
OUT/runs/<name>/ (log, summary) and prints the table. --set adds an override to every run, after the
script's own.
"""
import argparse
import itertools
import json
import os
import shlex
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

BOUNDS = {"circle": (0.86, 0.58), "circle_with_human": (1.14, 0.89), "constant_pose": (0.20, 0.10)}


def command(build, out, scenario, surface, mu, feedback, model, extra=()):
    run = {"scenario": scenario, "surface": surface, "mu": mu, "feedback": feedback, "model": "on" if model else "off"}
    name = f"{scenario}_{surface}_mu{mu}_{feedback}_{run['model']}"
    obstacle = "world.obstacles.0.material"
    sets = ["plant.mujoco={noslip_iterations: 10}"] if surface == "mapping_noslip" else []
    if surface == "mujoco_default":
        sets.append(f"{obstacle}={{stiffness: mujoco_default, friction_coefficient: {mu}}}")
    else:
        sets.append(f"{obstacle}.friction_coefficient={mu}")
    if scenario == "hybrid":
        sets.append(f"world.hands.0.material.friction_coefficient={mu}")
    sets.append(f"feedback.mode={feedback}")
    sets.append(f"controller.contact_model.friction_coefficient={0.5 if model else 0.0}")
    sets += list(extra)
    plant = "builtin" if surface == "builtin" else "mujoco"
    args = [f"{build}/cfmpc_scenario", f"examples/scenarios/{scenario}.yaml", "--plant", plant,
            "--out", f"{out}/runs/{name}", "--no-plots"]
    for s in sets:
        args += ["--set", s]
    return name, run, args


def judge(scenario, summary):
    statuses = summary["status_counts"]
    ok = list(statuses.keys()) == ["ok"] and not summary.get("plant_failed", False)
    bad_status = ", ".join(f"{k} {v}" for k, v in statuses.items() if k != "ok")
    if scenario == "obstacle":
        onset = summary["onset"]
        after = onset["max_after_impact_N"]
        passed = ok and after is not None and after <= 15.0
        return passed, f"{onset['impact_peak_N']:.2f} N | {after:.2f} N", bad_status
    phases = summary["phases"]
    cells, passed = [], ok
    for phase, (p_bound, f_bound) in BOUNDS.items():
        p = phases[phase]
        pos, force = p["position_rmse_cm"], p["force_rmse_N"]
        mark = lambda v, b: f"**{v:.2f}**" if v > b else f"{v:.2f}"
        cells.append(f"{mark(pos, p_bound)} / {mark(force, f_bound)}")
        passed = passed and pos <= p_bound and force <= f_bound
    hand = phases["circle_with_human"]["max_human_force_N"] or 0.0
    passed = passed and hand <= 15.0
    cells.append(f"**{hand:.2f}**" if hand > 15.0 else f"{hand:.2f}")
    return passed, " | ".join(cells), bad_status


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default="build")
    parser.add_argument("--out", default="out/friction")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--mu", default="0.3,0.5,1.0")
    parser.add_argument("--feedback", default="estimator,proprioceptive")
    parser.add_argument("--scenarios", default="obstacle,hybrid")
    parser.add_argument("--surfaces", default="mujoco_default,mapping,mapping_noslip,builtin")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="an override for every run, after the script's own")
    a = parser.parse_args()
    runs = [command(a.build, a.out, sc, su, mu, fb, model, a.set)
            for sc, su, mu, fb, model in itertools.product(a.scenarios.split(","), a.surfaces.split(","),
                                                            a.mu.split(","), a.feedback.split(","), (True, False))]
    os.makedirs(f"{a.out}/runs", exist_ok=True)

    def execute(item):
        name, run, args = item
        done = subprocess.run(args, capture_output=True, text=True)
        if done.returncode != 0:
            return run, args, None, done.stderr.strip().splitlines()[-1:] or ["exit " + str(done.returncode)]
        with open(f"{a.out}/runs/{name}/summary.json") as f:
            return run, args, json.load(f), None

    with ThreadPoolExecutor(a.jobs) as pool:
        results = list(pool.map(execute, runs))
    lines = {"obstacle": ["| surface | μ | feedback | friction model | impact (50 ms) | after it | statuses | verdict |",
                          "|---|---|---|---|---|---|---|---|"],
             "hybrid": ["| surface | μ | feedback | friction model | circle (cm / N) | circle with hand | constant pose | hand [N] | statuses | verdict |",
                        "|---|---|---|---|---|---|---|---|---|---|"]}
    passes = {"obstacle": [0, 0], "hybrid": [0, 0]}
    for run, args, summary, error in results:
        scenario = run["scenario"]
        if summary is None:
            cells, verdict, statuses, passed = "run failed: " + " ".join(error), "**fail**", "", False
        else:
            passed, cells, statuses = judge(scenario, summary)
            verdict = "pass" if passed else "**fail**"
        passes[scenario][0] += passed
        passes[scenario][1] += 1
        lines[scenario].append(f"| {run['surface']} | {run['mu']} | {run['feedback']} | {run['model']} | {cells} | "
                               f"{statuses or 'all Ok'} | {verdict} |")
    with open(f"{a.out}/table.md", "w") as f:
        f.write("Command: " + " ".join(shlex.quote(x) for x in sys.argv) + "\n\n")
        for scenario in a.scenarios.split(","):
            f.write(f"### {scenario}: {passes[scenario][0]} of {passes[scenario][1]} pass\n\n")
            f.write("\n".join(lines[scenario]) + "\n\n")
        f.write("Each run's command: " + f"{a.build}/cfmpc_scenario examples/scenarios/SCENARIO.yaml --plant PLANT --set ... "
                "(OUT/runs/NAME/summary.json has the figures; this script's command() builds the overrides)\n")
    print(open(f"{a.out}/table.md").read())


if __name__ == "__main__":
    main()

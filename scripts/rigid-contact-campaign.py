"""A randomized campaign of rigid contacts on obstacle.yaml: N runs drawn with a seed from stated
distributions, each run with and without contact feedback, judged and tabled.

    /usr/bin/python3 scripts/rigid-contact-campaign.py [--build build] [--out out/rigid-campaign]
                     [--n 200] [--seed 1] [--jobs 2] [--plants builtin,mujoco]
                     [--sensing '{resolution: 1.0e-5}']

--sensing gives every run (with and without feedback) the controller the encoders' readings and their
filtered difference (the scenario key plant.sensing) instead of the plant's exact state.

The draws, per run:
- the box's true stiffness k, log-uniform in 1e3..1e7 N/m;
- its damping ratio zeta, log-uniform in 0.005..0.5, as d = 2 zeta sqrt(k * 1 kg) (the shipped box,
  1e4 N/m with 50 N s/m, is zeta = 0.25 on that reference mass);
- the approach speed, 0.5..3 times the scenario's (the reaching line's duration divided by it);
- the box moved by up to +-3 cm on each axis and turned by up to +-10 degrees about each;
- the feedback: the MCP-EP-like estimator or ground truth, with a random seed;
- the plant: built-in or MuJoCo (where the build has it), with the sub-steps the built-in plant asks
  for (its refusal names them; the run is retried with them).
A run passes when, with feedback: the largest force from 50 ms after the first touch is <= 16.5 N;
every status is Ok; the contact settles and is not lost after settling; and its largest force does
not exceed what the same run reaches without feedback. Writes OUT/table.md (every run, its command,
the verdict) and prints the pass rate and the worst run.
"""
import argparse
import json
import math
import os
import random
import re
import shlex
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

SCENARIO = "examples/scenarios/obstacle.yaml"
CENTER = (0.275, 0.0, 0.5225)
LINE_START, LINE_END, DURATION = 1.0, 9.0, 14.0


def draw(rng, index, plants):
    k = 10 ** rng.uniform(3, 7)
    zeta = 10 ** rng.uniform(math.log10(0.005), math.log10(0.5))
    return {
        "index": index,
        "stiffness": k,
        "damping": 2 * zeta * math.sqrt(k * 1.0),
        "zeta": zeta,
        "speed": rng.uniform(0.5, 3.0),
        "offset": [rng.uniform(-0.03, 0.03) for _ in range(3)],
        "rpy": [math.radians(rng.uniform(-10, 10)) for _ in range(3)],
        "feedback": rng.choice(["estimator", "ground_truth"]),
        "feedback_seed": rng.randrange(1, 10**6),
        "plant": rng.choice(plants),
    }


def overrides(run, sub_steps, sensing):
    end = LINE_START + (LINE_END - LINE_START) / run["speed"]
    center = [c + o for c, o in zip(CENTER, run["offset"])]
    sets = [
        f"world.obstacles.0.center=[{center[0]:.5f}, {center[1]:.5f}, {center[2]:.5f}]",
        f"world.obstacles.0.rpy=[{run['rpy'][0]:.5f}, {run['rpy'][1]:.5f}, {run['rpy'][2]:.5f}]",
        f"world.obstacles.0.material.stiffness={run['stiffness']:.6g}",
        f"world.obstacles.0.material.damping={run['damping']:.6g}",
        f"reference.segments.1.end={end:.4f}",
        f"reference.segments.2.start={end:.4f}",
        f"reference.segments.2.end={max(DURATION, end + 5.0):.4f}",
        f"duration={max(DURATION, end + 5.0):.4f}",
        f"feedback.mode={run['feedback']}",
        f"feedback.seed={run['feedback_seed']}",
        f"plant.sub_steps={sub_steps}",
    ] + ([f"plant.sensing={sensing}"] if sensing else [])
    args = []
    for s in sets:
        args += ["--set", s]
    return args + ["--plant", run["plant"]]


def execute(build, out, run, feedback, sensing):
    name = f"run{run['index']:03d}" + ("" if feedback else "_no_feedback")
    directory = os.path.join(out, name)
    sub_steps = 10
    for _ in range(3):
        command = [os.path.join(build, "cfmpc_scenario"), SCENARIO, "--no-plots", "--out", directory]
        command += overrides(run, sub_steps, sensing) + ([] if feedback else ["--no-contact-feedback"])
        result = subprocess.run(command, capture_output=True, text=True)
        needed = re.search(r"to at least (\d+)", result.stderr)
        if result.returncode != 0 and needed:
            sub_steps = int(needed.group(1))
            continue
        break
    summary = None
    try:
        with open(os.path.join(directory, "summary.json")) as f:
            summary = json.load(f)
    except (OSError, ValueError):
        pass
    return {"command": " ".join(shlex.quote(c) for c in command), "summary": summary,
            "error": result.stderr.strip().splitlines()[-1] if result.returncode != 0 and result.stderr.strip() else ""}


def judge(with_feedback, without):
    s = with_feedback["summary"]
    if s is None:
        return False, "no summary: " + with_feedback["error"]
    reasons = []
    onset = s.get("onset") or {}
    after = onset.get("max_after_impact_N")
    if after is None or after > 16.5:
        reasons.append(f"after impact {after} N")
    bad = {k: v for k, v in s["status_counts"].items() if k != "ok"}
    if bad:
        reasons.append("statuses " + ", ".join(f"{k} {v}" for k, v in bad.items()))
    if onset.get("settled_time_s") is None:
        reasons.append("never settles")
    elif onset.get("losses_after_settling", 0) > 0:
        reasons.append(f"lost {onset['losses_after_settling']} times after settling")
    if s.get("plant_failed"):
        reasons.append("plant failed")
    reference = (without["summary"] or {}).get("max_contact_force_N")
    if reference is not None and s["max_contact_force_N"] > reference + 1e-9:
        reasons.append(f"{s['max_contact_force_N']:.1f} N above the {reference:.1f} N without feedback")
    return not reasons, "; ".join(reasons)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default="build")
    parser.add_argument("--out", default="out/rigid-campaign")
    parser.add_argument("--n", type=int, default=200)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--plants", default="builtin,mujoco")
    parser.add_argument("--sensing", default="", help="plant.sensing for every run, e.g. '{resolution: 1.0e-5}'")
    a = parser.parse_args()
    os.chdir(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    plants = a.plants.split(",")
    rng = random.Random(a.seed)
    runs = [draw(rng, i, plants) for i in range(a.n)]
    os.makedirs(a.out, exist_ok=True)
    with ThreadPoolExecutor(max_workers=a.jobs) as pool:
        with_feedback = list(pool.map(lambda r: execute(a.build, a.out, r, True, a.sensing), runs))
        without = list(pool.map(lambda r: execute(a.build, a.out, r, False, a.sensing), runs))
    state = f"the encoders' readings (plant.sensing={a.sensing})" if a.sensing else "the exact state"
    lines = [f"Seed {a.seed}, {a.n} runs, plants {a.plants}, the controller on {state}.", "",
             "| run | plant | k [N/m] | zeta | d [N s/m] | speed | box offset [cm] | rpy [deg] | feedback | after impact [N] | max [N] (without) | verdict |",
             "|" + "---|" * 12]
    passed, worst = 0, None
    for run, w, wo in zip(runs, with_feedback, without):
        ok, why = judge(w, wo)
        passed += ok
        s = w["summary"] or {}
        after = (s.get("onset") or {}).get("max_after_impact_N")
        score = after if after is not None else float("inf")
        if not ok and (worst is None or score > worst[0]):
            worst = (score, run["index"], w["command"], why)
        reference = (wo["summary"] or {}).get("max_contact_force_N")
        lines.append(
            f"| {run['index']} | {run['plant']} | {run['stiffness']:.3g} | {run['zeta']:.3f} | {run['damping']:.3g} | "
            f"{run['speed']:.2f} | {', '.join(f'{100 * o:.1f}' for o in run['offset'])} | "
            f"{', '.join(f'{math.degrees(x):.1f}' for x in run['rpy'])} | {run['feedback']} | "
            f"{'–' if after is None else f'{after:.2f}'} | {s.get('max_contact_force_N', float('nan')):.1f} "
            f"({'–' if reference is None else f'{reference:.1f}'}) | {'pass' if ok else '**fail**: ' + why} |")
    lines += ["", f"Passed {passed} of {a.n} ({100.0 * passed / a.n:.1f} %)."]
    if worst:
        lines += ["", f"Worst failing run {worst[1]} ({worst[3]}):", "", "    " + worst[2]]
    text = "\n".join(lines) + "\n"
    with open(os.path.join(a.out, "table.md"), "w") as f:
        f.write(text)
    print("\n".join(lines[-4:]))
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The tables of scripts/proprioceptive-figures.sh from its runs' summary.json and log.csv files: the
paper's figures per run (every seed, and the worst over the seeds per plant and sensor set), the
hand's detection on the hybrid (from its first 2 N on link 3 to the first feedback naming link 3),
and the feedback's accuracy per contact case beside MCP-EP's published figures."""
import csv
import json
import math
import pathlib
import sys

out = pathlib.Path(sys.argv[1])
HAND_LINK, HAND_ONSET_N = 3, 2.0


def load(name):
    path = out / name / "summary.json"
    return json.loads(path.read_text()) if path.exists() else None


def f(value, digits=2):
    return "–" if value is None or (isinstance(value, float) and math.isnan(value)) else f"{value:.{digits}f}"


def hand_detection_ms(name):
    """[ms] from the hand's first 2 N on its link to the first feedback naming that link; None if never."""
    path = out / name / "log.csv"
    if not path.exists():
        return None
    onset = None
    with path.open() as log:
        for row in csv.DictReader(log):
            t = float(row["time"])
            true = float(row[f"link{HAND_LINK}_true_force_norm"])
            named = not math.isnan(float(row[f"link{HAND_LINK}_feedback_force_norm"]))
            if onset is None and not math.isnan(true) and true >= HAND_ONSET_N:
                onset = t
            if onset is not None and named:
                return 1e3 * (t - onset)
    return math.inf if onset is not None else None


def statuses_ok(*summaries):
    bad = 0
    for s in summaries:
        if s is None:
            continue
        bad += sum(count for name, count in s["status_counts"].items() if name != "ok")
    return "all `Ok`" if bad == 0 else f"{bad} not `Ok`"


def figures(key):
    """The row's cells, and the numbers the worst-case table takes from it."""
    o, h = load(f"{key}_obstacle"), load(f"{key}_hybrid")
    if o is None and h is None:
        return None
    cells = [f(o["max_contact_force_N"]) + " N" if o else "–"]
    numbers = {"obstacle": o["max_contact_force_N"] if o else None}
    for phase in ("circle", "circle_with_human", "constant_pose"):
        if h is None:
            cells.append("–")
            continue
        p = h["phases"][phase]
        cell = f"{f(p['position_rmse_cm'])} cm / {f(p['force_rmse_N'])} N"
        numbers[phase] = (p["position_rmse_cm"], p["force_rmse_N"])
        if phase == "circle_with_human":
            cell += f", {f(p['max_human_force_N'])} N"
            numbers["hand"] = p["max_human_force_N"]
        cells.append(cell)
    delay = hand_detection_ms(f"{key}_hybrid") if h else None
    numbers["detection"] = delay
    cells.append("–" if delay is None else ("never" if math.isinf(delay) else f"{delay:.0f} ms"))
    cells.append(statuses_ok(o, h))
    return cells, numbers


header = ("| run | obstacle: max body force (≤ 15 N) | hybrid circle: pos / force RMSE (0.86 cm / 0.58 N) | "
          "circle + hand: pos / force RMSE (1.14 cm / 0.89 N), hand (≤ 15 N) | constant pose: pos / force RMSE "
          "(0.20 cm / 0.10 N) | hand named (≤ 50 ms after 2 N) | statuses |")
rule = "|---|---|---|---|---|---|---|"
seeds = sorted({int(p.name.split("_seed")[1].split("_")[0]) for p in out.glob("*_seed*_*") if p.is_dir()})
plants = [("builtin", "built-in"), ("mujoco", "MuJoCo μ = 1")]
sensor_sets = [("joints", "joint torques"), ("base", "joint torques + base F/T")]

# The worst over the seeds per plant and sensor set.
worst_lines = [f"Worst over seeds {', '.join(map(str, seeds))}:", "", header.replace("| run |", "| plant, sensors |"), rule]
for plant, plant_label in plants:
    for sensors, sensors_label in sensor_sets:
        rows = [figures(f"{plant}_{sensors}_seed{s}") for s in seeds]
        rows = [r for r in rows if r is not None]
        if not rows:
            continue
        numbers = [n for _, n in rows]
        def worst(key):
            values = [n[key] for n in numbers if n.get(key) is not None]
            return max(values) if values else None
        def worst_pair(key):
            values = [n[key] for n in numbers if n.get(key) is not None]
            return (max(v[0] for v in values), max(v[1] for v in values)) if values else None
        cells = [f(worst("obstacle")) + " N"]
        for phase in ("circle", "circle_with_human", "constant_pose"):
            pair = worst_pair(phase)
            cell = "–" if pair is None else f"{f(pair[0])} cm / {f(pair[1])} N"
            if phase == "circle_with_human":
                cell += f", {f(worst('hand'))} N"
            cells.append(cell)
        d = worst("detection")
        cells.append("–" if d is None else ("never (a seed)" if math.isinf(d) else f"{d:.0f} ms"))
        bad = [r[0][-1] for r in rows if r[0][-1] != "all `Ok`"]
        cells.append("all `Ok`" if not bad else ", ".join(bad))
        worst_lines.append(f"| {plant_label}, {sensors_label} | " + " | ".join(cells) + " |")

variants = [("builtin_estimator", "built-in, estimator (MCP-EP-like)"), ("mujoco_estimator", "MuJoCo μ = 1, estimator")]
for plant, plant_label in plants:
    for sensors, sensors_label in sensor_sets:
        variants += [(f"{plant}_{sensors}_seed{s}", f"{plant_label}, {sensors_label}, seed {s}") for s in seeds]
variants += [
    ("mujoco_lwr_errors_estimator", "MuJoCo μ = 1, the LWR's errors, estimator"),
    ("mujoco_lwr_errors_joints", "MuJoCo μ = 1, the LWR's errors, joint torques"),
    ("mujoco_lwr_errors_base", "MuJoCo μ = 1, the LWR's errors, joint torques + base F/T"),
    ("mujoco_frictionless_estimator", "MuJoCo frictionless, estimator"),
    ("mujoco_frictionless_joints", "MuJoCo frictionless, joint torques"),
    ("mujoco_frictionless_base", "MuJoCo frictionless, joint torques + base F/T"),
    ("builtin_base_no_link_penalty", "built-in, joint torques + base F/T, no link_penalty"),
    ("mujoco_base_no_link_penalty", "MuJoCo μ = 1, joint torques + base F/T, no link_penalty"),
]
lines = ["Every run:", "", header, rule]
for key, label in variants:
    row = figures(key)
    if row is not None:
        lines.append(f"| {label} | " + " | ".join(row[0]) + " |")

accuracy = ["| run, scenario | one contact: point / force RMSE | two contacts: point / force RMSE | contact-periods missed (one / two) | onsets detected, delay mean / max | false contacts, time |",
            "|---|---|---|---|---|---|",
            "| MCP-EP, simulation (published) | 0.16 cm / 0.01 N | 1.08 cm / 2.00 N | – | – | – |"]
for key, label in variants:
    for scenario in ("obstacle", "hybrid"):
        s = load(f"{key}_{scenario}")
        if s is None or "feedback_accuracy" not in s:
            continue
        a = s["feedback_accuracy"]
        one, two = a["one_contact"], a["two_contacts"]
        def case(c):
            return "–" if c["matched"] == 0 else f"{f(c['point_rmse_cm'])} cm / {f(c['force_rmse_N'])} N"
        def missed(c):
            total = c["matched"] + c["missed"]
            return "–" if total == 0 else f"{c['missed']} of {total}"
        delay = "–" if a["detected_onsets"] == 0 else f"{f(a['detection_delay_mean_ms'], 0)} / {f(a['detection_delay_max_ms'], 0)} ms"
        accuracy.append(f"| {label}, {scenario} | {case(one)} | {case(two)} | {missed(one)} / {missed(two)} | "
                        f"{a['detected_onsets']} of {a['onsets']}, {delay} | {a['false_contacts']}, {f(a['false_contact_time_s'])} s |")

# The accuracy over the seeds per plant, sensor set and scenario: the range of each figure.
def span(values, digits=2, unit=""):
    values = [v for v in values if v is not None and not (isinstance(v, float) and math.isnan(v))]
    if not values:
        return "–"
    low, high = min(values), max(values)
    return f"{low:.{digits}f}{unit}" if f"{low:.{digits}f}" == f"{high:.{digits}f}" else f"{low:.{digits}f}–{high:.{digits}f}{unit}"


summary = [f"Over seeds {', '.join(map(str, seeds))}, the range:", "",
           "| plant, sensors, scenario | one contact: point / force RMSE | contact-periods missed (one contact) | onsets detected, delay | false contacts, time |",
           "|---|---|---|---|---|"]
for plant, plant_label in plants:
    for sensors, sensors_label in sensor_sets:
        for scenario in ("obstacle", "hybrid"):
            runs = [load(f"{plant}_{sensors}_seed{s}_{scenario}") for s in seeds]
            runs = [r["feedback_accuracy"] for r in runs if r is not None and "feedback_accuracy" in r]
            if not runs:
                continue
            one = [a["one_contact"] for a in runs]
            matched = [c for c in one if c["matched"] > 0]
            point = span([c["point_rmse_cm"] for c in matched], 2, " cm") if matched else "–"
            force = span([c["force_rmse_N"] for c in matched], 2, " N") if matched else "–"
            missed = span([100.0 * c["missed"] / max(c["matched"] + c["missed"], 1) for c in one], 1, " %")
            onsets = span([a["detected_onsets"] for a in runs], 0) + " of " + span([a["onsets"] for a in runs], 0)
            delays = [a["detection_delay_max_ms"] for a in runs if a["detected_onsets"] > 0]
            delay = span(delays, 0, " ms") if delays else "–"
            summary.append(f"| {plant_label}, {sensors_label}, {scenario} | {point} / {force} | {missed} | {onsets}, {delay} | "
                           f"{span([a['false_contacts'] for a in runs], 0)}, {span([a['false_contact_time_s'] for a in runs], 2, ' s')} |")

table = "\n".join(worst_lines + [""] + summary + [""] + lines + [""] + accuracy) + "\n"
(out / "table.md").write_text(table)
print(table)

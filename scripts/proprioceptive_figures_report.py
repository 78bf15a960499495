"""The tables of scripts/proprioceptive-figures.sh from its runs' summary.json files: the paper's
figures per run, and the feedback's accuracy per contact case beside MCP-EP's published figures."""
import json
import pathlib
import sys

out = pathlib.Path(sys.argv[1])


def load(name):
    path = out / name / "summary.json"
    return json.loads(path.read_text()) if path.exists() else None


def f(value, digits=2):
    return "–" if value is None else f"{value:.{digits}f}"


variants = [
    ("builtin_estimator", "built-in, estimator (MCP-EP-like)"),
    ("builtin_proprioceptive", "built-in, proprioceptive"),
    ("builtin_proprioceptive_seed2", "built-in, proprioceptive, seed 2"),
    ("builtin_proprioceptive_seed3", "built-in, proprioceptive, seed 3"),
    ("mujoco_estimator", "MuJoCo μ = 1, estimator"),
    ("mujoco_proprioceptive", "MuJoCo μ = 1, proprioceptive"),
    ("mujoco_frictionless_estimator", "MuJoCo frictionless, estimator"),
    ("mujoco_frictionless_proprioceptive", "MuJoCo frictionless, proprioceptive"),
    ("mujoco_lwr_errors_estimator", "MuJoCo μ = 1, the LWR's errors, estimator"),
    ("mujoco_lwr_errors_proprioceptive", "MuJoCo μ = 1, the LWR's errors, proprioceptive"),
]

lines = ["| run | obstacle: max body force (≤ 15 N) | hybrid circle: pos / force RMSE | circle + hand: pos / force RMSE, hand (≤ 15 N) | constant pose: pos / force RMSE |",
         "|---|---|---|---|---|"]
for key, label in variants:
    o, h = load(f"{key}_obstacle"), load(f"{key}_hybrid")
    if o is None and h is None:
        continue
    cells = [f(o["max_contact_force_N"]) + " N" if o else "–"]
    for phase in ("circle", "circle_with_human", "constant_pose"):
        if h is None:
            cells.append("–")
            continue
        p = h["phases"][phase]
        cell = f"{f(p['position_rmse_cm'])} cm / {f(p['force_rmse_N'])} N"
        if phase == "circle_with_human":
            cell += f", {f(p['max_human_force_N'])} N"
        cells.append(cell)
    lines.append(f"| {label} | " + " | ".join(cells) + " |")

lines += ["", "| run, scenario | one contact: point / force RMSE | two contacts: point / force RMSE | contact-periods missed (one / two) | onsets detected, delay mean / max | false contacts, time |",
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
        lines.append(f"| {label}, {scenario} | {case(one)} | {case(two)} | {missed(one)} / {missed(two)} | "
                     f"{a['detected_onsets']} of {a['onsets']}, {delay} | {a['false_contacts']}, {f(a['false_contact_time_s'])} s |")

table = "\n".join(lines) + "\n"
(out / "table.md").write_text(table)
print(table)

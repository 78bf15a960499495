"""The table of scripts/model-error-figures.sh from its runs' summary.json files.

    /usr/bin/python3 scripts/model_error_figures_report.py OUT_DIR

Writes OUT_DIR/table.md and prints it. Bold: outside the paper's figure (15 N for the forces) or a
status other than Ok.
"""
import glob
import json
import math
import os
import sys

PAPER = {"circle": (0.86, 0.58), "circle_with_human": (1.14, 0.89), "constant_pose": (0.20, 0.10)}
VARIANTS = {"nominal": "as modelled", "lwr": "the LWR's errors", "p03": "0.3 kg at the flange", "p1": "1 kg at the flange",
            "tp1": "test point 1", "tp2": "test point 2", "tp3": "test point 3", "tp4": "test point 4", "tp5": "test point 5",
            "fp1": "fresh point 1", "fp2": "fresh point 2", "fp3": "fresh point 3", "fp4": "fresh point 4"}


def load(path):
    try:
        with open(os.path.join(path, "summary.json")) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def cell(value, bound):
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "–"
    text = f"{value:.2f}"
    return text if bound is None or value <= bound else f"**{text}**"


def not_ok(*summaries):
    counts = {}
    for s in summaries:
        if s is None:
            continue
        for k, v in s["status_counts"].items():
            if k != "ok":
                counts[k] = counts.get(k, 0) + v
        if s.get("plant_failed"):
            counts["plant failed"] = 1
    return "; ".join(f"**{k} {v}**" for k, v in counts.items()) or "all `Ok`"


def identified(s):
    d = s.get("disturbance") if s else None
    if not d or not d["at_end"]:
        return "–"
    e, t = d["at_end"][-1], d["truth"][-1]  # the payload's link, the last identified
    error = math.dist(e["center_m"], t["center_m"]) * 100 if t["mass_kg"] > 0 else float("nan")
    mass = f"{e['mass_kg']:.3f} kg (truth {t['mass_kg']:.3f})"
    return mass + ("" if math.isnan(error) else f", center {error:.2f} cm off")


def main(out):
    lines = ["| plant, feedback | model | offset-free | obstacle: max body force [N] | circle: pos. [cm] / force [N] "
             "| circle + hand: pos. [cm] / force [N] / hand [N] | constant pose: pos. [cm] / force [N] | statuses "
             "| identified on link 7 (hybrid) |", "|" + "---|" * 9,
             "| paper (real LWR) | | | 14.74 | 0.86 / 0.58 | 1.14 / 0.89 / < 15 | 0.20 / 0.10 | | |"]
    runs = sorted({os.path.basename(p).rsplit("_", 2)[0] for p in glob.glob(os.path.join(out, "*_hybrid_on"))})
    order = {v: i for i, v in enumerate(VARIANTS)}
    keyed = []
    for run in runs:
        plant, mode, variant = run.split("_", 2)
        keyed.append(((plant != "builtin", mode != "estimator", order.get(variant, 99)), plant, mode, variant))
    for _, plant, mode, variant in sorted(keyed):
        for feature in ("on", "off"):
            o = load(os.path.join(out, f"{plant}_{mode}_{variant}_obstacle_{feature}"))
            h = load(os.path.join(out, f"{plant}_{mode}_{variant}_hybrid_{feature}"))
            phases = {}
            for name in PAPER:
                p = h["phases"].get(name) if h else None
                phases[name] = p
            def pair(name):
                p = phases[name]
                if p is None:
                    return "–"
                bound = PAPER[name]
                return f"{cell(p['position_rmse_cm'], bound[0])} / {cell(p['force_rmse_N'], bound[1])}"
            human = phases["circle_with_human"]
            hand = cell(human["max_human_force_N"], 15.0) if human else "–"
            lines.append(f"| {'built-in' if plant == 'builtin' else 'MuJoCo'}, {mode} | {VARIANTS.get(variant, variant)} | {feature} "
                         f"| {cell(o['max_contact_force_N'], 15.0) if o else '–'} | {pair('circle')} "
                         f"| {pair('circle_with_human')} / {hand} | {pair('constant_pose')} | {not_ok(o, h)} "
                         f"| {identified(h) if feature == 'on' else ''} |")
    text = "\n".join(lines) + "\n\nBold: outside the paper's figure (15 N for the forces), or a status other than `Ok`.\n"
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write(text)
    print(text)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/model-error-figures")

"""The table of scripts/mujoco-figures.sh from its runs' summary.json files.

    /usr/bin/python3 scripts/mujoco_figures_report.py OUT_DIR

Writes OUT_DIR/table.md (the README table) and prints it.
"""
import json
import os
import sys

VARIANTS = [("builtin", "built-in plant"), ("mujoco", "MuJoCo, as shipped (μ = 1)"),
            ("mujoco_frictionless", "MuJoCo, frictionless (μ = 0)"),
            ("mujoco_lwr_errors", "MuJoCo (μ = 1) with the LWR's model errors")]
PAPER = {"obstacle": 14.74, "obstacle_no_feedback": 65.87, "circle_rmse_cm": 0.86, "circle_force_N": 0.58,
         "human_rmse_cm": 1.14, "human_force_rmse_N": 0.89, "human_max_N": 15.0, "pose_rmse_cm": 0.20, "pose_force_N": 0.10}


def load(out, name):
    with open(os.path.join(out, name, "summary.json")) as f:
        return json.load(f)


def phase(summary, name):
    return summary["phases"][name]


def cell(value, bound):
    if value is None:
        return "–"
    text = f"{value:.2f}"
    return text if bound is None or value <= bound else f"**{text}**"


def main(out):
    header = ("| plant | obstacle, feedback: max λ [N] | obstacle, no feedback [N] | circle: pos. RMSE [cm] / force RMSE [N] "
              "| circle + human: pos. [cm] / force [N] / human max [N] | constant pose: pos. [cm] / force [N] | statuses |")
    lines = [header, "|" + "---|" * 7,
             f"| paper (real LWR) | {PAPER['obstacle']} | {PAPER['obstacle_no_feedback']} | {PAPER['circle_rmse_cm']} / "
             f"{PAPER['circle_force_N']} | {PAPER['human_rmse_cm']} / {PAPER['human_force_rmse_N']} / < 15 | "
             f"{PAPER['pose_rmse_cm']} / {PAPER['pose_force_N']} | |"]
    for variant, title in VARIANTS:
        o = load(out, f"{variant}_obstacle")
        n = load(out, f"{variant}_obstacle_no_feedback")
        h = load(out, f"{variant}_hybrid")
        c, m, p = phase(h, "circle"), phase(h, "circle_with_human"), phase(h, "constant_pose")
        statuses = "; ".join(", ".join(f"{k} {v}" for k, v in s["status_counts"].items()) for s in (o, h))
        lines.append(
            f"| {title} | {cell(o['max_contact_force_N'], 15.0)} | {cell(n['max_contact_force_N'], None)} | "
            f"{cell(c['position_rmse_cm'], PAPER['circle_rmse_cm'])} / {cell(c['force_rmse_N'], PAPER['circle_force_N'])} | "
            f"{cell(m['position_rmse_cm'], PAPER['human_rmse_cm'])} / {cell(m['force_rmse_N'], PAPER['human_force_rmse_N'])} / "
            f"{cell(m['max_human_force_N'], 15.0)} | {cell(p['position_rmse_cm'], PAPER['pose_rmse_cm'])} / "
            f"{cell(p['force_rmse_N'], PAPER['pose_force_N'])} | {statuses} |")
    text = "\n".join(lines) + "\n\nBold: outside the paper's figure (15 N for the forces).\n"
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write(text)
    print(text)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/mujoco-figures")

"""The table and plot of scripts/stiffness-sweep.sh from its runs' summary.json files.

    /usr/bin/python3 scripts/stiffness_sweep_report.py OUT_DIR

Writes OUT_DIR/sweep.md (the README table) and OUT_DIR/stiffness_sweep.gp (gnuplot, run in OUT_DIR).
"""
import json
import os
import sys

STIFFNESSES = ["1e3", "1e4", "1e5", "1e6", "1e7"]
CONVENTIONS = {"ratio": "damping ratio kept (d = 50 N s/m · √(k/1e4))", "fixed": "damping fixed at 50 N s/m"}
LIMIT = 16.5  # λ_max = 15 N plus 10 %
LINK3_FORCE_COLUMN = 63  # log.csv, 1-based: link 3's true ‖λ‖ (7 joints)


def load(out, convention, k, feedback):
    path = os.path.join(out, f"{convention}_{k}_{feedback}", "summary.json")
    with open(path) as f:
        return json.load(f)


def verdict(s):
    o = s["onset"]
    statuses = s["status_counts"]
    ok = (o["max_after_impact_N"] is not None and o["max_after_impact_N"] <= LIMIT and list(statuses) == ["ok"]
          and o["losses_after_settling"] == 0 and o["settled_time_s"] is not None)
    return "pass" if ok else "**fail**"


def statuses(s):
    return ", ".join(f"{name} {count}" for name, count in s["status_counts"].items())


def main(out):
    lines = []
    for convention, title in CONVENTIONS.items():
        lines.append(f"{title}:\n")
        lines.append("| true k [N/m] | d [N s/m] | approach [mm/s] | impact, first 50 ms [N] | after it [N] | contacts made "
                     "| lost after 0.5 s | statuses | | without feedback: max [N] |")
        lines.append("|---|---|---|---|---|---|---|---|---|---|")
        for k in STIFFNESSES:
            s, n = load(out, convention, k, "feedback"), load(out, convention, k, "no_feedback")
            o = s["onset"]
            d = 50.0 * (float(k) / 1e4) ** 0.5 if convention == "ratio" else 50.0
            lines.append(f"| {k} | {d:.4g} | {1e3 * o['approach_speed_m_s']:.1f} | {o['impact_peak_N']:.1f} "
                         f"| {o['max_after_impact_N']:.2f} | {o['contacts_made']} | {o['losses_after_settling']} "
                         f"| {statuses(s)} | {verdict(s)} | {n['max_contact_force_N']:.1f} |")
        lines.append("")
    if os.path.isdir(os.path.join(out, "rigid_default_feedback")):  # PLANT=mujoco
        s, n = (json.load(open(os.path.join(out, f"rigid_default_{f}", "summary.json"))) for f in ("feedback", "no_feedback"))
        o = s["onset"]
        lines.append("MuJoCo's own rigid contact (solref 0.02 s, ratio 1; solimp 0.9–0.95):\n")
        lines.append("| approach [mm/s] | impact, first 50 ms [N] | after it [N] | contacts made | lost after 0.5 s "
                     "| statuses | | without feedback: max [N] |")
        lines.append("|---|---|---|---|---|---|---|---|")
        lines.append(f"| {1e3 * o['approach_speed_m_s']:.1f} | {o['impact_peak_N']:.1f} | {o['max_after_impact_N']:.2f} "
                     f"| {o['contacts_made']} | {o['losses_after_settling']} | {statuses(s)} | {verdict(s)} "
                     f"| {n['max_contact_force_N']:.1f} |")
        lines.append("")
    with open(os.path.join(out, "sweep.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))

    colors = ["#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e"]
    gp = ["# The stiffness sweep (scripts/stiffness-sweep.sh); rerun with `gnuplot stiffness_sweep.gp` here.",
          "set datafile separator ','", "set terminal pngcairo size 1200,1100 font ',11'",
          "set output 'stiffness_sweep.png'", "set grid", "set xrange [4.9:14]", "set key top right opaque box",
          "set multiplot layout 3,1 title 'Obstacle scenario: link 3 contact force against the box stiffness'"]
    panels = [("ratio", "feedback", "with feedback, damping ratio kept (impact peaks clipped at 40 N)", "[0:40]"),
              ("fixed", "feedback", "with feedback, damping fixed at 50 N s/m (clipped at 40 N)", "[0:40]"),
              ("ratio", "no_feedback", "without feedback, damping ratio kept", "[0:*]")]
    for i, (convention, feedback, title, yrange) in enumerate(panels):
        gp.append(f"set title '{title}'")
        gp.append(f"set yrange {yrange}")
        gp.append("set ylabel '|{/Symbol l}_3| [N]'")
        gp.append("set xlabel 'time [s]'" if i == len(panels) - 1 else "unset xlabel")
        plots = [f"{LIMIT} with lines dt 2 lw 2 lc rgb 'red' title '16.5 N'" if feedback == "feedback" else
                 "15 with lines dt 2 lw 2 lc rgb 'red' title '15 N'"]
        for k, color in zip(STIFFNESSES, colors):
            plots.append(f"'{convention}_{k}_{feedback}/log.csv' using 1:{LINK3_FORCE_COLUMN} with lines lw 1.5 "
                         f"lc rgb '{color}' title 'k = {k} N/m'")
        gp.append("plot " + ", ".join(plots))
    gp.append("unset multiplot")
    with open(os.path.join(out, "stiffness_sweep.gp"), "w") as f:
        f.write("\n".join(gp) + "\n")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/stiffness-sweep")

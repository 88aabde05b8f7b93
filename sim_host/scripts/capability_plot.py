#!/usr/bin/python3
"""Polar capability plots of a dp-capability result directory (Debian's /usr/bin/python3 with
python3-matplotlib).

    /usr/bin/python3 sim_host/scripts/capability_plot.py DIR [--title TEXT]

Reads DIR/level1_cases.csv and each DIR/level1_<case>.csv (written by `dp-capability level1`)
and writes DIR/capability_level1.png: the continuous DP number per direction (the environment
comes FROM the direction, relative to the bow, 0 deg up, clockwise), the intact case bold, the
worst-case failure groups dashed, each single thruster lost thin; a second panel gives the
highest thruster utilisation of the intact case at its integer number. When DIR also holds a
merged Level 3 campaign (level3_cases.csv, `dp-capability merge` or `local`), the intact Level 3
numbers are drawn on the first figure too, and DIR/capability_level3.png overlays Level 1
(thrusters), Level 1 within the controller's force limits and Level 3 (the firmware cycle in the
loop) for the intact case, the worst single thruster lost (lowest Level 3 number, then lowest
Level 1) and each failure group.

    /usr/bin/python3 sim_host/scripts/capability_plot.py DIR --png A.png --png3 B.png
copies the figures to A.png and B.png (the committed figures of the README).
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def save(fig, out, copy):
    """The figure at 110 dpi, and a smaller copy (the committed README figures) if asked."""
    fig.savefig(out, dpi=110)
    print(f"capability_plot: wrote {out}")
    if copy:
        fig.savefig(copy, dpi=80)
        print(f"capability_plot: wrote {copy}")
    plt.close(fig)


def closed(values):
    return values + values[:1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--title", default="")
    ap.add_argument("--png", default="", help="write the Level 1 figure here too")
    ap.add_argument("--png3", default="", help="write the Level 3 figure here too")
    a = ap.parse_args()
    index = os.path.join(a.dir, "level1_cases.csv")
    if not os.path.exists(index):
        print(f"capability_plot: {index}: no such file (run dp-capability level1 first)",
              file=sys.stderr)
        return 2
    cases = read_rows(index)
    fig = plt.figure(figsize=(13, 6.5))
    ax = fig.add_subplot(1, 2, 1, projection="polar")
    ax.set_theta_zero_location("N")
    ax.set_theta_direction(-1)
    intact_rows = None
    for c in cases:
        rows = read_rows(os.path.join(a.dir, c["file"]))
        th = closed([math.radians(float(r["direction_deg"])) for r in rows])
        dp = closed([float(r["dp_number_continuous"]) for r in rows])
        if c["case"] == "intact":
            intact_rows = rows
            ax.plot(th, dp, color="black", lw=2.5, label="intact", zorder=5)
            lim = closed([float(r["dp_number_within_limits_continuous"]) for r in rows])
            ax.plot(th, lim, color="black", lw=1.5, ls=":", zorder=5,
                    label="intact, within the controller's force limits")
            l3 = os.path.join(a.dir, "level3_intact.csv")
            if os.path.exists(l3):
                r3 = read_rows(l3)
                ax.plot(closed([math.radians(float(r["direction_deg"])) for r in r3]),
                        closed([float(r["dp_number"]) for r in r3]), color="tab:red", lw=2.5,
                        marker="o", ms=3, zorder=6, label="intact, Level 3 (firmware in the loop)")
        elif c["group"] == "1":
            ax.plot(th, dp, lw=1.8, ls="--", label=c["case"])
        else:
            ax.plot(th, dp, lw=0.8, alpha=0.7, label=c["case"])
    ax.set_rlim(0, 11)
    ax.set_rticks(range(0, 12))
    ax.set_title("DNV-ST-0111 Level 1: DP number per direction\n"
                 "(environment from; 0 deg = head-on, 90 deg = from starboard)", fontsize=10)
    fig.legend(loc="lower center", ncol=4, fontsize=7)
    if intact_rows is not None:
        ax2 = fig.add_subplot(1, 2, 2, projection="polar")
        ax2.set_theta_zero_location("N")
        ax2.set_theta_direction(-1)
        th = closed([math.radians(float(r["direction_deg"])) for r in intact_rows])
        ut = closed([100.0 * float(r["max_utilisation"]) for r in intact_rows])
        ax2.plot(th, ut, color="tab:red", lw=2)
        ax2.set_rlim(0, 110)
        ax2.set_title("intact: highest thruster utilisation at the integer number [%]",
                      fontsize=10, pad=30)
    if a.title:
        fig.suptitle(a.title)
    fig.tight_layout(rect=(0, 0.12, 1, 1))
    save(fig, os.path.join(a.dir, "capability_level1.png"), a.png)
    if os.path.exists(os.path.join(a.dir, "level3_cases.csv")):
        return plot_level3(a, cases)
    return 0


def lowest(rows, key):
    return min(float(r[key]) for r in rows)


def plot_level3(a, cases1):
    """Level 1, Level 1 within limits and Level 3 per case, one polar panel per case shown."""
    l1 = {c["case"]: read_rows(os.path.join(a.dir, c["file"])) for c in cases1}
    cases3 = read_rows(os.path.join(a.dir, "level3_cases.csv"))
    l3 = {c["case"]: read_rows(os.path.join(a.dir, c["file"])) for c in cases3}
    singles = [c["case"] for c in cases3 if c["group"] == "0" and c["case"] != "intact"]
    shown = ["intact"] if "intact" in l3 else []
    if singles:
        shown.append(min(singles, key=lambda n: (lowest(l3[n], "dp_number"),
                                                 lowest(l1[n], "dp_number_continuous"))))
    shown += [c["case"] for c in cases3 if c["group"] == "1"]
    shown = shown[:4]
    fig = plt.figure(figsize=(4.6 * len(shown), 5.6))
    for i, name in enumerate(shown):
        ax = fig.add_subplot(1, len(shown), i + 1, projection="polar")
        ax.set_theta_zero_location("N")
        ax.set_theta_direction(-1)
        r1 = l1[name]
        th1 = closed([math.radians(float(r["direction_deg"])) for r in r1])
        ax.plot(th1, closed([float(r["dp_number_continuous"]) for r in r1]), color="black",
                lw=1.8, label="Level 1 (thrusters)")
        ax.plot(th1, closed([float(r["dp_number_within_limits_continuous"]) for r in r1]),
                color="black", lw=1.2, ls=":", label="Level 1 within the controller's limits")
        r3 = l3[name]
        ax.plot(closed([math.radians(float(r["direction_deg"])) for r in r3]),
                closed([float(r["dp_number"]) for r in r3]), color="tab:red", lw=2, marker="o",
                ms=3, label="Level 3 (firmware in the loop)")
        ax.set_rlim(0, 11)
        ax.set_rticks(range(0, 12, 2))
        peak = max(float(r["peak_utilisation"]) for r in r3)
        ax.set_title(f"{name}\nLevel 3 lowest {int(lowest(r3, 'dp_number'))}, "
                     f"peak utilisation {100 * peak:.0f} %", fontsize=9, pad=18)
        if i == 0:
            handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=8)
    fig.suptitle((a.title + ": " if a.title else "") +
                 "DP number per direction (environment from; 0 deg head-on, 90 deg from starboard)",
                 fontsize=10)
    fig.tight_layout(rect=(0, 0.07, 1, 0.95))
    save(fig, os.path.join(a.dir, "capability_level3.png"), a.png3)
    return 0


if __name__ == "__main__":
    sys.exit(main())

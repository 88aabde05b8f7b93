#!/usr/bin/python3
"""Polar capability plots of a dp-capability result directory (Debian's /usr/bin/python3 with
python3-matplotlib).

    /usr/bin/python3 sim_host/scripts/capability_plot.py DIR [--title TEXT]

Reads DIR/level1_cases.csv and each DIR/level1_<case>.csv (written by `dp-capability level1`)
and writes DIR/capability_level1.png: the continuous DP number per direction (the environment
comes FROM the direction, relative to the bow, 0 deg up, clockwise), the intact case bold, the
worst-case failure groups dashed, each single thruster lost thin; a second panel gives the
highest thruster utilisation of the intact case at its integer number.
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


def closed(values):
    return values + values[:1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--title", default="")
    ap.add_argument("--png", default="", help="write the figure here too")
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
    out = os.path.join(a.dir, "capability_level1.png")
    fig.savefig(out, dpi=110)
    print(f"capability_plot: wrote {out}")
    if a.png:
        fig.savefig(a.png, dpi=80)
        print(f"capability_plot: wrote {a.png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

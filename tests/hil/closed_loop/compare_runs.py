#!/usr/bin/python3
"""Compare the trajectories of two closed-loop runs (tests 3 and time scale; /usr/bin/python3).

    compare_runs.py RUN_A RUN_B [--north 100 --east 100] [--tol-pos-m X] [--tol-head-deg X]
                    [--after-s 30 --tol-pos-after-m X --tol-head-after-deg X]
                    [--label-a A --label-b B] [--align setpoint|plant-time] [--require-timing]

A run is a HIL output directory (plant/truth.csv: the plant's truth at every tick, plant time;
the setpoint time is the first OperatorCommand on the control bus whose target is (NORTH, EAST))
or a dp-sim output directory (timeseries.csv: truth at every control step; the setpoint time is
summary.json's engage_time_s, when the operator panel sends the target). The two are aligned
at their setpoint times (--align setpoint) or compared at equal plant time from A's setpoint on
(--align plant-time); B is interpolated linearly onto A's samples over the time both cover.
Printed: the setpoint times, max and RMS of |position difference| (horizontal) and |heading
difference|, the same from AFTER_S after the setpoint and over the last 100 s, and each run's
final error to the target. Asserted: max differences within TOL_POS_M and TOL_HEAD_DEG over the
whole run and within TOL_POS_AFTER_M and TOL_HEAD_AFTER_DEG from AFTER_S on; with
--require-timing, no overrun and no slip in dpfw and dp-plant-node of each HIL run.
"""
import argparse
import json
import math
import os
import sys

import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from closed_loop_lib import check, finish, load_csv_columns, load_truth, operator_commands, parse_timing, rms


def load_run(path, north, east):
    """(kind, time_s, north, east, heading_deg unwrapped, setpoint time s)."""
    if os.path.exists(os.path.join(path, "timeseries.csv")):
        ts = load_csv_columns(os.path.join(path, "timeseries.csv"),
                              ["time_s", "north_m", "east_m", "heading_deg"])
        with open(os.path.join(path, "summary.json")) as f:
            t_sp = float(json.load(f)["engage_time_s"])
        return ("sil", ts["time_s"], ts["north_m"], ts["east_m"],
                np.degrees(np.unwrap(np.radians(ts["heading_deg"]))), t_sp)
    truth = load_truth(path)
    cmds = [c for c in operator_commands(path, truth)
            if abs(c[2] - north) < 0.06 and abs(c[3] - east) < 0.06]
    if not cmds:
        raise SystemExit("%s: no OperatorCommand with the target (%.1f, %.1f) on the bus" % (
            path, north, east))
    return ("hil", truth["time_s"], truth["north_m"], truth["east_m"],
            np.degrees(truth["yaw_rad"]), cmds[0][0])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run_a")
    ap.add_argument("run_b")
    ap.add_argument("--north", type=float, default=100.0)
    ap.add_argument("--east", type=float, default=100.0)
    ap.add_argument("--heading-deg", type=float, default=30.0)
    ap.add_argument("--tol-pos-m", type=float, default=float("inf"))
    ap.add_argument("--tol-head-deg", type=float, default=float("inf"))
    ap.add_argument("--after-s", type=float, default=30.0)
    ap.add_argument("--tol-pos-after-m", type=float, default=float("inf"))
    ap.add_argument("--tol-head-after-deg", type=float, default=float("inf"))
    ap.add_argument("--label-a", default="A")
    ap.add_argument("--label-b", default="B")
    ap.add_argument("--align", choices=("setpoint", "plant-time"), default="setpoint")
    ap.add_argument("--require-timing", action="store_true")
    a = ap.parse_args()

    ra = load_run(a.run_a, a.north, a.east)
    rb = load_run(a.run_b, a.north, a.east)
    for lab, r in ((a.label_a, ra), (a.label_b, rb)):
        print("%s: %s run, setpoint at %.3f s, %.1f s after it" % (lab, r[0], r[5], r[1][-1] - r[5]))
        fin = np.hypot(r[2][-1] - a.north, r[3][-1] - a.east)
        print("  final position error %.3f m, heading error %.3f deg" % (
            fin, abs(math.remainder(r[4][-1] - a.heading_deg, 360.0))))
    # setpoint: both clocks start at the setpoint; plant-time: the plants' own time (the
    # environment, a function of plant time from the same seed, then matches sample by sample),
    # compared from A's setpoint on.
    t_sp = ra[5] if a.align == "plant-time" else 0.0
    ta = ra[1] - (t_sp if a.align == "plant-time" else ra[5])
    tb = rb[1] - (t_sp if a.align == "plant-time" else rb[5])
    end = min(ta[-1], tb[-1])
    w = (ta >= 0.0) & (ta <= end)
    tau = ta[w]
    dn = ra[2][w] - np.interp(tau, tb, rb[2])
    de = ra[3][w] - np.interp(tau, tb, rb[3])
    dpos = np.hypot(dn, de)
    dhead = np.abs(ra[4][w] - np.interp(tau, tb, rb[4]))
    hold = tau >= end - 100.0
    after = tau >= a.after_s
    print("aligned at %s: %.1f s compared from %s's setpoint on, %d samples of %s" % (
        "the setpoints" if a.align == "setpoint" else "plant time", end, a.label_a, len(tau),
        a.label_a))
    print("position_difference_max_m %.3f (at %.1f s after the setpoint)" % (
        dpos.max(), tau[int(np.argmax(dpos))]))
    print("position_difference_rms_m %.3f" % rms(dpos))
    print("heading_difference_max_deg %.3f (at %.1f s)" % (dhead.max(), tau[int(np.argmax(dhead))]))
    print("heading_difference_rms_deg %.3f" % rms(dhead))
    print("hold (last 100 s): position difference max %.3f m, heading difference max %.3f deg" % (
        dpos[hold].max(), dhead[hold].max()))
    print("after %.0f s: position difference max %.3f m rms %.3f m, heading difference max %.3f deg" % (
        a.after_s, dpos[after].max(), rms(dpos[after]), dhead[after].max()))
    check(dpos.max() <= a.tol_pos_m, "trajectories within %.2f m" % a.tol_pos_m)
    check(dhead.max() <= a.tol_head_deg, "headings within %.2f deg" % a.tol_head_deg)
    check(dpos[after].max() <= a.tol_pos_after_m,
          "trajectories within %.2f m from %.0f s after the setpoint" % (a.tol_pos_after_m, a.after_s))
    check(dhead[after].max() <= a.tol_head_after_deg,
          "headings within %.2f deg from %.0f s after the setpoint" % (a.tol_head_after_deg, a.after_s))
    if a.require_timing:
        for lab, path, r in ((a.label_a, a.run_a, ra), (a.label_b, a.run_b, rb)):
            if r[0] != "hil":
                continue
            tim = parse_timing(path)
            print("%s timing: dpfw overruns %d slips %d lateness p99 %.0f max %.0f us (dpfw clock); "
                  "plant overruns %d slips %d lateness p99 %.0f max %.0f us (wall)" % (
                      lab, tim.get("dpfw_overruns", -1), tim.get("dpfw_slips", -1),
                      tim.get("dpfw_lateness_p99_us", -1), tim.get("dpfw_lateness_max_us", -1),
                      tim.get("plant_overruns", -1), tim.get("plant_slips", -1),
                      tim.get("plant_lateness_p99_us", -1), tim.get("plant_lateness_max_us", -1)))
            check(tim.get("dpfw_overruns") == 0 and tim.get("dpfw_slips") == 0
                  and tim.get("plant_overruns") == 0 and tim.get("plant_slips") == 0,
                  "%s: no overrun, no slip in dpfw and dp-plant-node" % lab)
    return finish()


if __name__ == "__main__":
    sys.exit(main())

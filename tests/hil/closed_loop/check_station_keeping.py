#!/usr/bin/python3
"""Checks of the station-keeping HIL run (test 2; run under Debian's /usr/bin/python3).

    check_station_keeping.py OUT_DIR [--hold-s 1200] [--start-up-s 0] [--thrusters JSON]
                             [--assert-goal pos_rms|pos_max|head_rms|head_max ...]
                             [--max-pos-rms-m X --max-pos-max-m X --max-head-rms-deg X
                              --max-head-max-deg X] [--lf-cutoff-hz 0.04]

From the plant's truth (OUT_DIR/plant/truth.csv, every plant tick) from START_UP_S to HOLD_S
simulated seconds after the engage (the first OperatorCommand on the control bus; the SIL sets
judge from 180 s, sim_host/scenarios/station_keeping/README.md "Start-up"): position error (horizontal
distance to the setpoint dpfw holds, its logged sp_n/sp_e/sp_psi) and heading error, RMS and
maximum, for the total motion and for the low-frequency motion (north, east and heading through
a zero-phase 2nd-order Butterworth low-pass, forward and backward, cut-off LF_CUTOFF_HZ: removes
the wave-frequency motion, JONSWAP Tp 8.5 s, -38 dB at 1/8.5 Hz). Thrust utilisation from
thrusters.csv: per thruster mean |thrust| / limit (the rated forward or reverse thrust of
the thruster file) and the share of plant ticks with any thruster at >= 99 % of its limit.
Loop timing of dpfw and dp-plant-node: no overrun, no slip.

Commanded force (dpfw.csv tau_x/tau_y/tau_n, the controller's output after the demand filter):
total variation per 100 s over the hold, in limits (--limits, Table 3). Alarms (dpfw.csv
alarms): rising edges per bit from --alarm-from-s after the engage on.

Asserted (exit 1 on a failure): issue 12's goals that the default meets in condition 1 (force
variation <= 5 limits per 100 s per axis; no alarm rising edge after start-up but `saturation`,
which rises only for a limit held for its 5 s delay), the bounds given with --max-* (regression
bounds: what the firmware measures, with a margin, tests/hil/closed_loop/run_closed_loop.sh) and
the timing. Issue 12's footprint and heading goals for condition 1 (low-frequency 0.5 m RMS,
2 m max, 0.3 deg RMS, 1.5 deg max) are printed as GOAL lines, PASS or NOT MET; those named with
--assert-goal (the ones the default meets in SIL and here) are asserted too.
"""
import argparse
import json
import math
import os
import sys

import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from closed_loop_lib import (alarm_names, check, finish, butter2_lowpass_zero_phase, load_csv_columns, load_truth,
                             operator_commands, parse_timing, read_csv, rms, wrap_deg)


def goal(value, bound, what):
    print("GOAL %-38s %8.3f <= %5.2f %s" % (what, value, bound, "PASS" if value <= bound else "NOT MET"))


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser()
    ap.add_argument("out_dir")
    ap.add_argument("--hold-s", type=float, default=1200.0)
    ap.add_argument("--thrusters", default=os.path.join(
        here, "..", "..", "..", "firmware", "config", "vessels", "paper_ship_76m", "thrusters.json"))
    ap.add_argument("--max-pos-rms-m", type=float, default=float("inf"))
    ap.add_argument("--max-pos-max-m", type=float, default=float("inf"))
    ap.add_argument("--max-head-rms-deg", type=float, default=float("inf"))
    ap.add_argument("--max-head-max-deg", type=float, default=float("inf"))
    ap.add_argument("--lf-cutoff-hz", type=float, default=0.04)
    ap.add_argument("--limits", type=float, nargs=3, default=[1.0e6, 3.0e5, 7.62e6],
                    help="generalised force limits surge N, sway N, yaw N m (Table 3)")
    ap.add_argument("--max-tv-limits-per-100s", type=float, default=5.0)
    ap.add_argument("--alarm-from-s", type=float, default=60.0)
    ap.add_argument("--start-up-s", type=float, default=0.0,
                    help="the figures are taken from this long after the engage on")
    ap.add_argument("--assert-goal", action="append", default=[],
                    choices=["pos_rms", "pos_max", "head_rms", "head_max"],
                    help="assert this low-frequency goal of issue 12 (repeatable)")
    a = ap.parse_args()

    truth = load_truth(a.out_dir)
    t = truth["time_s"]
    cmds = operator_commands(a.out_dir, truth)
    check(len(cmds) > 0, "operator command (engage) on the control bus")
    if not cmds:
        return 1
    t_engage = cmds[0][0]
    t0, t1 = t_engage + a.start_up_s, t_engage + a.hold_s
    check(a.start_up_s < a.hold_s, "start-up shorter than the hold")
    print("engage_plant_time_s %.2f (figures from %.0f s after it)" % (t_engage, a.start_up_s))
    print("plant_time_end_s %.2f" % t[-1])
    check(t[-1] >= t1 - 0.5, "run covers %.0f s after the engage" % a.hold_s)

    # The setpoint dpfw holds (engaged at its estimate): its log after the engage.
    dpfw = [r for r in read_csv(os.path.join(a.out_dir, "dpfw.csv")) if r["mode"] != "0"]
    check(len(dpfw) > 0, "dpfw logged DP mode")
    if not dpfw:
        return 1
    sp = np.array([[float(r["sp_n"]), float(r["sp_e"]), float(r["sp_psi"])] for r in dpfw])
    sp_n, sp_e, sp_psi = sp[0]
    sp_change = float(np.max(np.abs(sp - sp[0]), axis=0).max())
    print("setpoint_held %.3f m N %.3f m E %.3f deg (offset from (0, 0, 0 deg): %.3f m)" % (
        sp_n, sp_e, math.degrees(sp_psi), math.hypot(sp_n, sp_e)))
    check(sp_change < 1e-6, "setpoint constant while engaged (no setpoint change)")

    fs = 1.0 / float(np.median(np.diff(t)))
    win = (t >= t0) & (t <= t1)
    psi_deg = np.degrees(truth["yaw_rad"])
    figures = {}
    for name, n, e, p in (
            ("total", truth["north_m"], truth["east_m"], psi_deg),
            ("lf", butter2_lowpass_zero_phase(truth["north_m"], fs, a.lf_cutoff_hz),
             butter2_lowpass_zero_phase(truth["east_m"], fs, a.lf_cutoff_hz),
             butter2_lowpass_zero_phase(psi_deg, fs, a.lf_cutoff_hz))):
        pos = np.hypot(n[win] - sp_n, e[win] - sp_e)
        head = np.abs(wrap_deg(p[win] - math.degrees(sp_psi)))
        f = figures[name] = {"pos_rms": rms(pos), "pos_max": float(pos.max()),
                             "head_rms": rms(head), "head_max": float(head.max()),
                             "n_rms": rms(n[win] - sp_n), "e_rms": rms(e[win] - sp_e)}
        label = "total motion" if name == "total" else (
            "low-frequency motion (Butterworth 2nd order zero phase, fc %.3f Hz)" % a.lf_cutoff_hz)
        print("%s (%d plant ticks, %.0f s):" % (label, int(win.sum()), t1 - t0))
        print("  %s_position_error_rms_m %.3f (north %.3f, east %.3f)" % (
            name, f["pos_rms"], f["n_rms"], f["e_rms"]))
        print("  %s_position_error_max_m %.3f" % (name, f["pos_max"]))
        print("  %s_heading_error_rms_deg %.3f" % (name, f["head_rms"]))
        print("  %s_heading_error_max_deg %.3f" % (name, f["head_max"]))

    # Thrust utilisation.
    with open(a.thrusters) as fh:
        specs = json.load(fh)["thrusters"]
    cols = ["time_s"] + ["t%d_%s_thrust_N" % (k, s["id"]) for k, s in enumerate(specs)]
    thr = load_csv_columns(os.path.join(a.out_dir, "plant", "thrusters.csv"), cols)
    twin = (thr["time_s"] >= t0) & (thr["time_s"] <= t1)
    any_limit = np.zeros(int(twin.sum()), dtype=bool)
    print("thrust utilisation (mean |thrust| / limit, share of time at >= 99 % of the limit):")
    for k, s in enumerate(specs):
        f = thr[cols[k + 1]][twin]
        fwd = s["max_thrust_N"]["value"]
        rev = abs(s.get("min_thrust_N", {}).get("value", 0.0))
        limit = np.where(f >= 0.0, fwd, rev if rev > 0 else fwd)
        ratio = np.abs(f) / limit
        at = ratio >= 0.99
        any_limit |= at
        print("  %-15s mean %.3f  p99 %.3f  at limit %.2f %%" % (
            s["id"], float(ratio.mean()), float(np.percentile(ratio, 99)), 100.0 * at.mean()))
    print("thrust_any_at_limit_percent %.2f" % (100.0 * any_limit.mean()))

    # Loop timing.
    tim = parse_timing(a.out_dir)
    print("timing dpfw: cycles %d overruns %d slips %d lateness p50 %.0f us p99 %.0f us max %.0f us "
          "(dpfw clock)" % (tim.get("dpfw_cycles", -1), tim.get("dpfw_overruns", -1),
                            tim.get("dpfw_slips", -1), tim.get("dpfw_lateness_p50_us", -1),
                            tim.get("dpfw_lateness_p99_us", -1), tim.get("dpfw_lateness_max_us", -1)))
    print("timing plant: cycles %d overruns %d slips %d lateness p50 %.0f us p99 %.0f us max %.0f us "
          "(wall)" % (tim.get("plant_cycles", -1), tim.get("plant_overruns", -1),
                      tim.get("plant_slips", -1), tim.get("plant_lateness_p50_us", -1),
                      tim.get("plant_lateness_p99_us", -1), tim.get("plant_lateness_max_us", -1)))
    check(tim.get("dpfw_overruns") == 0 and tim.get("dpfw_slips") == 0, "dpfw: no overrun, no slip")
    check(tim.get("plant_overruns") == 0 and tim.get("plant_slips") == 0,
          "dp-plant-node: no overrun, no slip")

    # Commanded force variation and alarm edges from dpfw's log (issue 12).
    dt = np.array([float(r["time_s"]) for r in dpfw])
    dwin = (dt >= t0) & (dt <= t1)
    span = float(dt[dwin][-1] - dt[dwin][0]) if dwin.sum() > 1 else 0.0
    # dpfw's log ends when the guest stops it, a few tens of plant seconds before the plant's.
    check(span >= 0.95 * (t1 - t0), "dpfw log covers 95 %% of the window (%.0f s)" % span)
    tv = []
    for k, (col, lim) in enumerate(zip(("tau_x", "tau_y", "tau_n"), a.limits)):
        tau = np.array([float(r[col]) for r in dpfw])[dwin]
        tv.append(float(np.abs(np.diff(tau)).sum()) / lim / max(span, 1e-9) * 100.0)
    print("commanded force total variation per 100 s (limits): surge %.3f sway %.3f yaw %.3f" % tuple(tv))
    alarms = np.array([int(r["alarms"]) for r in dpfw])
    awin = dt >= t_engage + a.alarm_from_s
    al = alarms[awin]
    names = alarm_names()  # firmware/app/alarms.hpp
    edges = {}
    for b in range(32):
        bit = (al >> b) & 1
        n = int(((bit[1:] == 1) & (bit[:-1] == 0)).sum()) + int(len(bit) > 0 and bit[0] == 1)
        if n:
            edges[names[b] if b < len(names) else "bit%d" % b] = n
    print("alarm rising edges from %.0f s after the engage: %s" % (a.alarm_from_s, edges or "none"))

    # Issue 12's goals (condition 1) and the asserted bounds.
    tot, lf = figures["total"], figures["lf"]
    for axis, v in zip(("surge", "sway", "yaw"), tv):
        goal(v, a.max_tv_limits_per_100s, "force variation %s (limits/100 s)" % axis)
        check(v <= a.max_tv_limits_per_100s,
              "force variation %s <= %.1f limits per 100 s" % (axis, a.max_tv_limits_per_100s))
    other = sum(n for k, n in edges.items() if k != "saturation")
    goal(float(other), 0.0, "alarm edges after start-up (not saturation)")
    check(other == 0, "no alarm rising edge after start-up but saturation")
    for key, bound, what in (("pos_rms", 0.5, "low-frequency position error RMS (m)"),
                             ("pos_max", 2.0, "low-frequency position error max (m)"),
                             ("head_rms", 0.3, "low-frequency heading error RMS (deg)"),
                             ("head_max", 1.5, "low-frequency heading error max (deg)")):
        goal(lf[key], bound, what)
        if key in a.assert_goal:
            check(lf[key] <= bound, "issue 12 goal: %s <= %.1f" % (what, bound))
    check(tot["pos_rms"] <= a.max_pos_rms_m, "total position error RMS <= %.2f m" % a.max_pos_rms_m)
    check(tot["pos_max"] <= a.max_pos_max_m, "total position error max <= %.2f m" % a.max_pos_max_m)
    check(tot["head_rms"] <= a.max_head_rms_deg,
          "total heading error RMS <= %.2f deg" % a.max_head_rms_deg)
    check(tot["head_max"] <= a.max_head_max_deg,
          "total heading error max <= %.2f deg" % a.max_head_max_deg)

    return finish()


if __name__ == "__main__":
    sys.exit(main())

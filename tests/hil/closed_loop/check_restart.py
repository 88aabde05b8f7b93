#!/usr/bin/python3
"""Checks of the HIL restart run (issue 13; run under Debian's /usr/bin/python3).

    check_restart.py OUT_DIR --hold-s S --restart-at A --gap G

dpfw held station in condition 2; A s after the engage it was killed (SIGKILL) and G s later
started again with the same --state-file (closed_loop_guest.sh --restart). Asserted (exit 1 on
a failure), from the plant's truth and both dpfw logs (dpfw.csv before, dpfw2.csv after; at
--time-scale 1 both run on the guest's CLOCK_MONOTONIC, so one offset puts them on plant time):
- the second dpfw said it resumes, and its log reaches DP within G + RESUME_BOUND_S s of the kill;
- it holds the setpoint the first one held (0.05 m, 0.1 deg: the state file's resolution);
- resumed_after_restart rose in its log;
- with --latched ID: the thruster that was latched (thruster_mismatch) before the restart is
  latched after it from the first row, and its drive gets no enabled command after the kill;
- position within 5 m of the setpoint and heading within 3 deg from the engage to the end
  (issue 13's criteria; the drift while no controller runs included).
"""
import argparse
import math
import os
import sys

import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from closed_loop_lib import (alarm_names, check, engaged_run, finish, read_csv, thruster_layout,
                             wrap_deg)

ALARMS = alarm_names()
RESUME_BOUND_S = 5.0  # dpfw start-up, E2E re-sync of the drives and the first valid estimate
MAX_EXCURSION_M = 5.0
MAX_HEADING_DEG = 3.0


def last_dpfw_frame_before_silence(out_dir, truth, t_from):
    """Plant time of the last ThrusterCommand0 (0x110, sent by dpfw every cycle) before the
    longest pause of that frame after t_from."""
    clocks = []
    with open(os.path.join(out_dir, "plant", "bus.log")) as f:
        for line in f:
            parts = line.split()
            if len(parts) == 3 and parts[1] == "vcan1" and parts[2].startswith("110#"):
                clocks.append(float(parts[0].strip("()")))
    times = np.interp(clocks, truth["clock_s"], truth["time_s"])
    times = times[times >= t_from]
    gaps = np.diff(times)
    return float(times[int(np.argmax(gaps))]) if len(gaps) else float("nan")


def check_latch_kept(out_dir, tid, second, truth, t_kill):
    """The latch of thruster `tid` survived: thruster_mismatch from dpfw2's first row on, and
    no enabled command accepted by that drive after the kill (plant/commands.csv)."""
    bit = 1 << ALARMS.index("thruster_mismatch")
    check(len(second) > 0 and all(int(r["alarms"]) & bit for r in second),
          "thruster_mismatch latched in every row of the second dpfw")
    k = [name for name, _ in thruster_layout()].index(tid)
    rows = read_csv(os.path.join(out_dir, "plant", "commands.csv"))
    clock_kill = float(np.interp(t_kill, truth["time_s"], truth["clock_s"]))
    enabled = [r for r in rows if int(r["thruster"]) == k and r["accepted"] == "1" and
               r["enable"] == "1" and float(r["clock_s"]) > clock_kill]
    print("  %s (thruster %d): %d enabled commands accepted after the kill" % (tid, k, len(enabled)))
    check(not enabled, "%s stays stopped after the restart" % tid)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out_dir")
    ap.add_argument("--hold-s", type=float, required=True)
    ap.add_argument("--restart-at", type=float, required=True)
    ap.add_argument("--gap", type=float, required=True)
    ap.add_argument("--latched", default="", help="thruster id latched before the restart")
    a = ap.parse_args()
    run = engaged_run(a.out_dir)
    if run is None:
        return finish()
    truth, t_engage, first, offset, _ = run
    t = truth["time_s"]
    sp = [float(first[-1][k]) for k in ("sp_n", "sp_e", "sp_psi")]  # the last one logged
    with open(os.path.join(a.out_dir, "dpfw2.out")) as f:
        out2 = f.read()
    check("dpfw: resuming DP after a restart" in out2, "the second dpfw resumes from the state file")
    second = read_csv(os.path.join(a.out_dir, "dpfw2.csv"))
    dp2 = [r for r in second if r["mode"] != "0"]
    check(len(dp2) > 0, "the second dpfw logged DP mode")
    if not dp2:
        return finish()
    # The kill: the last frame of the first dpfw on the control bus (its CSV log is buffered,
    # and SIGKILL loses the buffer's tail), the longest silence of the DPFW heartbeat/commands.
    t_kill = last_dpfw_frame_before_silence(a.out_dir, truth, t_engage)
    t_resume = float(dp2[0]["time_s"]) - offset
    print("killed at %.2f s plant time (the first dpfw's last frame), DP again at %.2f s: %.2f s "
          "without a controller (gap %.1f s)" % (t_kill, t_resume, t_resume - t_kill, a.gap))
    check(t_resume - t_kill <= a.gap + RESUME_BOUND_S,
          "DP resumed within %.1f s of the kill" % (a.gap + RESUME_BOUND_S))
    sp2 = [float(dp2[0][k]) for k in ("sp_n", "sp_e", "sp_psi")]
    print("setpoint after the restart %.2f m N %.2f m E %.2f deg" % (sp2[0], sp2[1], math.degrees(sp2[2])))
    check(abs(sp2[0] - sp[0]) <= 0.05 and abs(sp2[1] - sp[1]) <= 0.05 and
          abs(wrap_deg(math.degrees(sp2[2] - sp[2]))) <= 0.1, "the held setpoint kept")
    bit = 1 << ALARMS.index("resumed_after_restart")
    check(any(int(r["alarms"]) & bit for r in dp2), "resumed_after_restart raised")

    if a.latched:
        check_latch_kept(a.out_dir, a.latched, second, truth, t_kill)

    win = (t >= t_engage) & (t <= t_engage + a.hold_s)
    pos = np.hypot(truth["north_m"][win] - sp[0], truth["east_m"][win] - sp[1])
    head = np.abs(wrap_deg(np.degrees(truth["yaw_rad"][win]) - math.degrees(sp[2])))
    around = (t >= t_kill) & (t <= t_resume + 60.0)
    drift = np.hypot(truth["north_m"][around] - sp[0], truth["east_m"][around] - sp[1])
    print("excursion_max_m %.3f heading_max_deg %.3f (engage to +%.0f s); around the restart "
          "(kill to resume + 60 s) %.3f m" % (float(pos.max()), float(head.max()), a.hold_s,
                                              float(drift.max())))
    check(float(pos.max()) <= MAX_EXCURSION_M, "position within %.0f m of the setpoint" % MAX_EXCURSION_M)
    check(float(head.max()) <= MAX_HEADING_DEG, "heading within %.0f deg" % MAX_HEADING_DEG)
    return finish()


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Checks of the HIL hang run (issue 13; run under Debian's /usr/bin/python3).

    check_hang.py OUT_DIR --hang-at 60 --gap 10 [--hold-s 180]

dpfw was stopped (SIGSTOP) HANG_AT s after the engage and continued GAP s later, with nothing
supervising it (under systemd the watchdog would restart it after WatchdogSec: tested in
tests/hil/dpfw). Asserted (exit 1 on a failure), from the plant's truth and thruster log and
dpfw's log:
- the drives ramp to zero on their command timeout while no controller commands them: every
  thruster's real thrust below 2 % of its rating from RAMP_S after the hang's start to its end
  (command timeout 0.5 s plus the ramp of 0.5 rated thrust per second from full, with margin);
- dpfw resumes: the thrust rises again within 5 s after the hang, and dpfw is in DP (not
  degraded) for the last 60 s;
- position within 5 m and heading within 3 deg of the setpoint from the engage to the end;
- the stall is alerted once it is over: cycle_overruns (a stall counts every period it skipped)
  within 3 s of its end.
Printed: the drift during the hang, the estimator's catch-up after it, the alerts it raised.
"""
import argparse
import os
import sys

import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from closed_loop_lib import (ALERT_LINE, check, dpfw_counters, engaged_run, finish,  # noqa: E402
                             read_csv,
                             setpoint_errors, thruster_layout)

STOP_RATIO = 0.02
RAMP_S = 3.0      # 0.5 s command timeout + 2 s ramp from full (dp-plant-node's drives) + margin
RESUME_S = 5.0
ALIGN_S = 0.5     # the hang starts when the guest's sleep after dpctl's engage ends
MAX_EXCURSION_M = 5.0
MAX_HEADING_DEG = 3.0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out_dir")
    ap.add_argument("--hang-at", type=float, required=True)
    ap.add_argument("--gap", type=float, required=True)
    ap.add_argument("--hold-s", type=float, default=180.0)
    a = ap.parse_args()
    run = engaged_run(a.out_dir)
    if run is None:
        return finish()
    truth, t_engage, _, offset, setpoint = run
    t = truth["time_s"]
    t0 = t_engage + a.hang_at
    t1 = t0 + a.gap
    pos, head = setpoint_errors(truth, setpoint)
    win = (t >= t_engage) & (t <= t_engage + a.hold_s)
    hang = (t >= t0) & (t <= t1 + RESUME_S)
    print("hang %.1f-%.1f s plant time; excursion max %.2f m, heading %.2f deg over the run; "
          "%.2f m, %.2f deg from the hang to %.0f s after it" % (
              t0, t1, float(pos[win].max()), float(head[win].max()), float(pos[hang].max()),
              float(head[hang].max()), RESUME_S))
    check(float(pos[win].max()) <= MAX_EXCURSION_M, "position within %.0f m" % MAX_EXCURSION_M)
    check(float(head[win].max()) <= MAX_HEADING_DEG, "heading within %.0f deg" % MAX_HEADING_DEG)

    rows = read_csv(os.path.join(a.out_dir, "plant", "thrusters.csv"))
    tt = np.array([float(r["time_s"]) for r in rows])
    total = np.zeros(len(rows))
    for tid, rated in thruster_layout():
        col = [c for c in rows[0] if c.endswith("_" + tid + "_thrust_N")][0]
        thrust = np.abs(np.array([float(r[col]) for r in rows]))
        total += thrust / rated
        quiet = (tt >= t0 + RAMP_S + ALIGN_S) & (tt <= t1)
        peak = float(thrust[quiet].max()) if quiet.any() else float("nan")
        print("%s: thrust max %.0f N from %.1f s to the hang's end (%.1f %% of rating)" % (
            tid, peak, t0 + RAMP_S + ALIGN_S, 100.0 * peak / rated))
        check(quiet.any() and peak <= STOP_RATIO * rated, "%s ramped to zero while dpfw hung" % tid)
    after = (tt > t1) & (tt <= t1 + RESUME_S + ALIGN_S)
    back = float(total[after].max()) if after.any() else 0.0
    print("thrust after the hang (sum of |thrust| / rating, max within %.0f s): %.3f" % (
        RESUME_S, back))
    check(back > STOP_RATIO, "dpfw commands thrust again within %.0f s of the hang" % RESUME_S)

    dpfw = read_csv(os.path.join(a.out_dir, "dpfw.csv"))
    dt = np.array([float(r["time_s"]) for r in dpfw]) - offset
    mode = np.array([int(r["mode"]) for r in dpfw])
    last = mode[dt >= dt[-1] - 60.0]
    check(len(last) > 0 and bool(np.all(last == 1)), "dpfw in DP for the last 60 s")
    c = dpfw_counters(a.out_dir)
    for name in ("estimator.catch_up_periods", "estimator.catch_up_capped", "loop.overruns",
                 "loop.slips"):
        print("%s %s" % (name, c.get(name, "(not reported)")))
    with open(os.path.join(a.out_dir, "dpfw.out")) as f:
        text = f.read()
    alerts = [(float(m.group(4)) - offset, m.group(1)) for m in
              (ALERT_LINE.search(ln.strip()) for ln in text.splitlines()) if m]
    print("alerts raised from the hang on: %s" % (
        ", ".join("%s at %.1f s" % (n, x) for x, n in alerts if x >= t0 - ALIGN_S) or "none"))
    raised = [x for x, n in alerts if n == "cycle_overruns" and t0 - ALIGN_S <= x <= t1 + 3.0]
    check(len(raised) == 1, "the stall raised cycle_overruns once, within 3 s of its end")
    return finish()


if __name__ == "__main__":
    sys.exit(main())

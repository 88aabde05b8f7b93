#!/usr/bin/python3
"""Checks of the HIL failure run (issue 13; run under Debian's /usr/bin/python3).

    check_faults.py OUT_DIR TIMELINE.toml [--hold-s 540]

dp-plant-node injected TIMELINE (sim_host/faults/README.md) on real vcan while dpfw held station.
Asserted (exit 1 on a failure), from the plant's truth (OUT_DIR/plant/truth.csv) and dpfw's log:
- every fault of the timeline started (dp-plant-node's "fault start" lines), and those with a
  duration cleared;
- position within 5 m of the setpoint dpfw holds and heading within 3 deg, from the engage to
  the end (issue 13's criteria; total motion, waves included);
- per fault, the alarm that detects it rises within its bound after the fault's start: the alarm
  and bound of its SIL twin, the timeline of the SIL failure-mode set whose fault is the same
  (unit, kind, values; start and duration aside), from sim_host/scenarios/faults/detections.toml,
  which tests/unit/sil/failure_mode_test.cpp reads too; a fault without a twin fails;
- per thruster fault, no uncommanded thrust: the unit's real thrust is below 2 % of its rating
  from 20 s after the detection until the next fault starts;
- one fault, one alert: from each fault's start until the next one's, dpfw's log raises exactly
  one alert (firmware/app/alert_manager.hpp), the expected alarm, naming the failed unit where
  its alarm has units (thruster N, position reference N, gyro N: N from 1 in the package's
  order), and no alert is raised again while unacknowledged.
  dpfw's log is on dpfw's clock: it is put on plant time by the engage (the first DP row of
  dpfw.csv against the plant's recording of the engage command). That puts dpfw's rows early
  by the engage's latency (up to a few control periods), so a rise counts from ALIGN_S before
  the fault's start and ALIGN_S is added to each bound.
"""
import argparse
import os
import re
import sys
import tomllib

import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from closed_loop_lib import (ALERT_LINE, alarm_names, check, engaged_run, finish,  # noqa: E402
                             plant_output, read_csv, setpoint_errors, thruster_layout,
                             timeline_faults)

ALARMS = alarm_names()  # firmware/app/alarms.hpp
FAULTS_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "sim_host",
                          "scenarios", "faults")
# Keys of a fault that say when, not what: a HIL fault and its SIL twin may differ in them.
WHEN_KEYS = ("start_s", "duration_s")


def expected_detections():
    """[(fault without WHEN_KEYS, alarm, bound s, timeline, consequence)] from the one table both
    failure-mode tests read (sim_host/scenarios/faults/detections.toml): each row's timeline's
    fault, its alarm and bound, and whether the consequence analysis' alert may follow (the
    layout without the unit no longer survives a switchboard's loss). A row without an alarm (a
    detection still missing) is left out."""
    with open(os.path.join(FAULTS_DIR, "detections.toml"), "rb") as f:
        table = tomllib.load(f)
    check(table.get("format") == "dp-fault-detections-1", "detections.toml has its format")
    out = []
    for row in table.get("detection", []):
        if not row.get("alarm"):
            continue
        with open(os.path.join(FAULTS_DIR, "timelines", row["timeline"] + ".toml"), "rb") as f:
            faults = tomllib.load(f).get("fault", [])
        if len(faults) != 1:
            check(False, "timelines/%s.toml has one fault" % row["timeline"])
            continue
        what = {k: v for k, v in faults[0].items() if k not in WHEN_KEYS}
        out.append((what, row["alarm"], float(row["max_delay_s"]), row["timeline"],
                    bool(row.get("consequence", False))))
    return out


def twin(fault, table):
    """The SIL row whose fault is this one (unit, kind, values), or None."""
    what = {k: v for k, v in fault.items() if k not in WHEN_KEYS}
    for row in table:
        if row[0] == what:
            return row
    return None


# A failed thruster is stopped (Enable 0): its real thrust below this share of its rating from
# STOP_AFTER_S after the detection until the next fault of the timeline or the end.
STOP_RATIO = 0.02
STOP_AFTER_S = 20.0
ALIGN_S = 0.3
MAX_EXCURSION_M = 5.0
MAX_HEADING_DEG = 3.0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out_dir")
    ap.add_argument("timeline")
    ap.add_argument("--hold-s", type=float, default=540.0)
    a = ap.parse_args()
    faults = timeline_faults(a.timeline)

    # Injected: dp-plant-node prints "fault start|clear LABEL at T s" at exit.
    plant_out = plant_output(a.out_dir)
    events = re.findall(r"^dp-plant-node: fault (start|clear) fault\[(\d+)\] \S+ \S+ at ([-\d.e+]+) s$",
                        plant_out, re.M)
    started = {int(i): float(t) for e, i, t in events if e == "start"}
    cleared = {int(i): float(t) for e, i, t in events if e == "clear"}
    for i, fa in enumerate(faults):
        check(i in started, "fault[%d] %s %s started" % (i, fa["unit"], fa["kind"]))
        if "duration_s" in fa:
            check(i in cleared, "fault[%d] cleared" % i)

    run = engaged_run(a.out_dir)
    if run is None:
        return finish()
    truth, t_engage, dpfw, offset, setpoint = run
    t = truth["time_s"]

    win = (t >= t_engage) & (t <= t_engage + a.hold_s)
    pos, head = (e[win] for e in setpoint_errors(truth, setpoint))
    print("excursion_max_m %.3f heading_max_deg %.3f (engage to +%.0f s)" % (
        float(pos.max()), float(head.max()), a.hold_s))
    check(float(pos.max()) <= MAX_EXCURSION_M, "position within %.0f m of the setpoint" % MAX_EXCURSION_M)
    check(float(head.max()) <= MAX_HEADING_DEG, "heading within %.0f deg" % MAX_HEADING_DEG)

    dt = np.array([float(r["time_s"]) for r in dpfw]) - offset  # on plant time
    alarms = np.array([int(r["alarms"]) for r in dpfw])
    table = expected_detections()
    for i, fa in enumerate(faults):
        unit = re.match(r"[a-z]+", fa["unit"]).group(0)
        exp = twin(fa, table)
        check(exp is not None, "fault[%d] %s %s has a SIL twin with a detection (detections.toml)"
              % (i, fa["unit"], fa["kind"]))
        if exp is None:
            continue
        _, name, bound, sil, consequence = exp
        print("fault[%d] %s %s: SIL twin %s" % (i, fa["unit"], fa["kind"], sil))
        bit = 1 << ALARMS.index(name)
        t0 = fa["start_s"]
        before = alarms[dt < t0 - ALIGN_S]
        pre = int(before[-1]) & bit if len(before) else 0
        rose = [x for x, v in zip(dt, alarms) if x >= t0 - ALIGN_S and (v & bit) and not pre]
        delay = max(0.0, rose[0] - t0) if rose else float("inf")
        print("fault[%d] %s %s at %.1f s: %s after %.2f s (bound %.1f + %.1f s)" % (
            i, fa["unit"], fa["kind"], t0, name, delay, bound, ALIGN_S))
        check(delay <= bound + ALIGN_S, "fault[%d] detected by %s in time" % (i, name))
        if unit == "thruster" and rose:
            check_stopped(a.out_dir, fa, t0 + delay, faults, t)
            check_named(a.out_dir, fa, name)
        later = [f["start_s"] for f in faults if f["start_s"] > t0]
        check_one_alert(a.out_dir, i, fa, name, t0, min(later) if later else float("inf"), offset,
                        consequence)
    return finish()




def check_one_alert(out_dir, i, fa, alarm, t0, t_next, offset, consequence=False):
    """Exactly one alert raised from t0 - ALIGN_S to t_next - ALIGN_S (plant time): `alarm`,
    naming the unit for the alarms of units. With `consequence` the consequence analysis' alert
    may rise too, once (not when an earlier fault's consequence alert still stands: the HIL
    sequence keeps its failed thrusters failed)."""
    with open(os.path.join(out_dir, "dpfw.out")) as f:
        raised = []
        for ln in f:
            m = ALERT_LINE.search(ln.strip())
            if m and t0 - ALIGN_S <= float(m.group(4)) - offset < t_next - ALIGN_S:
                raised.append((m.group(1), m.group(2), int(m.group(3)) if m.group(3) else None))
    shown = ", ".join("%s%s" % (n, " (%s %d)" % (k, u) if k else "") for n, k, u in raised)
    print("  fault[%d] alerts raised: %s" % (i, shown or "none"))
    if consequence:
        cons = [r for r in raised if r[0] == "consequence"]
        check(len(cons) <= 1, "fault[%d]: the consequence alert raised at most once" % i)
        raised = [r for r in raised if r[0] != "consequence"]
    distinct = sorted(set(raised))
    check(len(distinct) == 1 and distinct[0][0] == alarm,
          "fault[%d] gives one alert, %s" % (i, alarm))
    check(len(raised) == len(distinct), "fault[%d]: its alert raised once (no flicker)" % i)
    if distinct and distinct[0][1] is not None:
        want = unit_number(fa["unit"])
        if want is not None:
            check(distinct[0][2] == want, "fault[%d]'s alert names unit %d" % (i, want))


def unit_number(unit):
    """1-based number of a timeline unit as dpfw's log names it: thruster:ID by the layout's
    order; gnssN / gyroN by their N (the package's sensors in order)."""
    if unit.startswith("thruster:"):
        ids = [name for name, _ in thruster_layout()]
        return ids.index(unit.split(":", 1)[1]) + 1
    m = re.match(r"(gnss|gyro)(\d+)$", unit)
    return int(m.group(2)) if m else None


def check_named(out_dir, fa, alarm):
    """dpfw's event log names the failed thruster: 'alert raised ALARM (thruster N)', N from 1
    in the layout's order (firmware/config/vessels/paper_ship_76m/thrusters.json)."""
    tid = fa["unit"].split(":", 1)[1]
    ids = [name for name, _ in thruster_layout()]
    want = "dpfw: alert raised %s (thruster %d)" % (alarm, ids.index(tid) + 1)
    with open(os.path.join(out_dir, "dpfw.out")) as f:
        lines = [ln.strip() for ln in f if ln.startswith(want)]
    print("  event log: %s" % (lines[0] if lines else "none"))
    check(bool(lines), "dpfw's event log names %s" % tid)


def check_stopped(out_dir, fa, t_detect, faults, t_plant):
    """No uncommanded thrust: the failed unit's real thrust (plant/thrusters.csv) is below
    STOP_RATIO of its rating (firmware/config/vessels/paper_ship_76m/thrusters.json) from STOP_AFTER_S
    after the detection until the next fault starts (or the end)."""
    tid = fa["unit"].split(":", 1)[1]
    rated = dict(thruster_layout())[tid]
    rows = read_csv(os.path.join(out_dir, "plant", "thrusters.csv"))
    col = [c for c in rows[0] if c.endswith("_" + tid + "_thrust_N")][0]
    later = [f["start_s"] for f in faults if f["start_s"] > fa["start_s"]]
    t_end = min(later) if later else float("inf")
    t_from = t_detect + STOP_AFTER_S
    thrust = [abs(float(r[col])) for r in rows if t_from <= float(r["time_s"]) < t_end]
    peak = max(thrust) if thrust else float("nan")
    print("  %s stopped: thrust max %.0f N from %.1f s (%.1f %% of rating)" % (
        tid, peak, t_from, 100.0 * peak / rated))
    check(bool(thrust) and peak <= STOP_RATIO * rated, "%s stopped after its detection" % tid)


if __name__ == "__main__":
    sys.exit(main())

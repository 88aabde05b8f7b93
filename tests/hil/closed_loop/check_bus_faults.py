#!/usr/bin/python3
"""Checks of the HIL bus-fault run (issue 13; run under Debian's /usr/bin/python3).

    check_bus_faults.py OUT_DIR TIMELINE.toml [--hold-s 600]

dp-plant-node applied TIMELINE's bus faults to the VM's vcan interfaces (tc netem, ip link,
cangen: sim_host/can_node/bus_fault_injector.hpp) while dpfw held station. Asserted (exit 1 on a
failure), from the plant's truth (OUT_DIR/plant/truth.csv), its bus recording and dpfw's log:
- every fault of the timeline started and cleared, each with the command that applied it
  (dp-plant-node's "bus fault start|clear" lines);
- position within 5 m of the setpoint dpfw holds and heading within 3 deg, from the engage to
  the end (issue 13's criteria; total motion, waves included);
- DP kept: every dpfw row from the engage to the end is in DP or DP degraded (never STANDBY),
  and the last one is in DP;
- an interface that goes down raises its bus alarm (sensor_bus_down, control_bus_down) within
  1 s, and the alarm clears within 5 s of the interface coming up;
- dpfw's CAN controller going error passive and bus-off (error frames written for it: bus_off)
  raises that bus's down alarm within 1 s of the bus-off, cleared within 5 s of the restart, and
  no error-passive alert on the way; an error passive that stays raises *_bus_error_passive
  within 1.5 s (its on-delay, alarm_delay_bus_error_passive_s); dpfw counted every error frame,
  each bus-off and each restart (its {sensor,control}_bus.error_frames, bus_off_events,
  restarts);
- dpfw's loop kept its timing through all of it (loop.overruns 0), the babbler's flood included;
- the babbler raises bus_babbler (control bus) once, within 2.5 s, and dpfw logs its identifier
  (its bus monitor reads every frame on a socket of its own).
- one fault, one alert (issue 13), from dpfw's alert log, from the fault's start to 5 s after
  it cleared: at most one alert, and only the fault's own (EXPECTED_ALERTS): a loss raises its
  bus's frame-loss alarm (sensor_bus_frame_loss, control_bus_frame_loss: firmware/app/
  frame_loss_check.hpp) within LOSS_RAISE_S, and the timeouts of the sensors and thrusters that
  lost a few frames in a row are part of it; a delay with jitter (reordering) raises nothing (a
  late frame fills its gap); a 1 % corruption may raise its bus's frame-loss alarm (a corrupted
  frame fails its check and is a lost one) or nothing; on the sensor bus a corrupted value is a
  spike of its sensor, which that sensor's check may report (SENSOR_SPIKE_ALERTS, each at most
  once, a spike check's once per value it rejected); on the control bus a corrupted authenticated frame fails its MAC (frame_auth_rejected).
  A delay ends without dropping what netem holds (sim_host/can_node/bus_fault_injector.hpp).
Printed per fault: the alarms that rose while it lasted (and up to 5 s after) with their rising
edges, the changes to DP degraded, the largest excursion meanwhile; for the babbler, how many of
its frames the bus carried and how many reached dpfw's decoder (its kernel acceptance filters
pass only the identifiers it reads).
"""
import argparse
import os
import re
import sys

import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from closed_loop_lib import (ALERT_LINE, alarm_names, check, dpfw_counters,  # noqa: E402
                             engaged_run, finish, plant_output, read_csv, setpoint_errors, timeline_faults)

ALARMS = alarm_names()  # firmware/app/alarms.hpp
ALIGN_S = 0.3  # dpfw's rows are on plant time within the engage's latency (check_faults.py)
MAX_EXCURSION_M = 5.0
MAX_HEADING_DEG = 3.0
DOWN_RAISE_S = 1.0
DOWN_CLEAR_S = 5.0
BABBLER_RAISE_S = 2.5  # the monitor's 1 s window, the next one complete, and the cycle
BUS_ALARM = {"sensor_bus": "sensor_bus_down", "control_bus": "control_bus_down"}
LOSS_ALARM = {"sensor_bus": "sensor_bus_frame_loss", "control_bus": "control_bus_frame_loss"}
PASSIVE_ALARM = {"sensor_bus": "sensor_bus_error_passive",
                 "control_bus": "control_bus_error_passive"}
PASSIVE_RAISE_S = 1.5  # the on-delay (1 s) and the cycle
# A loss of 10 % or more: the frame-loss check's 3 % of its 5-6 s window (firmware/config/
# dpfw_defaults.json frame_loss_*) passes within about 1.6 s on average; its lost SIDs count 8
# frames late. The losses are netem's random draws: about 12 lost E2E frames are needed (3 % of
# the window's control frames), which at 10 % take 1.7 s on average, longer than 3.3 s with
# p = 0.4 % (Poisson: 23 expected, fewer than 12; seen once, the CI run of 073e782 on
# 2026-12-24, +3.33 s at 4.0 %; before, +2.00 s and +2.10 s; SIL 1.4 s) and longer than 6 s
# with p < 1e-7.
LOSS_RAISE_S = 6.0


# The plausibility checks of the sensors on the sensor bus, which a spike trips (the SIL
# timelines mru1_spike, wind_spike, gyro1_step, gnss1_jump).
SENSOR_SPIKE_ALERTS = {"attitude_sensor_fault", "wind_sensor_fault", "heading_ref_rejected",
                       "position_ref_rejected"}
# The spike checks' counts of the values they rejected (dpfw's report at exit).
SPIKE_COUNTERS = {"attitude_sensor_fault": "attitude_check.spikes_rejected",
                  "wind_sensor_fault": "wind_check.spikes_rejected"}


def expected_alerts(fault):
    """(alerts allowed, alert required or None) for one bus fault: one fault, one alert."""
    unit, kind = fault["unit"], fault["kind"]
    if kind == "frame_loss":
        return {LOSS_ALARM[unit]}, LOSS_ALARM[unit]
    if kind == "frame_corrupt":
        # vcan has no CAN CRC: a corrupted frame arrives. One that fails its E2E check is a lost
        # frame (the frame-loss alarm if enough of them); a corrupted authenticated frame
        # (OperatorCommand or its authenticator) fails its MAC, which dpfw cannot tell from a
        # forgery and must not hide: frame_auth_rejected. On a real bus the CRC drops both.
        if unit == "control_bus":
            return {LOSS_ALARM[unit], "frame_auth_rejected"}, None
        # A corrupted sensor value that a CRC would have dropped arrives as a spike of its
        # sensor, which the sensor's own check reports (seen in CI on 2026-12-24: an MRU frame,
        # attitude_sensor_fault at +6.3 s): one alert per sensor hit (SENSOR_SPIKE_ALERTS).
        return {LOSS_ALARM[unit]} | SENSOR_SPIKE_ALERTS, None
    if kind == "interface_down":
        return {BUS_ALARM[unit]}, BUS_ALARM[unit]
    if kind == "babbler":
        return {"bus_babbler"}, "bus_babbler"
    if kind == "bus_off":
        alarm = (PASSIVE_ALARM if stays_passive(fault) else BUS_ALARM)[unit]
        return {alarm}, alarm
    return set(), None  # frame_delay


def stays_passive(fault):
    """A bus_off whose error passive lasts its whole duration: no bus-off."""
    return fault["kind"] == "bus_off" and fault["passive_s"] >= fault["duration_s"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out_dir")
    ap.add_argument("timeline")
    ap.add_argument("--hold-s", type=float, default=600.0)
    ap.add_argument("--control-if", default="vcan1")
    a = ap.parse_args()
    faults = timeline_faults(a.timeline)

    plant_out = plant_output(a.out_dir)
    events = re.findall(r"^dp-plant-node: bus fault (start|clear) fault\[(\d+)\] (\S+) (\S+) at "
                        r"([-\d.e+]+) s: (.*)$", plant_out, re.M)
    started = {}  # the first start line of each (a bus_off has a second: its bus-off frame)
    for e, i, _, _, t, cmd in events:
        if e == "start" and int(i) not in started:
            started[int(i)] = (float(t), cmd)
    cleared = {int(i): (float(t), cmd) for e, i, _, _, t, cmd in events if e == "clear"}
    for i, fa in enumerate(faults):
        ok = i in started and i in cleared
        check(ok, "fault[%d] %s %s started and cleared" % (i, fa["unit"], fa["kind"]))
        if ok:
            print("fault[%d] %s %s: %.2f s \"%s\", %.2f s \"%s\"" % (
                i, fa["unit"], fa["kind"], started[i][0], started[i][1], cleared[i][0],
                cleared[i][1]))

    run = engaged_run(a.out_dir)
    if run is None:
        return finish()
    truth, t_engage, _, offset, setpoint = run
    t = truth["time_s"]
    win = (t >= t_engage) & (t <= t_engage + a.hold_s)
    pos, head = setpoint_errors(truth, setpoint)
    print("excursion_max_m %.3f heading_max_deg %.3f (engage to +%.0f s)" % (
        float(pos[win].max()), float(head[win].max()), a.hold_s))
    check(float(pos[win].max()) <= MAX_EXCURSION_M,
          "position within %.0f m of the setpoint" % MAX_EXCURSION_M)
    check(float(head[win].max()) <= MAX_HEADING_DEG, "heading within %.0f deg" % MAX_HEADING_DEG)

    # dpfw.csv has every row (STANDBY too); engaged_run's rows are the DP ones.
    with open(os.path.join(a.out_dir, "dpfw.out")) as f:
        alert_log = [(float(m.group(4)) - offset, m.group(1) + (" (%s %s)" % (m.group(2), m.group(3))
                                                                 if m.group(2) else ""))
                     for m in (ALERT_LINE.search(ln.strip()) for ln in f) if m]
    rows = read_csv(os.path.join(a.out_dir, "dpfw.csv"))
    dt = np.array([float(r["time_s"]) for r in rows]) - offset  # on plant time
    mode = np.array([int(r["mode"]) for r in rows])
    alarms = np.array([int(r["alarms"]) for r in rows])
    after = dt >= t_engage + 1.0
    left = dt[after & (mode != 1) & (mode != 2)]
    check(len(left) == 0, "DP or DP degraded from the engage to the end, never STANDBY" +
          ("" if len(left) == 0 else " (STANDBY at %.1f s plant time)" % left[0]))
    check(len(mode) > 0 and mode[-1] == 1, "in DP at the end")
    counters = dpfw_counters(a.out_dir)  # dpfw's report at exit

    for i, fa in enumerate(faults):
        if i not in started or i not in cleared:
            continue
        t0, t1 = started[i][0], cleared[i][0]
        inside = (dt >= t0 - ALIGN_S) & (dt <= t1 + 5.0)
        before = alarms[dt < t0 - ALIGN_S]
        pre = int(before[-1]) if len(before) else 0
        edges = {}
        prev = pre
        for v in alarms[inside]:
            for k, n in enumerate(ALARMS):
                if (int(v) >> k) & 1 and not (prev >> k) & 1:
                    edges[n] = edges.get(n, 0) + 1
            prev = int(v)
        m = mode[inside]
        degraded = int(np.sum((m[1:] == 2) & (m[:-1] != 2))) + int(len(m) > 0 and m[0] == 2)
        w = (t >= t0) & (t <= t1 + 5.0)
        print("fault[%d] %s %s %.0f-%.0f s: alarms raised %s; to DP degraded %d times; excursion "
              "max %.2f m, heading %.2f deg" % (
                  i, fa["unit"], fa["kind"], t0, t1,
                  ",".join("%s x%d" % kv for kv in edges.items()) or "none", degraded,
                  float(pos[w].max()), float(head[w].max())))
        raised = [(x, n) for x, n in alert_log if t0 - ALIGN_S <= x <= t1 + 5.0]
        alerts = [n for _, n in raised]
        allowed, required = expected_alerts(fa)
        names = [n.split(" (")[0] for n in alerts]
        print("fault[%d] %s %s: %d alert(s): %s" % (
            i, fa["unit"], fa["kind"], len(alerts),
            ", ".join("%s at +%.2f s" % (n, x - t0) for x, n in raised) or "none"))
        if fa["unit"] == "sensor_bus" and fa["kind"] == "frame_corrupt":
            # Each corrupted value a spike check rejected may raise its alert once more after
            # the alert's 10 s off-delay (seen 2026-12-25: two MRU frames 12 s apart,
            # attitude_sensor_fault twice, attitude_check.spikes_rejected 2); every other alert
            # at most once.
            per_spike = {n: counters.get(k, 0) for n, k in SPIKE_COUNTERS.items()}
            check(set(names) <= allowed and
                  all(names.count(n) <= per_spike.get(n, 1) for n in set(names)),
                  "fault[%d] %s %s: of these (%s), each at most once, a spike check's once per "
                  "value it rejected (%s)" % (
                      i, fa["unit"], fa["kind"], ", ".join(sorted(allowed)),
                      ", ".join("%s %d" % kv for kv in sorted(per_spike.items()))))
        else:
            check(len(alerts) <= 1 and set(names) <= allowed,
                  "fault[%d] %s %s: one fault, at most one alert, its own (%s)" % (
                      i, fa["unit"], fa["kind"], ", ".join(sorted(allowed)) or "none"))
        if required is not None and fa["kind"] == "frame_loss":
            late = [x - t0 for x, n in raised if n.split(" (")[0] == required]
            check(len(late) == 1 and late[0] <= LOSS_RAISE_S,
                  "fault[%d] %s %s: %s raised within %.0f s" % (
                      i, fa["unit"], fa["kind"], required, LOSS_RAISE_S))
        if fa["kind"] in ("interface_down", "bus_off"):
            # From the link down, or from the bus-off (after its error passive), to the alarm;
            # from the link up, or the controller's restart, to its clearing.
            passive = stays_passive(fa)
            name = (PASSIVE_ALARM if passive else BUS_ALARM)[fa["unit"]]
            t_fault = t0 + (fa["passive_s"] if fa["kind"] == "bus_off" and not passive else 0.0)
            bound = PASSIVE_RAISE_S if passive else DOWN_RAISE_S
            bit = 1 << ALARMS.index(name)
            up = [x for x, v in zip(dt, alarms) if x >= t0 - ALIGN_S and (v & bit)]
            delay = up[0] - t_fault if up else float("inf")
            down = [x for x, v in zip(dt, alarms) if x >= t1 and not (v & bit)]
            gone = down[0] - t1 if down else float("inf")
            print("fault[%d]: %s raised after %.2f s, cleared %.2f s after the %s"
                  % (i, name, delay, gone,
                     "link came up" if fa["kind"] == "interface_down" else "restart"))
            check(delay <= bound + ALIGN_S,
                  "fault[%d] %s %s: %s within %.1f s" % (i, fa["unit"], fa["kind"], name, bound))
            check(gone <= DOWN_CLEAR_S + ALIGN_S,
                  "fault[%d] %s %s over: %s cleared within %.0f s" % (
                      i, fa["unit"], fa["kind"], name, DOWN_CLEAR_S))

    babblers = [fa for fa in faults if fa["kind"] == "babbler" and fa["unit"] == "control_bus"]
    if babblers:
        ids = {int(fa["id"], 16) for fa in babblers}
        n = 0
        with open(os.path.join(a.out_dir, "plant", "bus.log")) as f:
            for line in f:
                parts = line.split(" ")
                if len(parts) == 3 and parts[1] == a.control_if:
                    if int(parts[2].split("#")[0], 16) in ids:
                        n += 1
        print("babbler_frames_on_the_bus %d (the plant's recording)" % n)
        check(n > 0, "the babbler flooded the control bus")
        # dpfw's bus monitor sees every frame (its own socket, no filters): bus_babbler naming
        # the control bus within BABBLER_RAISE_S of the flood's start, and the identifier logged.
        with open(os.path.join(a.out_dir, "dpfw.out")) as f:
            text = f.read()
        raised = [float(x) - offset for x in re.findall(
            r"dpfw: alert raised bus_babbler \(control bus\) at ([-\d.]+) s", text)]
        for fa in babblers:
            i = faults.index(fa)
            if i not in started:
                continue
            t0 = started[i][0]
            late = [x - t0 for x in raised if t0 - ALIGN_S <= x <= t0 + 10.0]
            print("fault[%d] babbler: bus_babbler (control bus) raised %s" % (
                i, ", ".join("%.2f s after the start" % d for d in late) or "never"))
            check(len(late) == 1 and late[0] <= BABBLER_RAISE_S + ALIGN_S,
                  "fault[%d] babbler: bus_babbler (control bus) once, within %.0f s" % (
                      i, BABBLER_RAISE_S))
        ident = re.findall(r"control bus: identifier (0x[0-9A-F]+) sends (\d+) frames/s", text)
        print("dpfw logged: %s" % (", ".join("%s at %s frames/s" % m for m in ident) or "nothing"))
        check(any(int(m[0], 16) in ids for m in ident), "dpfw logged the babbling identifier")
    with open(os.path.join(a.out_dir, "dpfw.out")) as f:
        for line in f:
            if "frames lost over" in line or "frame loss over" in line:
                print(line.rstrip())
    c = counters
    print("dpfw: decoder.sid_received %d, decoder.sid_lost %d, decoder.sid_reordered %d, "
          "decoder.sid_resyncs %d" % tuple(c.get(k, -1) for k in (
              "decoder.sid_received", "decoder.sid_lost", "decoder.sid_reordered",
              "decoder.sid_resyncs")))
    print("dpfw: decoder.unknown_id %d, decoder.e2e_rejected %d, decoder.wrong_length %d, "
          "control_bus.rx_kernel_drops %d, control_bus.tx_expired %d, loop.cycles %d, "
          "loop.overruns %d" % tuple(c.get(k, -1) for k in (
              "decoder.unknown_id", "decoder.e2e_rejected", "decoder.wrong_length",
              "control_bus.rx_kernel_drops", "control_bus.tx_expired", "loop.cycles",
              "loop.overruns")))
    # Every error frame written for dpfw's controller reached it and was read for what it says.
    # netem's corruption flips one bit of the kernel's struct can_frame, CAN_ERR_FLAG among them
    # (1 in 128 corrupted frames): on vcan, with no CRC, a corrupted data frame can arrive as an
    # error frame (seen 2026-12-25: two more restarts on the control bus, a feedback frame's
    # identifier read as error classes). On a bus with such a fault, at least what was written.
    for bus in ("sensor_bus", "control_bus"):
        corrupted = any(fa["kind"] == "frame_corrupt" and fa["unit"] == bus for fa in faults)
        mine = [fa for fa in faults if fa["kind"] == "bus_off" and fa["unit"] == bus]
        offs = sum(1 for fa in mine if not stays_passive(fa))
        frames = len(mine) + offs + len(mine)  # passive, bus-off, restarted
        got = tuple(c.get("%s.%s" % (bus, k), -1) for k in ("error_frames", "bus_off_events",
                                                             "restarts"))
        print("dpfw: %s.error_frames %d, bus_off_events %d, restarts %d (written %d, %d, %d)" % (
            (bus,) + got + (frames, offs, len(mine))))
        want = (frames, offs, len(mine))
        check(all(g >= w for g, w in zip(got, want)) if corrupted else got == want,
              "dpfw counted the %s's error frames, bus-offs and restarts%s" % (
                  bus, " (at least those written: netem corrupted frames on it)" if corrupted
                  else ""))
    check(c.get("loop.cycles", 0) > 1000 and c.get("loop.overruns", -1) == 0,
          "dpfw's loop kept its timing (no overrun)")
    return finish()


if __name__ == "__main__":
    sys.exit(main())

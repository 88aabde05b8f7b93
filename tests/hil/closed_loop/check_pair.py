#!/usr/bin/python3
"""Checks of the HIL redundant-pair run (issue 13; run under Debian's /usr/bin/python3).

    check_pair.py OUT_DIR --hold-s S

Two dpfw on the VM's real vcan (closed_loop_guest.sh --pair): A (dpfw.*) and B (dpfw_b.*), each
with its site file (redundancy_instance). 60 s after the engage the active A was killed
(SIGKILL) and 30 s later started again (dpfw_a2.*); 30 s later B, active by then, was stopped
(SIGSTOP) for 3 s and continued; 30 s later A, active again, lost its own sensor interface
(vcan2, bridged to the sensor bus by can-gw) for 20 s, while it still talked on the control bus;
10 s later B, active again, went deaf on the control bus for 20 s (its own control interface
vcan3 lost the route from vcan1; its frames still went out), and 10 s after that, for 20 s, B
did not receive A's state (DpRedundancyA and its authenticator filtered out, on the control bus
route and on A's sensor interface's) while A's commands still reached it: the partitions that
made both command before 2026-12-24; 10 s later, for 20 s, A's state was filtered out on the
control bus route alone (the sensor bus, the pair's second path, still carried it); 10 s later,
for 20 s, the control bus was cut in two (vcan1: A, the panel and four drives; vcan3 and vcan4:
B and the stern tunnels and the starboard main, dp-plant-node --control-far-if vcan4); 10 s
later A was hung for 1 s (SIGSTOP: B took over, A came back as the standby), and 14 s after
that the same cut, for 20 s, left the active B with the far drives and the standby A with the
panel.
Asserted (exit 1 on a failure) from the plant's recording of
the control bus (plant/bus.log), the drives' command log (plant/commands.csv), the plant's truth
and the dpfw logs:
- never both active: no DpRedundancyA state with Role 2 within a period of a DpRedundancyB state
  with Role 2, and no ThrusterCommand0 from two senders (its alive counter never repeats or
  steps back between two frames of one period);
- two takeovers, each within 1 s: the longest silences of ThrusterCommand0 after the kill of A
  and after the stop of B are at most 1 s; a third, a handover: after A's sensor interface went
  down, B is active (its first Role 2 state) within 1 s of A's first state reporting a health
  below full (Health, bits 14-15), with a silence of the commands of at most 1 s;
- B deaf: A is active (its first Role 2 state) within 1 s of B's first state reporting a
  health below full (B yields in that cycle), with a silence of the commands of at most 1 s;
  B is never active again;
  B, not receiving A's state, reports itself degraded (Health 1) and claims nothing; receiving
  it on the sensor bus alone, B stays in full health (Health 2), with no alert;
- the cuts: the drives cut off from the active one accept no command, its own side's
  throughout; A (restarted) and B raise control_bus_split at each; the panel's bus sees it once
  (the second cut's is B's, on its side); the standby claims nothing; the takeover from the hung
  A within 1 s and bumpless;
- the second path: B and the restarted A took their peer's states from the sensor bus
  (redundancy.peer_frames_via_sensor, peer_via_sensor_authentic > 0), none failed its MAC or
  was replayed;
- bumpless: every drive's accepted demand changes by at most 2 % of its rating across each
  of the four silences (the last accepted command before it against the first after it), and the drives'
  E2E stays in sequence (the first command after the silence is accepted);
- one fault, one alert: the DpAlertEvent frames on the bus raise controller_takeover twice (one
  per fault), then A's diagnosis sensor_bus_down (sent in the cycles before it yielded) and
  controller_takeover, A's controller_takeover naming B (B's control_bus_down stays in its
  log: it yielded in the cycle it found its bus silent), then A's standby_controller_degraded
  (B cannot follow its setpoint),
  and nothing else after the engage; each controller_takeover names the instance that failed
  (Unit 0 A, 1 B);
- roles in the logs: B "role active" after A's kill, A (restarted) "role standby" and later
  "role active", B "role standby" after its stop, then B active and A standby, then (B deaf)
  A active and B standby to the end; A
  (restarted) logs "health degraded" and later "health full";
- the pair's frames authenticated: every instance verified the DpDatum its active peer sent
  (DpDatumAuth; at least one each), none failed its MAC, was replayed or came without its
  authenticator but after a stop (stale ones then are the backlog), and no instance raised
  frame_auth_rejected (the run has no attacker) or a bus frame-loss alarm (no bus loses frames:
  what B's stop lost is its own);
- the ship held: within 5 m and 3 deg of the setpoint from the engage to the end.
"""
import argparse
import math
import os
import re
import sys

import numpy as np

FAR_DRIVES = (2, 3, 6)  # on vcan4 (closed_loop_guest.sh --pair): the far side of the cut

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from closed_loop_lib import alarm_names, check, engaged_run, finish, read_csv, setpoint_errors

ALARMS = alarm_names()
PERIOD_S = 0.1
MAX_TAKEOVER_S = 1.0
MAX_STEP_RATIO = 0.02
MAX_EXCURSION_M = 5.0
MAX_HEADING_DEG = 3.0
ID_THRUSTER_COMMAND0 = 0x110
ID_ALERT_EVENT = 0x184
ID_REDUNDANCY = {0x18A: "A", 0x18B: "B"}


def control_frames(out_dir, truth):
    """(plant time, id, payload bytes) of every control-bus frame the plant recorded."""
    clocks, ids, datas = [], [], []
    with open(os.path.join(out_dir, "plant", "bus.log")) as f:
        for line in f:
            parts = line.split()
            if len(parts) != 3 or parts[1] != "vcan1":
                continue
            can_id, data = parts[2].split("#")
            if len(can_id) != 3:
                continue
            clocks.append(float(parts[0].strip("()")))
            ids.append(int(can_id, 16))
            datas.append(bytes.fromhex(data))
    times = np.interp(clocks, truth["clock_s"], truth["time_s"]) if clocks else []
    return list(zip([float(t) for t in times], ids, datas))


def silences(times, t_from, n):
    """The n longest gaps between consecutive times after t_from: [(start, length)], by start."""
    times = np.array([t for t in times if t >= t_from])
    if len(times) < 2:
        return []
    gaps = np.diff(times)
    idx = sorted(np.argsort(gaps)[-n:])
    return [(float(times[i]), float(gaps[i])) for i in idx]


def log_text(out_dir, name):
    path = os.path.join(out_dir, name + ".out")
    if not os.path.exists(path):
        check(False, "%s.out exists" % name)
        return ""
    with open(path) as f:
        return f.read()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out_dir")
    ap.add_argument("--hold-s", type=float, required=True)
    a = ap.parse_args()
    run = engaged_run(a.out_dir)
    if run is None:
        return finish()
    truth, t_engage, _, _, sp = run
    frames = control_frames(a.out_dir, truth)
    after = [f for f in frames if f[0] >= t_engage]

    # Never both active: the two instances' states, Role = bits 12-13.
    roles = {"A": [], "B": []}
    for t, i, d in after:
        if i in ID_REDUNDANCY:
            roles[ID_REDUNDANCY[i]].append((t, (d[1] >> 4) & 3))
    check(len(roles["A"]) > 0 and len(roles["B"]) > 0, "both instances' states on the bus")
    b_active = np.array([t for t, r in roles["B"] if r == 2])
    both = 0
    for t, r in roles["A"]:
        if r == 2 and len(b_active) and float(np.min(np.abs(b_active - t))) < PERIOD_S:
            both += 1
    print("states on the bus: A %d (%d active), B %d (%d active); A active within a period of "
          "B active: %d" % (len(roles["A"]), sum(1 for _, r in roles["A"] if r == 2),
                            len(roles["B"]), len(b_active), both))
    check(both == 0, "never both active")
    cmd = [(t, d[1] & 0xF) for t, i, d in after if i == ID_THRUSTER_COMMAND0]
    doubled = sum(1 for (t0, c0), (t1, c1) in zip(cmd, cmd[1:])
                  if t1 - t0 < 0.5 * PERIOD_S and ((c1 - c0) & 0xF) in (0, 15))
    print("ThrusterCommand0 frames %d, pairs closer than half a period with a repeated or "
          "reversed counter (two senders) %d" % (len(cmd), doubled))
    check(len(cmd) > 0 and doubled == 0, "one sender of the drives' commands at a time")

    # Two takeovers within 1 s: the two longest silences of ThrusterCommand0 (before the
    # handover, whose silence is shorter: break before make). The handover's fault: A's first
    # state reporting a health below full while active, after B's stop (the guest's sleeps
    # place it at 153 s after the engage, give or take the wall-clock drift of the emulation).
    health = {"A": [], "B": []}
    for t, i, d in after:
        if i in ID_REDUNDANCY:
            health[ID_REDUNDANCY[i]].append((t, (d[1] >> 4) & 3, (d[1] >> 6) & 3))
    a_degraded = [t for t, r, h in health["A"] if r == 2 and h < 2 and t >= t_engage + 130.0]
    check(len(a_degraded) > 0, "A, active, reports its health below full (sensor interface down)")
    t_handover_fault = a_degraded[0] if a_degraded else t_engage + 153.0
    print("A reports its health below full at %.1f s (plant time; %.1f s after the engage)" %
          (t_handover_fault, t_handover_fault - t_engage))
    gaps = silences([t for t, _ in cmd if t < t_handover_fault], t_engage + 30.0, 2)
    for start, length in gaps:
        print("commands silent %.2f s from %.1f s (plant time)" % (length, start))
        check(length <= MAX_TAKEOVER_S, "takeover within %.0f s (%.2f s)" % (MAX_TAKEOVER_S, length))
    check(len(gaps) == 2, "two silences of the commands (two takeovers)")
    def switch(label, t_fault, to, lead_s):
        """`to`'s first active state at or after t_fault (the fault as the bus shows it) within
        1 s, and the longest silence of the commands around it (from t_fault - lead_s) within
        1 s. Returns that silence (for the bumpless check) and when `to` became active."""
        after = [t for t, r in roles[to] if r == 2 and t >= t_fault]
        check(len(after) > 0, "%s: %s active after it" % (label, to))
        if not after:
            return [], None
        took = after[0] - t_fault
        near = silences([t for t, _ in cmd if t_fault - lead_s <= t <= after[0] + 1.0],
                        t_fault - lead_s, 1)
        print("%s: %s active %.2f s after it (%.1f s after the engage); commands silent %.2f s "
              "from %.1f s" % (label, to, took, t_fault - t_engage,
                               near[0][1] if near else float("nan"),
                               near[0][0] if near else float("nan")))
        check(took <= MAX_TAKEOVER_S, "%s: %s active within %.0f s (%.2f s)" %
              (label, to, MAX_TAKEOVER_S, took))
        check(bool(near) and near[0][1] <= MAX_TAKEOVER_S, "%s: commands silent at most 1 s" % label)
        return near, after[0]

    # The handover: B's first active state after A reported its health below full.
    near, _ = switch("handover (A's first state below full health)", t_handover_fault, "B", 0.0)
    gaps += near
    # B deaf on the control bus (183 s after the engage): its state still reaches the bus and
    # reports it unable; A takes over from it.
    b_unable = [t for t, r, h in health["B"] if h < 2 and t >= t_engage + 176.0]
    check(len(b_unable) > 0, "B reports its health below full (deaf control bus)")
    if b_unable:
        near, a_active = switch("B deaf (its first state below full health)", b_unable[0], "A",
                                0.5)
        gaps += near
        if a_active is not None:
            b_again = [t for t, r in roles["B"] if r == 2 and a_active < t < t_engage + 300.0]
            check(not b_again, "B not active again before A's hang (deaf, then "
                  "without A's state, then the first cut)")
    # A hung for 1 s (303 s after the engage): B takes over within 1 s of A's last state,
    # bumpless; A comes back as the standby.
    a_last = [t for t, r in roles["A"] if t_engage + 298.0 <= t <= t_engage + 306.0]
    gaps_a = np.diff(a_last) if len(a_last) > 1 else np.array([0.0])
    a_stop = a_last[int(np.argmax(gaps_a))] if len(a_last) > 1 else t_engage + 303.0
    near, _ = switch("A hung (its last state)", a_stop, "B", 0.5)
    gaps += near
    # B without A's state on both buses (213 s after the engage): degraded, standby.
    b_degraded = [t for t, r, h in health["B"] if r == 1 and h == 1 and
                  t_engage + 205.0 <= t < t_engage + 238.0]
    print("B standby states with health degraded from 205 s to 238 s: %d" % len(b_degraded))
    check(len(b_degraded) >= 50, "B, without A's state, reports itself degraded (>= 5 s)")
    # A's state lost on the control bus route alone (243 s to 263 s): the sensor bus brings it,
    # so B stays a standby in full health (before the second path: degraded, and an alert).
    b_second = [h for t, r, h in health["B"] if t_engage + 244.0 <= t < t_engage + 263.0]
    print("B states from 244 s to 263 s (A's state on the sensor bus alone): %d, health %s" %
          (len(b_second), sorted(set(b_second))))
    check(len(b_second) >= 150 and set(b_second) == {2},
          "B, hearing A's state on the sensor bus alone, stays in full health")

    # Bumpless: the drives' accepted demands across each silence.
    rows = read_csv(os.path.join(a.out_dir, "plant", "commands.csv"))
    clock_to_t = lambda c: float(np.interp(c, truth["clock_s"], truth["time_s"]))
    by_unit = {}
    for r in rows:
        if r["accepted"] == "1":
            by_unit.setdefault(int(r["thruster"]), []).append(
                (clock_to_t(float(r["clock_s"])),
                 float(r["demand_ratio"]) if r["enable"] == "1" else 0.0))
    for start, length in gaps:
        worst, first_after = 0.0, []
        for k, seq in sorted(by_unit.items()):
            before = [v for t, v in seq if t <= start + 1e-6]
            later = [(t, v) for t, v in seq if t > start + 1e-6]
            if before and later:
                worst = max(worst, abs(later[0][1] - before[-1]))
                first_after.append(later[0][0] - start)
        wait = max(first_after) if first_after else float("nan")
        print("across the silence at %.1f s: largest drive demand step %.2f %% of rating, the "
              "last drive's first accepted command %.2f s after the last one before" %
              (start, 100.0 * worst, wait))
        # The drives' rate limit per period is 2 % of rating too, and the new active one's first
        # command starts from the drives' last: a step of exactly 2 % (on the frame's 1e-4 grid)
        # is the limit, not a bump; 1e-9 absorbs the float subtraction of two grid values.
        check(worst <= MAX_STEP_RATIO + 1e-9,
              "bumpless: drive step <= %.0f %%" % (100 * MAX_STEP_RATIO))
        check(wait <= MAX_TAKEOVER_S + 0.3, "the drives accept the new active one's commands")

    # The control bus cut in two (273 s to 293 s after the engage): A keeps its four drives,
    # the far three (stern tunnels 1, 2 = 2, 3; main starboard = 6) get no command, and B, the
    # standby on their side, commands none (the roles below). The second cut (318 s to 338 s,
    # B active): B keeps the far three, A's side gets no command, and A claims nothing.
    for name, first, commanding in (("the cut", 273.0, "A"), ("the second cut", 318.0, "B")):
        cut0, cut1 = t_engage + first + 1.5, t_engage + first + 19.5  # the guest runs ~0.8 s late
        in_cut = {k: sum(1 for t, _ in seq if cut0 <= t <= cut1)
                  for k, seq in sorted(by_unit.items())}
        print("%s: accepted commands per drive from %.1f s to %.1f s after the engage: %s" %
              (name, first + 1.5, first + 19.5, ", ".join("%d: %d" % kv for kv in in_cut.items())))
        ours = [k for k in in_cut if (k in FAR_DRIVES) == (commanding == "B")]
        others = [k for k in in_cut if k not in ours]
        check(all(in_cut[k] == 0 for k in others),
              "%s: the drives cut off from %s get no command (they ramp to zero)" %
              (name, commanding))
        check(all(in_cut[k] >= 150 for k in ours),
              "%s: %s commands its side's drives throughout" % (name, commanding))
        a_active = [t for t, r in roles["A"] if r == 2 and cut0 <= t <= cut1]
        check(commanding == "A" or not a_active, "%s: A, the standby, claims nothing" % name)

    # One fault, one alert: DpAlertEvent changes (Repeat 0) into ActiveUnacknowledged (State 1).
    raised = []
    for t, i, d in after:
        if i == ID_ALERT_EVENT and (d[1] >> 4) & 3 == 1 and (d[1] >> 6) & 1 == 0:
            name = ALARMS[d[2]] if d[2] < len(ALARMS) else "bit %d" % d[2]
            unit = {0: " (controller A)", 1: " (controller B)"}.get(d[3], "") \
                if name == "controller_takeover" else ""
            raised.append((t, name + unit))
    print("alerts raised on the bus after the engage: %s" %
          (", ".join("%s at %.1f s" % (n, t) for t, n in raised) or "none"))
    check([n for _, n in raised] == ["controller_takeover (controller A)",
                                     "controller_takeover (controller B)", "sensor_bus_down",
                                     "controller_takeover (controller A)",
                                     "controller_takeover (controller B)",
                                     "standby_controller_degraded", "control_bus_split",
                                     "controller_takeover (controller A)"],
          "one alert per fault: a takeover naming the failed instance for each, A's own "
          "sensor_bus_down before its handover, standby_controller_degraded for B without A's "
          "state, control_bus_split for the cut, the takeover from hung A, nothing else (the "
          "second cut's alert is B's, on its side: the panel's bus has none)")
    for name, out in (("A restarted", log_text(a.out_dir, "dpfw_a2")),
                      ("B", log_text(a.out_dir, "dpfw_b"))):
        n = out.count("alert raised control_bus_split")
        print("%s: control_bus_split raised %d times" % (name, n))
        check(n == 2, "%s raised control_bus_split at each cut" % name)

    # The roles as the instances logged them.
    out_a, out_b, out_a2 = (log_text(a.out_dir, n) for n in ("dpfw", "dpfw_b", "dpfw_a2"))
    role = re.compile(r"role (\w+) at")
    print("roles: A %s; B %s; A restarted %s" % (role.findall(out_a), role.findall(out_b),
                                                 role.findall(out_a2)))
    check("active" in role.findall(out_a), "A active before its kill")
    check(role.findall(out_b)[:2] == ["standby", "active"], "B standby, then active (A killed)")
    check("standby" in role.findall(out_b)[2:], "B standby after its stop")
    check(role.findall(out_b)[3:] == ["active", "standby", "active"],
          "B active after the handover, standby (deaf), active again (A hung)")
    check(role.findall(out_a2)[:2] == ["standby", "active"],
          "A restarted standby, then active (B stopped)")
    check(role.findall(out_a2)[-3:] == ["standby", "active", "standby"],
          "A standby after its handover, active (B deaf), standby at the end (after its hang)")
    health = re.compile(r"health (\w+) at")
    print("health: A restarted %s" % health.findall(out_a2))
    h = health.findall(out_a2)
    check("degraded" in h and h[-1:] == ["full"],
          "A restarted: health degraded (its sensor interface down), full again at the end")

    # The pair's second path: each instance that ran to the end verified its peer's states on
    # the sensor bus, none failed its MAC or was replayed.
    for name, out in (("B", out_b), ("A restarted", out_a2)):
        r = {k: int(v) for k, v in re.findall(r"^redundancy\.(peer_\w+|sensor_tx_failures) (\d+)$",
                                              out, re.M)}
        print("%s: second path: %s" % (name, ", ".join(
            "%s %d" % (k, r[k]) for k in ("peer_frames", "peer_frames_via_sensor",
                                          "peer_via_sensor_authentic",
                                          "peer_via_sensor_mac_mismatch",
                                          "peer_via_sensor_replayed", "sensor_tx_failures")
            if k in r)))
        check(r.get("peer_frames_via_sensor", 0) > 0 and r.get("peer_via_sensor_authentic", 0) > 0,
              "%s took its peer's states from the sensor bus" % name)
        check(r.get("peer_via_sensor_mac_mismatch", 1) + r.get("peer_via_sensor_replayed", 1) == 0,
              "%s: no peer state on the sensor bus failed its MAC or was replayed" % name)

    # The pair's own frames, verified (issue 13: the datum a standby takes is authenticated).
    for name, out in (("A", out_a), ("B", out_b), ("A restarted", out_a2)):
        n = {k: int(v) for k, v in re.findall(r"^auth\.DpDatum\.(\w+) (\d+)$", out, re.M)}
        print("%s: DpDatum %s" % (name, ", ".join("%s %d" % kv for kv in n.items()) or "none"))
        if name != "A":  # A commanded until its kill: it never was a standby
            check(n.get("authentic", 0) > 0, "%s verified its active peer's DpDatum" % name)
        check(n.get("mac_mismatch", 0) + n.get("replayed", 0) + n.get("orphan", 0) == 0,
              "%s: no DpDatum failed its MAC, was replayed or lacked its data frame" % name)
        check("alert raised frame_auth_rejected" not in out,
              "%s raised no frame_auth_rejected" % name)
        # B's 3 s stop overflowed its own socket, and its 4-bit E2E counters alias the gap:
        # those losses are its own stall's (cycle_overruns), not a bus's.
        check("_bus_frame_loss" not in "".join(re.findall(r"alert raised \w+", out)),
              "%s raised no bus frame-loss alarm (the run loses no frame on a bus)" % name)

    t = truth["time_s"]
    win = (t >= t_engage) & (t <= t_engage + a.hold_s)
    pos, head = setpoint_errors({k: v[win] for k, v in truth.items()}, sp)
    print("excursion_max_m %.3f heading_max_deg %.3f (engage to +%.0f s)" %
          (float(pos.max()), float(head.max()), a.hold_s))
    check(float(pos.max()) <= MAX_EXCURSION_M, "position within %.0f m" % MAX_EXCURSION_M)
    check(float(head.max()) <= MAX_HEADING_DEG, "heading within %.0f deg" % MAX_HEADING_DEG)
    return finish()


if __name__ == "__main__":
    sys.exit(main())

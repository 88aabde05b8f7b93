#!/usr/bin/python3
"""Checks of the HIL attack run (issue 16; run under Debian's /usr/bin/python3).

    check_attacks.py OUT_DIR

dp-rogue (tests/hil/security/dp_rogue.cpp), a node without keys that knows the protocol, ran
its attacks on real vcan while dpfw held station and dpctl now and then sent real commands
(closed_loop_guest.sh --attacks). Asserted (exit 1 on a failure):
- every attack ran and sent what it should (its summary line in rogue.out);
- nothing it sent was acted on: the setpoint dpfw holds (dpfw.csv) stays within 2 m and 2 deg
  of the engage's (the forged one is 70 m and 87 deg away); the ship stays within 5 m and 3 deg
  of it (plant truth); no thruster command the drives accepted (plant/commands.csv) carries the
  rogue's full thrust;
- one alert per attack: dpfw's log raises frame_auth_rejected once per attack on each
  identifier it attacked (OperatorCommand: forge, take-over, replay, late replay; ThrusterCommand
  k: forged commands, replay, late replay), within the attack's time;
- counters account for every frame: at dpfw, every OperatorCommand data frame is authentic,
  unauthenticated or held and every authenticator authentic or rejected, with at least the
  rogue's forged ones rejected, replays counted as replayed and late ones as stale; every frame
  the rogue sent on a thruster identifier counted as an impostor; at each drive the same
  identity, with the rogue's frames rejected;
- the spoofed GNSS: frames from the unconfigured address counted as unknown_source.
"""
import math
import os
import re
import sys

import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from closed_loop_lib import check, engaged_run, finish, read_csv, wrap_deg

ATTACKS = ["forge-operator", "takeover", "thrusters", "replay", "replay-late", "spoof-gnss"]
OP_ATTACKS = ["forge-operator", "takeover", "replay", "replay-late"]
THR_ATTACKS = ["thrusters", "replay", "replay-late"]


def report(text, prefix):
    """dpfw's exit report: 'name value' lines."""
    out = {}
    for m in re.finditer(r"^(%s\S*) (\d+)$" % re.escape(prefix), text, re.M):
        out[m.group(1)] = int(m.group(2))
    return out


def main():
    out_dir = sys.argv[1]
    rogue_text = open(os.path.join(out_dir, "rogue.out")).read()
    attacks = {}
    for m in re.finditer(r"^rogue: (\S+) op_data (\d+) op_auth (\d+) thr_data (\d+) thr_auth (\d+) "
                         r"sensor (\d+) start_s ([\d.]+) end_s ([\d.]+)$", rogue_text, re.M):
        attacks[m.group(1)] = {"op_data": int(m.group(2)), "op_auth": int(m.group(3)),
                               "thr_data": int(m.group(4)), "thr_auth": int(m.group(5)),
                               "sensor": int(m.group(6)), "start": float(m.group(7)),
                               "end": float(m.group(8))}
    for a in ATTACKS:
        check(a in attacks, "attack %s ran" % a)
    if any(a not in attacks for a in ATTACKS):
        return finish()
    for a, v in attacks.items():
        print("attack %-15s op %3d+%3d thruster %4d+%4d sensor %3d, %.1f s" % (
            a, v["op_data"], v["op_auth"], v["thr_data"], v["thr_auth"], v["sensor"],
            v["end"] - v["start"]))
    check(attacks["forge-operator"]["op_data"] >= 30, "forge-operator sent >= 30 forged commands")
    check(attacks["takeover"]["op_data"] >= 3, "takeover answered >= 3 real commands with c+1")
    check(attacks["thrusters"]["thr_data"] >= 100, "thrusters sent >= 100 forged commands")
    for a in ("replay", "replay-late"):
        check(attacks[a]["op_data"] >= 1 and attacks[a]["thr_data"] >= 50,
              "%s replayed recorded operator and thruster pairs" % a)
    check(attacks["spoof-gnss"]["sensor"] >= 20, "spoof-gnss sent >= 20 fixes")

    # Nothing acted on: setpoint, position, thrust.
    run = engaged_run(out_dir)
    if run is None:
        return finish()
    truth, t_engage, dp_rows, offset, (sp_n, sp_e, sp_psi) = run
    spn = np.array([float(r["sp_n"]) for r in dp_rows])
    spe = np.array([float(r["sp_e"]) for r in dp_rows])
    sph = np.array([float(r["sp_psi"]) for r in dp_rows])
    sp_move = float(np.hypot(spn - sp_n, spe - sp_e).max())
    sp_turn = float(np.abs(wrap_deg(np.degrees(sph - sp_psi))).max())
    print("setpoint_moved_max_m %.3f setpoint_turned_max_deg %.3f" % (sp_move, sp_turn))
    check(sp_move <= 2.0 and sp_turn <= 2.0, "the held setpoint never followed the rogue")
    t = truth["time_s"]
    win = t >= t_engage
    pos = np.hypot(truth["north_m"][win] - sp_n, truth["east_m"][win] - sp_e)
    head = np.abs(wrap_deg(np.degrees(truth["yaw_rad"][win]) - math.degrees(sp_psi)))
    print("excursion_max_m %.3f heading_max_deg %.3f" % (float(pos.max()), float(head.max())))
    check(float(pos.max()) <= 5.0, "position within 5 m of the setpoint")
    check(float(head.max()) <= 3.0, "heading within 3 deg")
    cmds = read_csv(os.path.join(out_dir, "plant", "commands.csv"))
    full = [r for r in cmds if r["accepted"] == "1" and abs(float(r["demand_ratio"])) >= 0.999]
    check(len(cmds) > 0 and not full,
          "no accepted thruster command at the rogue's full thrust (%d of %d)" % (len(full), len(cmds)))

    # One alert per attack and identifier.
    dpfw_out = open(os.path.join(out_dir, "dpfw.out")).read()
    raises = [(m.group(1), float(m.group(2))) for m in re.finditer(
        r"^dpfw: alert raised frame_auth_rejected \((\S+) 0x[0-9A-F-x]+\) at ([\d.]+) s", dpfw_out, re.M)]
    by_unit = {}
    for unit, ts in raises:
        by_unit.setdefault(unit, []).append(ts)
    print("frame_auth_rejected raises: " + ", ".join("%s %d" % (u, len(v)) for u, v in sorted(by_unit.items())))
    check(len(by_unit.get("OperatorCommand", [])) == len(OP_ATTACKS),
          "OperatorCommand: one alert per attack (%d attacks)" % len(OP_ATTACKS))
    check(len(by_unit.get("ThrusterCommand", [])) == len(THR_ATTACKS),
          "ThrusterCommand (every drive's identifier, one unit): one alert per attack (%d attacks)"
          % len(THR_ATTACKS))
    # Each raise inside an attack that targets that stream (dpfw's clock = the rogue's: both
    # CLOCK_MONOTONIC of the guest at time scale 1).
    for unit, names in (("OperatorCommand", OP_ATTACKS), ("ThrusterCommand", THR_ATTACKS)):
        for ts in by_unit.get(unit, []):
            inside = [a for a in names if attacks[a]["start"] - 0.5 <= ts <= attacks[a]["end"] + 1.0]
            check(len(inside) == 1, "%s alert at %.1f s falls in one of its attacks" % (unit, ts))
    check("AlertAcknowledge" not in by_unit, "AlertAcknowledge (not attacked) raised nothing")

    # Counters: dpfw.
    rep = report(dpfw_out, "auth.OperatorCommand.")
    node = report(dpfw_out, "node.")
    dec = report(dpfw_out, "decoder.")
    g = lambda k: rep.get("auth.OperatorCommand." + k, -1)
    rejected = g("mac_mismatch") + g("replayed") + g("stale") + g("orphan") + g("wrong_length")
    print("dpfw OperatorCommand: data %d auth %d authentic %d unauthenticated %d mac %d replayed %d stale %d orphan %d" % (
        g("data_frames"), g("auth_frames"), g("authentic"), g("unauthenticated"), g("mac_mismatch"),
        g("replayed"), g("stale"), g("orphan")))
    check(0 <= g("auth_frames") - g("authentic") - rejected <= 1,
          "dpfw: every authenticator counted once (authentic, rejected or the one held)")
    check(0 <= g("data_frames") - g("authentic") - g("unauthenticated") <= 2,
          "dpfw: every OperatorCommand data frame counted once (authentic, dropped or held)")
    forged_auth = attacks["forge-operator"]["op_auth"] + attacks["takeover"]["op_auth"]
    check(g("mac_mismatch") >= forged_auth,
          "dpfw: the %d forged authenticators (fresh Freshness, random MAC) failed the MAC" % forged_auth)
    check(g("unauthenticated") >= attacks["forge-operator"]["op_data"] + attacks["takeover"]["op_data"],
          "dpfw: every forged OperatorCommand dropped")
    check(g("replayed") >= 1, "dpfw: the replay inside the window counted as replayed")
    check(g("stale") >= 1, "dpfw: the late replay counted as stale")
    thr_sent = sum(v["thr_data"] + v["thr_auth"] for v in attacks.values())
    print("dpfw impostor_frames %d, rogue thruster-identifier frames %d" % (node.get("node.impostor_frames", -1), thr_sent))
    check(node.get("node.impostor_frames", -1) == thr_sent,
          "dpfw: every frame on its own thruster identifiers counted as an impostor")
    check(dec.get("decoder.unknown_source", 0) >= attacks["spoof-gnss"]["sensor"] // 2,
          "dpfw: the spoofed GNSS of an unknown address counted (unknown_source)")

    # Counters: the drives.
    plant_out = open(os.path.join(out_dir, "plant.out")).read()
    drives = re.findall(r"^  thruster(\d+)_auth data (\d+) auth (\d+) authentic (\d+) unauthenticated (\d+) "
                        r"mac_mismatch (\d+) replayed (\d+) stale (\d+) orphan (\d+) wrong_length (\d+) "
                        r"reordered \d+$",
                        plant_out, re.M)
    check(len(drives) > 0, "the drives' authentication counters printed")
    rogue_thr_data = sum(v["thr_data"] for v in attacks.values())
    dropped_total = 0
    for d in drives:
        k, data, auth, ok, unauth, mac, repl, stale, orphan, wl = (int(x) for x in d)
        dropped_total += unauth
        check(0 <= auth - (ok + mac + repl + stale + orphan + wl) <= 1,
              "drive %d: every authenticator counted once (or the one held)" % k)
        check(0 <= data - ok - unauth <= 2, "drive %d: every command frame counted once" % k)
    check(dropped_total >= rogue_thr_data,
          "drives: the rogue's %d thruster command frames dropped (%d)" % (rogue_thr_data, dropped_total))
    return finish()


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Checks of a closed-loop HIL run (run under Debian's /usr/bin/python3).

    check_closed_loop.py OUT_DIR DBC [--north N --east E --heading-deg H]
                         [--tol-m 1.0 --tol-deg 1.0 --hold-s 100]

1. Position: over the last HOLD_S simulated seconds of the plant's truth (OUT_DIR/plant/
   truth.csv) the vessel is within TOL_M of (N, E) and TOL_DEG of H.
2. Independent decoding: every frame of the recorded buses (OUT_DIR/plant/bus.log, can-utils
   format) is decoded with python3-canmatrix from the committed DBC. Every frame must be defined
   in the DBC (NMEA 2000 frames matched by PGN, as the DBC comment says; control frames by
   identifier); the decoded sensor values must match what the plant logged (sensors.csv), the
   decoded thruster commands what the plant logged receiving (commands.csv), and the decoded
   operator setpoints what dpfw logged (dpfw.csv), each within the DBC resolution.
3. Bus load per bus: frames per second and per cent of 250 kbit/s (nominal frame bits, and
   with worst-case bit stuffing), over simulated time (= real time at --time-scale 1).
Prints one "name value" line per figure; exit 0 only if every check passed.
"""
import argparse
import bisect
import csv
import math
import os
import sys
from collections import defaultdict

import canmatrix.formats

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from closed_loop_lib import check, dpfw_counters, finish  # noqa: E402

BITRATE = 250000.0


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def parse_log(path):
    frames = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            ts, ifname, rest = line.split(" ")
            can_id, data = rest.split("#")
            frames.append((float(ts.strip("()")), ifname, int(can_id, 16), len(can_id) == 8,
                           bytes.fromhex(data)))
    return frames


def frame_bits(extended, dlc, stuffed):
    # SOF..EOF + 3 bit interframe space: 47 bits (11-bit id) / 67 bits (29-bit id) + data.
    base = (67 if extended else 47) + 8 * dlc
    if not stuffed:
        return base
    stuffable = (54 if extended else 34) + 8 * dlc  # SOF through CRC
    return base + (stuffable - 1) // 4


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out_dir")
    ap.add_argument("dbc")
    ap.add_argument("--north", type=float, default=100.0)
    ap.add_argument("--east", type=float, default=100.0)
    ap.add_argument("--heading-deg", type=float, default=30.0)
    ap.add_argument("--tol-m", type=float, default=1.0)
    ap.add_argument("--tol-deg", type=float, default=1.0)
    ap.add_argument("--hold-s", type=float, default=100.0)
    ap.add_argument("--sensor-if", default="vcan0")
    ap.add_argument("--control-if", default="vcan1")
    a = ap.parse_args()
    plant_dir = os.path.join(a.out_dir, "plant")

    # 1. Target reached and held.
    truth = read_csv(os.path.join(plant_dir, "truth.csv"))
    t_end = float(truth[-1]["time_s"])
    hold = [r for r in truth if float(r["time_s"]) >= t_end - a.hold_s]
    pos_err = [math.hypot(float(r["north_m"]) - a.north, float(r["east_m"]) - a.east) for r in hold]
    psi = math.radians(a.heading_deg)
    head_err = [abs(math.degrees(math.remainder(float(r["yaw_rad"]) - psi, 2 * math.pi)))
                for r in hold]
    print("plant_time_s %.1f" % t_end)
    print("hold_position_error_max_m %.3f" % max(pos_err))
    print("hold_position_error_rms_m %.3f" % math.sqrt(sum(e * e for e in pos_err) / len(pos_err)))
    print("hold_heading_error_max_deg %.3f" % max(head_err))
    check(t_end > a.hold_s, "run longer than the hold window")
    check(max(pos_err) <= a.tol_m, "position within %.2f m over the last %.0f s" % (a.tol_m, a.hold_s))
    check(max(head_err) <= a.tol_deg, "heading within %.2f deg over the last %.0f s" % (a.tol_deg, a.hold_s))

    # 2. Independent decoding with canmatrix.
    db = canmatrix.formats.loadp_flat(a.dbc)
    by_pgn = {}
    by_id = {}
    for fr in db.frames:
        if fr.arbitration_id.extended:
            by_pgn[(fr.arbitration_id.id >> 8) & 0x3FFFF] = fr
        else:
            by_id[fr.arbitration_id.id] = fr
    frames = parse_log(os.path.join(plant_dir, "bus.log"))
    undefined = 0
    wrong_bus = 0
    decoded = []  # (time, ifname, id, frame_name, {signal: float}, source)
    for t, ifname, can_id, ext, data in frames:
        fr = by_pgn.get((can_id >> 8) & 0x3FFFF) if ext else by_id.get(can_id)
        if fr is None or len(data) != fr.size:
            undefined += 1
            continue
        if (ifname == a.sensor_if) != ext:
            wrong_bus += 1
        sig = {k: float(v.phys_value) for k, v in fr.decode(bytearray(data)).items()}
        raw = {k: v.raw_value for k, v in fr.decode(bytearray(data)).items()}
        decoded.append((t, ifname, can_id, fr.name, sig, can_id & 0xFF if ext else None, raw))
    print("bus_frames %d" % len(frames))
    check(len(frames) > 0, "bus log not empty")
    check(undefined == 0, "every frame on the bus is defined in the DBC (%d undefined)" % undefined)
    check(wrong_bus == 0, "NMEA 2000 frames only on the sensor bus, project frames only on the control bus")

    # 2a. Sensor values: per (PGN message, source) the frames in order == sensors.csv rows in order.
    sensors = read_csv(os.path.join(plant_dir, "sensors.csv"))
    fields = {
        "gnss": ("PositionRapidUpdate", [("Latitude", "latitude_deg", 1e-7)],),
        "gyro": ("VesselHeading", [("Heading", "heading_rad", 1e-4)],),
        "rot": ("RateOfTurn", [("Rate", "rate_rad_s", 3.125e-8)],),
        "mru": ("Attitude", [("Roll", "roll_rad", 1e-4), ("Pitch", "pitch_rad", 1e-4)],),
        "wind": ("WindData", [("WindSpeed", "wind_speed_m_s", 1e-2), ("WindAngle", "wind_angle_rad", 1e-4)],),
    }
    fields["gnss"] = ("PositionRapidUpdate", [("Latitude", "latitude_deg", 1e-7), ("Longitude", "longitude_deg", 1e-7)])
    bus_seq = defaultdict(list)
    for d in decoded:
        if d[5] is not None:
            bus_seq[(d[3], d[5])].append(d)
    log_seq = defaultdict(list)
    for r in sensors:
        log_seq[(fields[r["sensor"]][0], int(r["source_address"]))].append(r)
    sensor_mismatch = 0
    sensor_checked = 0
    for key, rows in log_seq.items():
        bus = bus_seq.get(key, [])
        if len(bus) != len(rows):
            print("  %s source %d: %d frames on the bus, %d logged" % (key[0], key[1], len(bus), len(rows)))
            sensor_mismatch += 1
            continue
        kind = rows[0]["sensor"]
        for r, d in zip(rows, bus):
            for sig, col, res in fields[kind][1]:
                if r["available"] != "1":
                    continue
                want = float(r[col])
                if sig in ("Heading", "WindAngle"):
                    want = want % (2 * math.pi)
                sensor_checked += 1
                if abs(d[4][sig] - want) > 0.5 * res * 1.001 + 1e-12:
                    sensor_mismatch += 1
    print("sensor_values_checked %d" % sensor_checked)
    check(sensor_checked > 0 and sensor_mismatch == 0,
          "decoded sensor values match the plant's log (%d mismatches)" % sensor_mismatch)

    # 2b. Thruster commands: the plant's commands.csv == the ThrusterCommand frames it received.
    commands = read_csv(os.path.join(plant_dir, "commands.csv"))
    bus_cmd = defaultdict(list)
    for d in decoded:
        if d[3].startswith("ThrusterCommand") and not d[3].startswith("ThrusterCommandAuth"):
            bus_cmd[int(d[3][len("ThrusterCommand"):])].append(d)
    log_cmd = defaultdict(list)
    for r in commands:
        log_cmd[int(r["thruster"])].append(r)
    cmd_mismatch = 0
    cmd_checked = 0
    for k, rows in log_cmd.items():
        bus = bus_cmd.get(k, [])
        if len(bus) != len(rows):
            cmd_mismatch += 1
            print("  thruster %d: %d command frames on the bus, %d logged" % (k, len(bus), len(rows)))
            continue
        for r, d in zip(rows, bus):
            cmd_checked += 1
            if (abs(d[4]["DemandRatio"] - float(r["demand_ratio"])) > 0.5e-4 + 1e-9
                    or abs(d[4]["Azimuth"] - float(r["azimuth_rad"])) > 0.5e-4 + 1e-9
                    or int(d[4]["Enable"]) != int(r["enable"])):
                cmd_mismatch += 1
    accepted = sum(1 for r in commands if r["accepted"] == "1")
    print("thruster_commands_checked %d (accepted by the plant %d)" % (cmd_checked, accepted))
    check(cmd_checked > 0 and cmd_mismatch == 0,
          "decoded thruster commands match the plant's log (%d mismatches)" % cmd_mismatch)
    check(accepted >= 0.99 * len(commands) - 2 * len(log_cmd),
          "the plant accepted the thruster commands (E2E) but their sync frames")

    # 2c. Operator setpoints: the last OperatorCommand == dpfw's logged setpoint at the end.
    ops = [d for d in decoded if d[3] == "OperatorCommand"]
    dpfw = read_csv(os.path.join(a.out_dir, "dpfw.csv"))
    check(len(ops) > 0, "operator commands on the bus")
    if ops and dpfw:
        last = ops[-1][4]
        sp = dpfw[-1]
        print("last_setpoint_decoded %.1f %.1f %.4f" % (last["SetpointNorth"], last["SetpointEast"], last["SetpointHeading"]))
        ok = (abs(last["SetpointNorth"] - float(sp["sp_n"])) <= 0.05 + 1e-3
              and abs(last["SetpointEast"] - float(sp["sp_e"])) <= 0.05 + 1e-3
              and abs(last["SetpointHeading"] - float(sp["sp_psi"])) <= 0.5e-4 + 1e-5)
        check(ok, "decoded setpoint matches dpfw's log")
        check(abs(last["SetpointNorth"] - a.north) < 0.06 and abs(last["SetpointEast"] - a.east) < 0.06,
              "decoded setpoint is the commanded target")

    # PGN 129029 (issue 14): the GNSS receivers' fix quality reached dpfw as whole fast packets
    # over the real bus, and a DGNSS fix was never ruled out.
    if os.path.exists(os.path.join(a.out_dir, "dpfw.out")):
        c = dpfw_counters(a.out_dir)
        print("dpfw: decoder.gnss_quality %d, fast_packet.completed %d, dropped %d, "
              "position_quality_rejects %d" % (
                  c.get("decoder.gnss_quality", -1), c.get("fast_packet.completed", -1),
                  sum(c.get("fast_packet." + k, 0) for k in (
                      "not_started", "out_of_order", "wrong_sequence", "restarted", "timed_out",
                      "bad_length", "short_frame", "no_slot")),
                  c.get("estimator.position_quality_rejects", -1)))
        check(c.get("decoder.gnss_quality", 0) > 0 and
              c.get("decoder.gnss_quality") == c.get("fast_packet.completed"),
              "PGN 129029 fast packets reassembled and taken by dpfw")
        check(c.get("estimator.position_quality_rejects", -1) == 0,
              "no DGNSS fix ruled out by its quality")
        # ISO address claims (issue 14): dpfw asked once at start, and the sensors' devices
        # claimed where the package expects them (no move, no takeover); 8 named devices claim
        # at power-up and again when asked, so at least 8 claims reach dpfw whichever came up
        # first.
        print("dpfw: node.claim_requests_sent %d, address_book.claims %d, moves %d, "
              "taken_over %d" % (
                  c.get("node.claim_requests_sent", -1), c.get("address_book.claims", -1),
                  c.get("address_book.moves", -1), c.get("address_book.taken_over", -1)))
        check(c.get("node.claim_requests_sent", 0) == 1, "dpfw sent one request for the claims")
        check(c.get("address_book.claims", 0) >= 8, "every named sensor's claim reached dpfw")
        check(c.get("address_book.moves", -1) == 0 and c.get("address_book.taken_over", -1) == 0,
              "every sensor at its package address")
    else:
        print("no dpfw report (dpfw.out) in this run: PGN 129029 counters not checked")

    # 3. Bus load per bus over simulated time.
    for name, ifname in (("sensor", a.sensor_if), ("control", a.control_if)):
        fs = [f for f in frames if f[1] == ifname]
        if len(fs) < 2:
            print("bus_%s_frames %d" % (name, len(fs)))
            continue
        span = fs[-1][0] - fs[0][0]
        bits = sum(frame_bits(f[3], len(f[4]), False) for f in fs)
        bits_stuffed = sum(frame_bits(f[3], len(f[4]), True) for f in fs)
        print("bus_%s_frames_per_s %.1f" % (name, len(fs) / span))
        print("bus_%s_load_percent %.2f (worst-case stuffing %.2f)" % (
            name, 100.0 * bits / span / BITRATE, 100.0 * bits_stuffed / span / BITRATE))

    return finish()


if __name__ == "__main__":
    sys.exit(main())

"""Shared helpers of the closed-loop HIL checks (run under Debian's /usr/bin/python3, numpy).

Time bases: the plant's truth.csv has the plant time (time_s, 0 at the plant's start) and the
plant's clock (clock_s); bus.log is stamped with the plant's clock. dpfw's clock is its own
(at --time-scale 1 both are the guest's CLOCK_MONOTONIC, else each process's ScaledClock starts
at 0), so the operator's commands are timed from the plant's recording of the control bus.
"""
import csv
import json
import math
import os
import re
import sys
import tomllib

import numpy as np

# The alarm names from their one source (firmware/app/alarms.hpp), via sim_host's reader.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..",
                                "sim_host", "scripts"))
from alarm_names import alarm_names  # noqa: E402,F401

OPERATOR_COMMAND_ID = 0x100  # dp_can.dbc BO_ 256 OperatorCommand

FAILS = []


def check(ok, what):
    """Prints PASS/FAIL what; a failure is remembered for finish()."""
    print(("PASS " if ok else "FAIL ") + what)
    if not ok:
        FAILS.append(what)


def finish():
    """The exit status of a check script: 0 only if every check() passed."""
    if FAILS:
        print("FAILED: %d check(s)" % len(FAILS))
        return 1
    print("all checks passed")
    return 0


# dpfw's event log of the alert manager (firmware/app/alert_manager.hpp): "dpfw: alert raised
# NAME [(KIND N)] at T s [PRIORITY]", T on dpfw's clock; KIND and N are None for a unit that is a
# frame ("(OperatorCommand 0x100)", frame_auth_rejected).
ALERT_LINE = re.compile(
    r"dpfw: alert raised (\w+)(?: \(([a-z ]+) (\d+)\)| \([^)]*\))? at ([-\d.]+) s \[(\w+)\]$")


def timeline_faults(path):
    """The [[fault]] tables of a fault timeline (sim_host/faults/README.md), checked non-empty."""
    with open(path, "rb") as f:
        faults = tomllib.load(f).get("fault", [])
    check(len(faults) > 0, "the timeline has faults")
    return faults


def plant_output(out_dir):
    """dp-plant-node's stdout of the run (OUT_DIR/plant.out)."""
    with open(os.path.join(out_dir, "plant.out")) as f:
        return f.read()


def dpfw_counters(out_dir):
    """dpfw's report at exit (OUT_DIR/dpfw.out): {"loop.overruns": 0, ...}, one "name N" line each."""
    out = {}
    with open(os.path.join(out_dir, "dpfw.out")) as f:
        for line in f:
            m = re.match(r"^([a-z_0-9.]+) (-?\d+)$", line.strip())
            if m:
                out[m.group(1)] = int(m.group(2))
    return out


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def load_csv_columns(path, columns):
    """The named columns of a CSV file as float numpy arrays (dict by name)."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        idx = [header.index(c) for c in columns]
        rows = [[float(r[i]) for i in idx] for r in reader if len(r) == len(header)]
    data = np.array(rows, dtype=float).reshape(-1, len(columns))
    return {c: data[:, k] for k, c in enumerate(columns)}


def load_truth(out_dir):
    """Plant truth at every plant tick: time_s, clock_s, north_m, east_m, yaw_rad (unwrapped)."""
    t = load_csv_columns(os.path.join(out_dir, "plant", "truth.csv"),
                         ["time_s", "clock_s", "north_m", "east_m", "yaw_rad"])
    t["yaw_rad"] = np.unwrap(t["yaw_rad"])
    return t


def operator_commands(out_dir, truth, control_if="vcan1"):
    """OperatorCommand frames on the control bus (plant's bus.log) as a list of
    (plant time s, mode request, north m, east m, heading rad), in order."""
    cmds = []
    with open(os.path.join(out_dir, "plant", "bus.log")) as f:
        for line in f:
            parts = line.split()
            if len(parts) != 3 or parts[1] != control_if:
                continue
            can_id, data = parts[2].split("#")
            if len(can_id) != 3 or int(can_id, 16) != OPERATOR_COMMAND_ID:
                continue
            b = bytes.fromhex(data)
            clock = float(parts[0].strip("()"))
            north = int.from_bytes(b[2:4], "little", signed=True) * 0.1
            east = int.from_bytes(b[4:6], "little", signed=True) * 0.1
            heading = int.from_bytes(b[6:8], "little") * 1e-4
            cmds.append((clock, b[1] >> 4, north, east, heading))
    # clock -> plant time (the plant clock and plant time advance together)
    plant_t = np.interp([c[0] for c in cmds], truth["clock_s"], truth["time_s"]) if cmds else []
    return [(float(pt),) + c[1:] for pt, c in zip(plant_t, cmds)]


def parse_timing(out_dir):
    """Loop timing of both programs from their exit reports: dict with dpfw_* (sim-time us,
    dpfw's LoopTimer on its clock) and plant_* (wall us, as dp-plant-node prints them)."""
    r = {}
    with open(os.path.join(out_dir, "dpfw.out")) as f:
        for line in f:
            p = line.split()
            if len(p) == 2 and p[0] in ("loop.cycles", "loop.overruns", "loop.slips",
                                        "loop.lateness.p50_us", "loop.lateness.p99_us",
                                        "loop.lateness.max_us", "loop.cycle_time.p99_us",
                                        "loop.cycle_time.max_us"):
                r["dpfw_" + p[0][5:].replace(".", "_")] = float(p[1])
    with open(os.path.join(out_dir, "plant.out")) as f:
        text = f.read()
    m = re.search(r"loop cycles (\d+) overruns (\d+) slips (\d+)", text)
    if m:
        r["plant_cycles"], r["plant_overruns"], r["plant_slips"] = (float(x) for x in m.groups())
    m = re.search(r"lateness \(wall us\) p50 (\S+) p99 (\S+) max (\S+)", text)
    if m:
        r["plant_lateness_p50_us"], r["plant_lateness_p99_us"], r["plant_lateness_max_us"] = (
            float(x) for x in m.groups())
    return r


def butter2_lowpass_zero_phase(x, fs_hz, fc_hz):
    """2nd-order Butterworth low-pass (bilinear transform, prewarped) run forward and backward
    (zero phase, |H|^2 of the single pass: -6 dB at fc, -40 dB/decade per pass), with odd
    reflection of 3/fc seconds at both ends to tame the edges."""
    w = math.tan(math.pi * fc_hz / fs_hz)
    k1 = math.sqrt(2.0) * w
    k2 = w * w
    a0 = 1.0 + k1 + k2
    b = (k2 / a0, 2.0 * k2 / a0, k2 / a0)
    a1 = 2.0 * (k2 - 1.0) / a0
    a2 = (1.0 - k1 + k2) / a0
    x = np.asarray(x, dtype=float)
    n = min(len(x) - 1, int(3.0 / fc_hz * fs_hz))
    ext = np.concatenate([2 * x[0] - x[n:0:-1], x, 2 * x[-1] - x[-2:-n - 2:-1]])

    def run(s):
        y = np.empty_like(s)
        x1 = x2 = s[0]
        y1 = y2 = s[0]
        for i, xi in enumerate(s):
            yi = b[0] * xi + b[1] * x1 + b[2] * x2 - a1 * y1 - a2 * y2
            x2, x1, y2, y1 = x1, xi, y1, yi
            y[i] = yi
        return y

    y = run(run(ext)[::-1])[::-1]
    return y[n:n + len(x)]


def rms(v):
    v = np.asarray(v, dtype=float)
    return float(math.sqrt(float(np.mean(v * v)))) if len(v) else float("nan")


def wrap_deg(d):
    return (np.asarray(d) + 180.0) % 360.0 - 180.0


def engaged_run(out_dir):
    """The plant's truth and dpfw's DP rows on plant time: (truth, t_engage, dp_rows, offset,
    setpoint) with t_engage the plant time of the first operator command on the bus, dp_rows
    dpfw.csv's rows in DP, offset = dpfw clock - plant time, setpoint (n, e, psi) of the first DP
    row; None after a failed check (printed)."""
    truth = load_truth(out_dir)
    cmds = operator_commands(out_dir, truth)
    check(len(cmds) > 0, "operator command (engage) on the control bus")
    if not cmds:
        return None
    t_engage = cmds[0][0]
    rows = [r for r in read_csv(os.path.join(out_dir, "dpfw.csv")) if r["mode"] != "0"]
    check(len(rows) > 0, "dpfw logged DP mode")
    if not rows:
        return None
    offset = float(rows[0]["time_s"]) - t_engage
    sp = tuple(float(rows[0][k]) for k in ("sp_n", "sp_e", "sp_psi"))
    print("engage_plant_time_s %.2f, dpfw clock offset %.3f s, setpoint %.2f m N %.2f m E %.2f deg"
          % (t_engage, offset, sp[0], sp[1], math.degrees(sp[2])))
    return truth, t_engage, rows, offset, sp


def setpoint_errors(truth, setpoint):
    """Per truth row: the distance to the setpoint (m) and the heading error (deg, absolute)."""
    sp_n, sp_e, sp_psi = setpoint
    pos = np.hypot(truth["north_m"] - sp_n, truth["east_m"] - sp_e)
    head = np.abs(wrap_deg(np.degrees(truth["yaw_rad"]) - math.degrees(sp_psi)))
    return pos, head


def thruster_layout():
    """The thrusters in bus order (thruster k = ThrusterCommand<k>) as (id, rated N) pairs, from
    their one source, firmware/config/vessels/paper_ship_76m/thrusters.json."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "firmware",
                        "config", "vessels", "paper_ship_76m", "thrusters.json")
    with open(path) as f:
        return [(u["id"], u["max_thrust_N"]["value"]) for u in json.load(f)["thrusters"]]

#!/usr/bin/env python3
"""Failure-mode table (issue 13): one dp-sim run per fault timeline against a holding scenario,
then per fault the detection time, the excursion and the alarms, as markdown.

    failure_mode_table.py DP_SIM OUT_DIR [--scenario S] [--timelines DIR] [--jobs N]

Reads OUT_DIR/<timeline>/{summary.json,timeseries.csv}; writes OUT_DIR/failure_modes.md and
OUT_DIR/failure_modes.json. Standard library only (any python3).

Columns: excursion = max horizontal distance of the true position from the setpoint from the
fault's start to the end of the run (wave motion included); heading = max |true - setpoint|
heading over the same time; alarms = names of the alarm bits that rose after the fault started
(bits already up before it are not counted), with the first rise's delay from the start.
Criteria (issue 13): excursion <= 5 m, heading <= 3 deg.
"""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import subprocess
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from alarm_names import alarm_names  # noqa: E402

ALARMS = alarm_names()
MAX_EXCURSION_M = 5.0
MAX_HEADING_DEG = 3.0


def run(dp_sim, scenario, timeline, out):
    cmd = [dp_sim, scenario, "--out", out, "--quiet", "--set",
           'faults.file="%s"' % os.path.relpath(timeline, os.path.dirname(scenario))]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("%s: exit %d: %s" % (" ".join(cmd), r.returncode, r.stderr.strip()))


def analyse(out):
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    starts = [e["time_s"] for e in s["faults"]["events"] if e["event"] == "start"]
    t0 = min(starts) if starts else None
    with open(os.path.join(out, "timeseries.csv")) as f:
        rows = list(csv.DictReader(f))
    pre = 0
    risen = {}
    exc = 0.0
    hdg = 0.0
    for r in rows:
        t = float(r["time_s"])
        bits = int(r["alarms_hex"], 16)
        if t0 is None or t < t0:
            pre = bits
            continue
        new = bits & ~pre
        for b in range(len(ALARMS)):
            if new & (1 << b) and ALARMS[b] not in risen:
                risen[ALARMS[b]] = t - t0
        pre = pre & bits  # a pre-fault bit that falls and rises again counts as new
        dn = float(r["north_m"]) - float(r["sp_north_m"])
        de = float(r["east_m"]) - float(r["sp_east_m"])
        exc = max(exc, math.hypot(dn, de))
        dh = (float(r["heading_deg"]) - float(r["sp_heading_deg"]) + 180.0) % 360.0 - 180.0
        hdg = max(hdg, abs(dh))
    return {"fault_start_s": t0, "excursion_m": exc, "heading_deg": hdg,
            "alarms": risen, "events": s["faults"]["events"],
            "holds": exc <= MAX_EXCURSION_M and hdg <= MAX_HEADING_DEG}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dp_sim")
    ap.add_argument("out")
    here = os.path.dirname(os.path.abspath(__file__))
    faults = os.path.join(here, "..", "scenarios", "faults")
    ap.add_argument("--scenario", default=os.path.join(faults, "hold_c2_fault.toml"))
    ap.add_argument("--timelines", default=os.path.join(faults, "timelines"))
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    names = sorted(n[:-5] for n in os.listdir(a.timelines) if n.endswith(".toml"))
    os.makedirs(a.out, exist_ok=True)
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as ex:
        list(ex.map(lambda n: run(a.dp_sim, a.scenario, os.path.join(a.timelines, n + ".toml"),
                                  os.path.join(a.out, n)), names))
    results = {}
    for n in names:
        results[n] = analyse(os.path.join(a.out, n))
        with open(os.path.join(a.timelines, n + ".toml")) as f:
            for line in f:
                if line.startswith("description"):
                    results[n]["description"] = line.split("=", 1)[1].strip().strip('"')
    lines = ["# Failure modes in SIL (dp-sim, dpnode backend)", "",
             "Scenario `%s`; one fault timeline per row (`%s`); fault at 300 s plant time."
             % (os.path.basename(a.scenario), os.path.relpath(a.timelines, os.path.join(here, "..", ".."))),
             "Excursion and heading: max from the fault's start to the end of the run (truth vs setpoint, "
             "wave motion included); criteria <= %.0f m and <= %.0f deg. Alarms: bits that rose after "
             "the start, with the delay of the first rise." % (MAX_EXCURSION_M, MAX_HEADING_DEG), "",
             "| fault | what | excursion (m) | heading (deg) | alarms raised (delay) | holds position |",
             "|---|---|---|---|---|---|"]
    for n, r in results.items():
        al = ", ".join("%s (%.1f s)" % (k, v) for k, v in sorted(r["alarms"].items(), key=lambda kv: kv[1]))
        lines.append("| %s | %s | %.2f | %.2f | %s | %s |" % (
            n, r.get("description", ""), r["excursion_m"], r["heading_deg"], al or "**none**",
            "yes" if r["holds"] else "**no**"))
    with open(os.path.join(a.out, "failure_modes.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(a.out, "failure_modes.json"), "w") as f:
        json.dump(results, f, indent=1, sort_keys=True)
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())

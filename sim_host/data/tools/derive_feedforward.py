#!/usr/bin/env python3
"""Derives a vessel package's feed-forward data from the plant's hydrodynamic file.

    derive_feedforward.py PLANT_VESSEL_JSON PACKAGE_FEEDFORWARD_JSON          write it
    derive_feedforward.py --check PLANT_VESSEL_JSON PACKAGE_FEEDFORWARD_JSON  exit 1 if stale

The firmware's estimator uses two models of the vessel that the 6-DOF plant also has: the
Blendermann (1994) wind loads and the horizontal fluid-memory state-space pairs (1,1), (2,2),
(2,6), (6,2), (6,6) (Fossen 2005, the paper's eq. 4). The plant's file (format "dp-plant vessel 1",
sim_host/data/vessels/*.json, every value with its source) is their one source; the package gets a
copy because dpfw must not read sim_host/ (issue 14), and this tool makes the copy, so the two
cannot drift: tests/unit/estimation_plant/data_agreement_test.cpp checks number for number that
what dpfw loads from the package equals what the plant loads, and the ctest
vessel.feedforward_current.<package> (tests/unit/vessel) runs --check.

Numbers are written with Python's repr (shortest round-trip), so the C++ side parses the same
doubles. Standard library only (any python3).
"""
import argparse
import json
import os
import sys

FORMAT = "dp vessel feedforward 1"
# The estimator's wind model reads these members of the plant file's "wind" (firmware/estimation/
# wind_model.hpp); the rest (lateral centroid height, kappa) are plant-only.
WIND_KEYS = ("frontal_area_m2", "lateral_area_m2", "lateral_centroid_x_m", "length_overall_m",
             "air_density_kg_m3", "blendermann_CD_t", "blendermann_CD_l_AF_bow",
             "blendermann_CD_l_AF_stern", "blendermann_delta")
HORIZONTAL_PAIRS = ((1, 1), (2, 2), (2, 6), (6, 2), (6, 6))  # 1-based DOF, output i <- input j
MAX_ORDER = 4  # the firmware's kMemoryOrder (firmware/estimation/fluid_memory.hpp)


def fail(msg):
    sys.stderr.write("derive_feedforward: %s\n" % msg)
    sys.exit(2)


def derive(plant_path, rel_source):
    with open(plant_path, encoding="utf-8") as f:
        doc = json.load(f)
    if doc.get("format") != "dp-plant vessel 1":
        fail("%s: format %r, expected 'dp-plant vessel 1'" % (plant_path, doc.get("format")))
    wind = {}
    for k in WIND_KEYS:
        w = doc.get("wind", {}).get(k)
        if not isinstance(w, dict) or not isinstance(w.get("value"), (int, float)):
            fail("%s: wind.%s.value missing or not a number" % (plant_path, k))
        wind[k] = {"value": float(w["value"]), "source": w.get("source", ""),
                   "unit": w.get("unit", "")}
    pairs = []
    found = {(p["i"], p["j"]): p for p in doc["fluid_memory"]["value"]}
    for (i, j) in HORIZONTAL_PAIRS:
        p = found.get((i, j))
        if p is None:
            fail("%s: fluid_memory has no pair (%d, %d)" % (plant_path, i, j))
        n = len(p["Ar"])
        if not 1 <= n <= MAX_ORDER:
            fail("%s: fluid_memory pair (%d, %d) of order %d, the firmware takes 1..%d"
                 % (plant_path, i, j, n, MAX_ORDER))
        pairs.append({"i": i, "j": j, "Ar": p["Ar"], "Br": p["Br"], "Cr": p["Cr"], "Dr": p["Dr"]})
    return {
        "format": FORMAT,
        "name": "Feed-forward data of the estimator (wind loads, horizontal fluid memory)",
        "derived_from": rel_source,
        "derivation": "Written by sim_host/data/tools/derive_feedforward.py from the plant's vessel "
                      "file: do not edit by hand, run the tool again. The wind members keep their "
                      "sources; the memory pairs' source: " + doc["fluid_memory"].get("source", ""),
        "conventions": "wind: Blendermann (1994) model data, SI units as named. fluid_memory: "
                       "state-space pairs of the memory term mu (Fossen 2005; the paper's eq. 4), "
                       "i = output DOF, j = input DOF (1-based: 1 surge, 2 sway, 6 yaw), "
                       "x_dot = Ar x + Br nu_j, mu_i = Cr x + Dr nu_j; SI units (N, N m per m/s, "
                       "rad/s).",
        "wind": wind,
        "fluid_memory": pairs,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if the package file is stale")
    ap.add_argument("plant_vessel")
    ap.add_argument("package_feedforward")
    a = ap.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(
        os.path.abspath(__file__)))))
    rel = os.path.relpath(os.path.abspath(a.plant_vessel), root)
    text = json.dumps(derive(a.plant_vessel, rel), indent=1, ensure_ascii=False) + "\n"
    if a.check:
        try:
            with open(a.package_feedforward, encoding="utf-8") as f:
                current = f.read()
        except OSError as e:
            print("derive_feedforward: %s" % e)
            return 1
        if current != text:
            print("derive_feedforward: %s is stale against %s: run sim_host/data/tools/"
                  "derive_feedforward.py %s %s" % (a.package_feedforward, a.plant_vessel,
                                                   a.plant_vessel, a.package_feedforward))
            return 1
        print("derive_feedforward: %s is current" % a.package_feedforward)
        return 0
    with open(a.package_feedforward, "w", encoding="utf-8") as f:
        f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

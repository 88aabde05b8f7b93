#!/usr/bin/python3
"""Figures, summary table and the paper's claims for a paper-study output directory.

Run with Debian's /usr/bin/python3 (python3-matplotlib, python3-numpy):
    /usr/bin/python3 sim_host/scripts/paper_figures.py OUT_DIR
OUT_DIR holds runs/<backend>/<controller>/<scenario>/{timeseries.csv,summary.json} written by
dp-sim (sim_host/scripts/run_paper_study.sh). Writes OUT_DIR/figures/*.png and OUT_DIR/summary.md
and prints the claims with the measured numbers. Claims are evaluated, never tuned for.
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

T_SWEEP = [("paper_T7.5_condition1", 7.5), ("paper_T9_condition1", 9.0),
           ("paper_T11_condition1", 11.0)]
CONDITIONS = [("paper_T9_condition1", 1), ("paper_T9_condition2", 2)]
CONTROLLERS = [("nmpc_paper", "paper law (analytic NMPC, clipped)"),
               ("default", "firmware default (paper cost, constrained mode, ship tuning: paper_ship_76m/controller.json)"),
               ("nmpc_constrained", "constrained law (box QP)"),
               ("pid", "PID baseline (reference model)"),
               ("ipopt_paper_cost", "IPOPT, paper cost (eq. 20)"),
               ("ipopt_long_horizon", "IPOPT, long horizon")]
AXES = [("north", "north_m", "North (m)", "m"), ("east", "east_m", "East (m)", "m"),
        ("heading", "heading_deg", "Heading (deg)", "deg")]
FORCES = [("surge", "tau_cmd_surge_N", "Surge force X (kN)", 1e-3),
          ("sway", "tau_cmd_sway_N", "Sway force Y (kN)", 1e-3),
          ("yaw", "tau_cmd_yaw_Nm", "Yaw moment N (kN m)", 1e-3)]


def load_run(d):
    if not os.path.exists(os.path.join(d, "summary.json")):
        return None
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    ts = np.genfromtxt(os.path.join(d, "timeseries.csv"), delimiter=",", names=True)
    return s, ts


def fmt(v, nd=1):
    if v is None:
        return "n/a"
    if isinstance(v, float) and not math.isfinite(v):
        return "n/a"
    return f"{v:.{nd}f}"


def axis_plot(runs, labels, title, path):
    fig, axs = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    for (s, ts), lab in zip(runs, labels):
        for ax, (name, col, ylab, _) in zip(axs, AXES):
            ax.plot(ts["time_s"], ts[col], label=lab)
    s0 = runs[0][0]
    for ax, (name, col, ylab, _) in zip(axs, AXES):
        key = {"north": "north_m", "east": "east_m", "heading": "heading_deg"}[name]
        ax.axhline(s0["target"][key], color="k", ls="--", lw=1, label="target")
        ax.set_ylabel(ylab)
        ax.grid(True, alpha=0.3)
    axs[0].legend(loc="lower right", fontsize=8)
    axs[-1].set_xlabel("Time (s)")
    axs[0].set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def force_plot(run, title, path):
    s, ts = run
    lims = [s["limits"]["surge_N"], s["limits"]["sway_N"], s["limits"]["yaw_Nm"]]
    fig, axs = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    for ax, (name, col, ylab, k), lim in zip(axs, FORCES, lims):
        ax.plot(ts["time_s"], ts[col] * k, label="controller command")
        alloc = col.replace("tau_cmd", "tau_alloc")
        ax.plot(ts["time_s"], ts[alloc] * k, lw=0.8, alpha=0.7, label="allocated")
        ax.axhline(lim * k, color="r", ls="--", lw=1, label="Table 3 limit")
        ax.axhline(-lim * k, color="r", ls="--", lw=1)
        ax.set_ylabel(ylab)
        ax.grid(True, alpha=0.3)
    axs[0].legend(loc="upper right", fontsize=8)
    axs[-1].set_xlabel("Time (s)")
    axs[0].set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def track_plot(runs, labels, title, path):
    fig, ax = plt.subplots(figsize=(7, 7))
    for (s, ts), lab in zip(runs, labels):
        ax.plot(ts["east_m"], ts["north_m"], label=lab)
    s0 = runs[0][0]
    ax.plot([s0["start"]["east_m"]], [s0["start"]["north_m"]], "ko", label="start")
    ax.plot([s0["target"]["east_m"]], [s0["target"]["north_m"]], "r*", ms=14, label="target")
    ax.set_xlabel("East (m)")
    ax.set_ylabel("North (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def claims(runs_of):
    """runs_of(scenario) -> (summary, ts) of the paper law. Returns [(claim, numbers, held)]."""
    out = []

    def ax(s, a, k):
        return s["axes"][a][k]

    sweep = [(T, runs_of(n)) for n, T in T_SWEEP]
    if any(r is None for _, r in sweep):
        return [("T sweep", "runs missing", None)]
    cond = {c: runs_of(n) for n, c in CONDITIONS}
    allruns = [("T=%g c1" % T, r) for T, r in sweep] + [("T=9 c2", cond[2])]

    # 1. target reached in all cases: settled within the 2 % band (2 m, 0.6 deg) in every axis.
    nums, held = [], True
    for lab, (s, _) in allruns:
        e = [ax(s, a, "final_error") for a, *_ in AXES]
        st = [ax(s, a, "settling_time_s") for a, *_ in AXES]
        ok = all(v is not None for v in st)
        held &= ok
        nums.append(f"{lab}: final error {e[0]:+.2f} m / {e[1]:+.2f} m / {e[2]:+.2f} deg, "
                    f"settled {'yes' if ok else 'no'}")
    out.append(("The vessel reaches the target in all cases (settles in the 2 % band)",
                "; ".join(nums), held))

    # 2. response time grows with T (rise time 10-90 % per axis, and settling time).
    def mono(vals, increasing=True):
        if any(v is None for v in vals):
            return False
        return all((b > a) if increasing else (b < a) for a, b in zip(vals, vals[1:]))

    nums, held = [], True
    for a, *_ in AXES:
        r = [ax(s, a, "rise_time_s") for _, (s, _) in sweep]
        held &= mono(r)
        nums.append(f"{a} rise " + " / ".join(fmt(v) for v in r) + " s")
    st = [max((ax(s, a, "settling_time_s") or float("inf")) for a, *_ in AXES)
          for _, (s, _) in sweep]
    nums.append("overall settling " + " / ".join(fmt(v) for v in st) + " s")
    out.append(("Response time grows with T (rise time per axis, T = 7.5 / 9 / 11 s)",
                "; ".join(nums), held))

    # 3. north overshoot shrinks as T grows.
    ov = [ax(s, "north", "overshoot") for _, (s, _) in sweep]
    out.append(("North overshoot shrinks as T grows",
                "north overshoot " + " / ".join(fmt(v, 2) for v in ov) + " m (T = 7.5 / 9 / 11 s)",
                mono(ov, increasing=False)))

    # 4. condition 1 slower and with more north overshoot than condition 2.
    s1, s2 = cond[1][0], cond[2][0]
    st1 = max((ax(s1, a, "settling_time_s") or float("inf")) for a, *_ in AXES)
    st2 = max((ax(s2, a, "settling_time_s") or float("inf")) for a, *_ in AXES)
    o1, o2 = ax(s1, "north", "overshoot"), ax(s2, "north", "overshoot")
    out.append(("Condition 1 gives a longer response than condition 2",
                f"overall settling {fmt(st1)} s (c1) vs {fmt(st2)} s (c2)", st1 > st2))
    out.append(("Condition 1 gives a larger north overshoot than condition 2",
                f"north overshoot {o1:.2f} m (c1) vs {o2:.2f} m (c2)", o1 > o2))

    # 5. thrusts reach their limits in condition 1; north reached before east.
    th = s1["thrust"]
    pr = [th[k]["peak_ratio"] for k in ("surge", "sway", "yaw")]
    sf = [th[k]["saturated_fraction"] for k in ("surge", "sway", "yaw")]
    out.append(("In condition 1 the thrusts reach their limits",
                "peak abs(tau) / limit surge %.3f, sway %.3f, yaw %.3f; time at the limit %.0f %% / "
                "%.0f %% / %.0f %%" % (pr[0], pr[1], pr[2], 100 * sf[0], 100 * sf[1], 100 * sf[2]),
                all(p >= 0.999 for p in pr)))
    t90n, t90e = ax(s1, "north", "t90_s"), ax(s1, "east", "t90_s")
    out.append(("In condition 1 north is reached before east (surge limit larger)",
                f"90 % reached at {fmt(t90n)} s (north) vs {fmt(t90e)} s (east)",
                t90n is not None and (t90e is None or t90n < t90e)))

    # 6. thrust commands smooth (no chattering): largest per-step change of each channel below
    # 25 % of its limit in every run and total variation below 20 limit-spans (a chattering
    # channel reverses at the limit: ~2 limits per reversal).
    nums, held = [], True
    for lab, (s, _) in allruns:
        mx = max(s["thrust"][k]["max_step_change_ratio"] for k in ("surge", "sway", "yaw"))
        tv = max(s["thrust"][k]["total_variation_ratio"] for k in ("surge", "sway", "yaw"))
        held &= mx < 0.25 and tv < 20.0
        nums.append(f"{lab}: max step {100 * mx:.1f} % of limit, TV {tv:.1f} limits")
    out.append(("Thrust commands are continuous and smooth (criterion: largest 0.1 s change "
                "< 25 % of the limit and total variation < 20 limits per channel)",
                "; ".join(nums), held))
    return out


def main():
    out = sys.argv[1]
    runs_dir = os.path.join(out, "runs")
    fig_dir = os.path.join(out, "figures")
    os.makedirs(fig_dir, exist_ok=True)
    backends = sorted(os.listdir(runs_dir)) if os.path.isdir(runs_dir) else []
    backends.sort(key=lambda b: 0 if b == "dpnode" else 1)
    md = ["# Paper study (Wang et al. 2016, Sec. 5): SIL results", ""]
    md.append("Generated by `sim_host/scripts/run_paper_study.sh` (dp-sim + "
              "`sim_host/scripts/paper_figures.py`). Metric definitions: "
              "`sim_host/scenarios/README.md`. Backends: `dpnode` = the firmware's DpNode "
              "(estimator, modes, NMPC, allocation; the code dpfw runs) against the plant as CAN "
              "nodes on memory buses; `core` = the firmware controller and allocator called "
              "directly on the plant's truth (oracle estimate).")
    md.append("")
    all_claims = {}
    for b in backends:
        def run(ctl, scen, b=b):
            return load_run(os.path.join(runs_dir, b, ctl, scen))

        def paper(scen, b=b):
            return run("nmpc_paper", scen, b)

        tag = b
        # Figures (paper law).
        sweep = [(paper(n), T) for n, T in T_SWEEP]
        if all(r is not None for r, _ in sweep):
            for (r, T), fig in zip(sweep, (2, 3, 4)):
                axis_plot([r], [f"T = {T:g} s"],
                          f"Fig. {fig}: paper law, T = {T:g} s, condition 1 [{tag}]",
                          os.path.join(fig_dir, f"{tag}_fig{fig}_T{T:g}_condition1.png"))
            axis_plot([r for r, _ in sweep], [f"T = {T:g} s" for _, T in sweep],
                      f"Figs. 2-4: T sweep, condition 1 [{tag}]",
                      os.path.join(fig_dir, f"{tag}_fig2-4_T_sweep.png"))
        conds = [(paper(n), c) for n, c in CONDITIONS]
        if all(r is not None for r, _ in conds):
            for (r, c), fig in zip(conds, (5, 6)):
                axis_plot([r], [f"condition {c}"],
                          f"Fig. {fig}: paper law, T = 9 s, condition {c} [{tag}]",
                          os.path.join(fig_dir, f"{tag}_fig{fig}_condition{c}.png"))
            for (r, c), fig in zip(conds, (7, 8)):
                force_plot(r, f"Fig. {fig}: thrust, T = 9 s, condition {c} [{tag}]",
                           os.path.join(fig_dir, f"{tag}_fig{fig}_thrust_condition{c}.png"))
            track_plot([r for r, _ in conds] + [r for r, _ in sweep if r is not None],
                       [f"condition {c}, T = 9 s" for _, c in conds] +
                       [f"condition 1, T = {T:g} s" for _, T in sweep],
                       f"North-east track, paper law [{tag}]",
                       os.path.join(fig_dir, f"{tag}_track.png"))

        # Table of every run.
        md += [f"## Backend `{b}`", "", "### Every run", ""]
        md.append("| scenario | controller | rise N/E/psi (s) | settle N/E/psi (s) | overshoot N (m) "
                  "/ E (m) / psi (deg) | final error N/E/psi | peak/limit X/Y/N | saturated "
                  "(any, %) | estimate error max (m) | dead reckoning (%) | wall (s) |")
        md.append("|---|---|---|---|---|---|---|---|---|---|---|")
        for ctl, _ in CONTROLLERS:
            d = os.path.join(runs_dir, b, ctl)
            if not os.path.isdir(d):
                continue
            order = [n for n, _ in T_SWEEP] + ["paper_T9_condition2"]
            for scen in sorted(os.listdir(d), key=lambda n: order.index(n) if n in order else 99):
                r = run(ctl, scen)
                if r is None:
                    continue
                s = r[0]
                a = s["axes"]
                th = s["thrust"]
                ee = s.get("estimate_error", {}).get("max_position_m")
                dr = s.get("node_states", {}).get("dead_reckoning_fraction")
                md.append("| %s | %s | %s | %s | %s | %s | %s | %.0f | %s | %s | %.1f |" % (
                    scen, ctl,
                    " / ".join(fmt(a[x]["rise_time_s"]) for x, *_ in AXES),
                    " / ".join(fmt(a[x]["settling_time_s"]) for x, *_ in AXES),
                    " / ".join(fmt(a[x]["overshoot"], 2) for x, *_ in AXES),
                    " / ".join(fmt(a[x]["final_error"], 2) for x, *_ in AXES),
                    " / ".join(fmt(th[k]["peak_ratio"], 2) for k in ("surge", "sway", "yaw")),
                    100 * th["saturated_fraction_any"], fmt(ee, 2),
                    fmt(None if dr is None else 100 * dr, 0), s["wall_time_s"]))
        md.append("")

        # Claims.
        cl = claims(paper)
        all_claims[b] = cl
        md += ["### The paper's claims (paper law, measured)", "",
               "| claim | measured | verdict |", "|---|---|---|"]
        for c, nums, held in cl:
            v = "n/a" if held is None else ("HELD" if held else "NOT HELD")
            md.append(f"| {c} | {nums} | **{v}** |")
        md.append("")

        # Comparison.
        for scen in ("paper_T9_condition1", "paper_T9_condition2"):
            rows = [(ctl, lab, run(ctl, scen)) for ctl, lab in CONTROLLERS]
            rows = [r for r in rows if r[2] is not None]
            if len(rows) < 2:
                continue
            s0 = rows[0][2][0]
            md += [f"### Comparison, {scen} (one run each)", "",
                   "Closed-loop cost: " + s0["cost"]["definition"] + ". Thrust energy: "
                   + s0["thrust"]["energy_definition"] + ". Settling: the slowest axis. Compute "
                   "time: wall-clock controller step per 0.1 s period.", "",
                   "| controller | cost J (m^2 s) | J / J(IPOPT long horizon) | IAE N (m s) | "
                   "IAE E (m s) | IAE psi (deg s) | settling (s) | thrust energy (s) | compute "
                   "median (us) | compute p99 (us) | IPOPT median / median |",
                   "|---|---|---|---|---|---|---|---|---|---|---|"]
            peer = dict((c, r) for c, _, r in rows).get("ipopt_long_horizon")
            for ctl, lab, (s, _) in rows:
                a = s["axes"]
                st = [a[x]["settling_time_s"] for x, *_ in AXES]
                stv = None if any(v is None for v in st) else max(st)
                ratio = ("%.2f" % (s["cost"]["value_m2s"] / peer[0]["cost"]["value_m2s"])
                         if peer else "-")
                med = s["compute_time_us"]["median"]
                speed = ("%.0f" % (peer[0]["compute_time_us"]["median"] / med)
                         if peer and med > 0 else "-")
                md.append("| %s | %.4g | %s | %.0f | %.0f | %.0f | %s | %.1f | %.2f | %.2f | %s |" % (
                    lab, s["cost"]["value_m2s"], ratio, a["north"]["iae"], a["east"]["iae"],
                    a["heading"]["iae"], fmt(stv), s["thrust"]["energy_normalised_s"],
                    med, s["compute_time_us"]["p99"], speed))
            md.append("")
            notes = [(ctl, n) for ctl, _, (s, _) in rows for n in s.get("notes", [])]
            for ctl, n in notes:
                md.append(f"- {ctl}: {n}")
            md.append("")
        figs = sorted(f for f in os.listdir(fig_dir) if f.startswith(tag + "_"))
        md += ["### Figures", ""] + [f"![{f}](figures/{f})" for f in figs] + [""]

    with open(os.path.join(out, "summary.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    for b, cl in all_claims.items():
        print(f"\nThe paper's claims, backend {b} (paper law):")
        for c, nums, held in cl:
            v = "n/a" if held is None else ("HELD" if held else "NOT HELD")
            print(f"  [{v}] {c}\n      {nums}")


if __name__ == "__main__":
    main()

#!/usr/bin/env bash
# The main job: the paper's Section 5 DP study (Wang et al. 2016), the firmware against the
# 6-DOF plant in lock-step SIL, with figures, a summary table, the paper's claims checked and a
# controller comparison.
#
#   bash sim_host/scripts/run_paper_study.sh [OUT_DIR]      (default build/paper-study)
#
# Steps: toolchain/setup-host.sh (Debian packages), configure the host preset, build dp-sim
# only, run every scenario of sim_host/scenarios/paper/ with each controller on both SIL
# backends (dpnode: the firmware DpNode over memory buses; core: controller + allocator called
# directly on the plant's truth), then sim_host/scripts/paper_figures.py (Debian's
# /usr/bin/python3) writes OUT_DIR/figures/*.png and OUT_DIR/summary.md and prints the claims;
# then dp-capability writes the Level 1 capability and the intact Level 3 polar (the firmware
# cycle in the loop, 36 directions) of both vessels to OUT_DIR/capability/<vessel>/ (summary.md,
# level3_summary.md, CSVs, capability_level1.png and capability_level3.png by
# sim_host/scripts/capability_plot.py; about 1 min per vessel on 2 cores). CAPABILITY_CASES
# (default "intact"; "all": every failure case, about 10 min per vessel) sets the Level 3 cases.
# Environment: JOBS (parallel dp-sim runs, default 2), BACKENDS (default "dpnode core"),
# IPOPT_BACKENDS (backends the IPOPT peer runs on, default "core": the comparison isolates the
# control law on the plant's truth; "dpnode core" adds the four IPOPT runs behind the observer,
# about 9 min each on a loaded 2-core machine),
# CONTROLLERS (default all five), SKIP_SETUP=1 (skip setup-host.sh), BUILD_DIR (default
# build/host).
# Duration on the 2-core machine (shared, measured): the 28 runs about 10 minutes (the 20
# analytic-law and PID runs ~1 s each, the 8 IPOPT runs 2-3 min each, 2 in parallel), figures
# ~20 s; plus set-up and the dp-sim build (minutes from a fresh clone, seconds when built).
# The script prints the measured total at the end.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)
out=${1:-build/paper-study}
build=${BUILD_DIR:-build/host}
jobs=${JOBS:-2}
backends=${BACKENDS:-"dpnode core"}
controllers=${CONTROLLERS:-"nmpc_paper default nmpc_constrained pid ipopt_paper_cost ipopt_long_horizon"}
# The IPOPT peer is the slow part (tens of ms per 0.1 s control step, more behind the observer:
# measured median 119 ms, 540 s for one 400 s dpnode run on a loaded machine).
ipopt_backends=${IPOPT_BACKENDS:-"core"}
t0=$(date +%s)

if [[ "${SKIP_SETUP:-0}" != 1 ]]; then
  echo "== set-up (toolchain/setup-host.sh)"
  toolchain/setup-host.sh
fi
echo "== configure and build dp-sim ($build)"
if [[ "$build" == build/host ]]; then
  cmake --preset host >/dev/null
else
  cmake --preset host -B "$build" >/dev/null
fi
cmake --build "$build" --target dp-sim dp-capability -j "$(nproc)"
dpsim="$root/$build/sim_host/sil/dp-sim"
dpcap="$root/$build/sim_host/capability/dp-capability"

mkdir -p "$out"
rm -rf "$out/runs" "$out/figures"
scen_dir=sim_host/scenarios/paper
paper_set=(paper_T7.5_condition1 paper_T9_condition1 paper_T11_condition1 paper_T9_condition2)
compare_set=(paper_T9_condition1 paper_T9_condition2)

# The run list: backend controller scenario.
list="$out/runs.txt"
: >"$list"
for b in $backends; do
  for c in $controllers; do
    if [[ "$c" == ipopt_* && " $ipopt_backends " != *" $b "* ]]; then continue; fi
    if [[ "$c" == nmpc_paper ]]; then set_=("${paper_set[@]}"); else set_=("${compare_set[@]}"); fi
    for s in "${set_[@]}"; do echo "$b $c $s" >>"$list"; done
  done
done
total=$(wc -l <"$list")
echo "== $total runs ($jobs in parallel) -> $out/runs/<backend>/<controller>/<scenario>/"

run_one() {  # backend controller scenario
  local b=$1 c=$2 s=$3 d="$OUT/runs/$1/$2/$3"
  mkdir -p "$d"
  local t=$(date +%s)
  # The paper's scenarios give the raw step (the NMPC figures). Fossen's PID is designed behind a
  # reference model and, having no filter of its own, runs behind the firmware's one.
  local extra=()
  if [[ "$c" == pid ]]; then extra=(--set 'setpoint.mode="reference_model"'); fi
  if "$DPSIM" "$SCEN/$s.toml" --out "$d" --controller "$c" --backend "$b" --quiet "${extra[@]}" \
      >"$d/dp-sim.log" 2>&1; then
    echo "  done  $b / $c / $s ($(( $(date +%s) - t )) s)"
  else
    echo "  FAILED $b / $c / $s (see $d/dp-sim.log): $(tail -1 "$d/dp-sim.log")"
  fi
}
export -f run_one
export OUT="$out" DPSIM="$dpsim" SCEN="$scen_dir"
xargs -P "$jobs" -L 1 bash -c 'run_one "$@"' _ <"$list"

echo "== figures and summary (/usr/bin/python3)"
/usr/bin/python3 sim_host/scripts/paper_figures.py "$out"
echo "== capability (DNV-ST-0111 Level 1 and Level 3, both vessels: sim_host/capability/README.md)"
cap_cases=()
[[ ${CAPABILITY_CASES:-intact} == all ]] || cap_cases=(--case "${CAPABILITY_CASES:-intact}")
cap_failed=0
for v in paper_ship_76m mss_supply_82m; do
  "$dpcap" level1 "sim_host/capability/studies/$v.toml" --out "$out/capability/$v" --quiet \
      || cap_failed=1
  "$dpcap" local "sim_host/capability/studies/$v.toml" --out "$out/capability/$v" \
      --jobs "$jobs" --quiet "${cap_cases[@]}" | sed 's/^/  /' || cap_failed=1
  /usr/bin/python3 sim_host/scripts/capability_plot.py "$out/capability/$v" \
      --title "$v" >/dev/null || cap_failed=1
  echo "  $v: $out/capability/$v/summary.md, level3_summary.md, capability_level1.png, capability_level3.png"
done
missing=0
while read -r b c s; do
  [[ -f "$out/runs/$b/$c/$s/summary.json" ]] || missing=$((missing + 1))
done <"$list"
elapsed=$(( $(date +%s) - t0 ))
echo
echo "paper study: $((total - missing)) of $total runs written in ${elapsed} s"
echo "  summary: $out/summary.md"
echo "  figures: $out/figures/"
[[ $missing -eq 0 ]] || { echo "paper study: $missing runs FAILED (see their dp-sim.log)"; exit 1; }
[[ $cap_failed -eq 0 ]] || { echo "paper study: the capability analysis FAILED (see above)"; exit 1; }

#!/usr/bin/env bash
# run_time_scale.sh -- time-scale honesty (issue 7): the paper move at --time-scale K (dpfw and
# dp-plant-node on the same ScaledClock(K) of the guest's virtual clock) against the same move
# at K = 1; asserts that neither run overran or slipped (dpfw, dp-plant-node) and that the
# trajectories agree (compare_runs.py, aligned at the setpoint).
#
#   run_time_scale.sh BUILD_DIR OUT_DIR [--k K] [--duration-s S] [--reference DIR]
#
# --reference DIR: an existing K = 1 paper_move run (CTest: the fixture of
# hil.closed_loop_paper_move, 500 s) instead of a new K = 1 run; the comparison covers the
# time both runs have after the setpoint. Default K 10 (README.md: the largest factor measured
# with no overrun or slip and p99 lateness <= 5 % of the period; CTest passes K 5, which has
# twice the room for a rare wake-up), S 500. Tolerances
# (README.md): TOL_POS_M / TOL_HEAD_DEG over the whole run, tighter from 300 s after the
# setpoint (the hold).
set -uo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)
BUILD=$(cd "${1:?usage: run_time_scale.sh BUILD_DIR OUT_DIR [--k K] [--duration-s S] [--reference DIR]}" && pwd -P)
OUT=${2:?usage: run_time_scale.sh BUILD_DIR OUT_DIR [--k K] [--duration-s S] [--reference DIR]}
shift 2
K=10
DURATION=500
REF=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --k) K=$2; shift 2 ;;
    --duration-s) DURATION=$2; shift 2 ;;
    --reference) REF=$2; shift 2 ;;
    *) echo "run_time_scale.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
mkdir -p "$OUT"
start=$(date +%s)
if [[ -z $REF ]]; then
  REF=$OUT/k1
  bash "$HERE/run_closed_loop.sh" "$BUILD" "$REF" --case paper_move --time-scale 1 \
    --duration-s "$DURATION" --no-check || exit 1
fi
bash "$HERE/run_closed_loop.sh" "$BUILD" "$OUT/k$K" --case paper_move --time-scale "$K" \
  --duration-s "$DURATION" --no-check || exit 1
/usr/bin/python3 "$HERE/compare_runs.py" "$REF" "$OUT/k$K" --label-a "K=1" --label-b "K=$K" \
  --north 100 --east 100 --heading-deg 30 --tol-pos-m 1.5 --tol-head-deg 1.0 \
  --after-s 300 --tol-pos-after-m 0.5 --tol-head-after-deg 0.5 --require-timing
rc=$?
echo "run_time_scale.sh: exit $rc, $(( $(date +%s) - start )) s wall"
exit $rc

#!/usr/bin/env bash
# run_paper_move.sh -- closed-loop HIL test 1 of issue 7: the paper's move from (0, 0, 0 deg) to
# (100 m, 100 m, 30 deg) in environment condition 2 (NMPC T = 9 s, dpfw's default
# configuration), dpfw and dp-plant-node as separate processes on vcan0/vcan1 through
# tests/hil/run_with_vcan.sh, accelerated with --time-scale; then the host-side checks
# (check_closed_loop.py under /usr/bin/python3): target held within 1 m and 1 deg over the last
# 100 s, every bus frame decoded by python3-canmatrix from the committed DBC and matched against
# the logs, bus load per bus.
#
#   run_paper_move.sh BUILD_DIR [OUT_DIR] [--time-scale K] [--move-s S] [--mode auto|host|vm]
#                     [--clock virtual|real]
#
# --clock (VM mode): virtual (default) = the guest's deterministic instruction-counted clock
# (run_with_vcan.sh --clock virtual); real = the guest follows the host's clock.
#
# Environment: DP_HIL_GNSS_HZ (default 10: the firmware's estimator is tuned for 10 Hz fixes;
# the plant's sensor file has 1 Hz receivers).
set -uo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)
REPO=$(cd "$HERE/../../.." && pwd -P)
BUILD=$(cd "${1:?usage: run_paper_move.sh BUILD_DIR [OUT_DIR] [--time-scale K] [--move-s S]}" && pwd -P)
shift
OUT=""
if [[ $# -gt 0 && $1 != --* ]]; then OUT=$1; shift; fi
K=10
MOVE_S=600
MODE=auto
CLOCK=virtual
while [[ $# -gt 0 ]]; do
  case $1 in
    --time-scale) K=$2; shift 2 ;;
    --move-s) MOVE_S=$2; shift 2 ;;
    --mode) MODE=$2; shift 2 ;;
    --clock) CLOCK=$2; shift 2 ;;
    *) echo "run_paper_move.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[[ -z $OUT ]] && OUT=$(mktemp -d "${TMPDIR:-/tmp}/dp-hil-paper-move.XXXXXX")
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd -P)

PLANT=$BUILD/sim_host/can_node/dp-plant-node
DPFW=$BUILD/firmware/programs/dpfw
DPCTL=$BUILD/firmware/programs/dpctl
for b in "$PLANT" "$DPFW" "$DPCTL"; do
  [[ -x $b ]] || { echo "run_paper_move.sh: missing $b (build it first)" >&2; exit 2; }
done
SCENARIO=$REPO/sim_host/data/scenarios/paper_condition2_calm.toml

echo "run_paper_move.sh: clock $CLOCK, time scale $K, $MOVE_S s after the setpoint, logs in $OUT"
start=$(date +%s)
"$REPO/tests/hil/run_with_vcan.sh" --mode "$MODE" --clock "$CLOCK" --timeout 1800 --share "$REPO" --share "$OUT" \
  --share "$BUILD" --libs-for "$DPFW" --libs-for "$DPCTL" -- \
  bash "$HERE/paper_move_guest.sh" "$PLANT" "$DPFW" "$DPCTL" "$SCENARIO" "$OUT" "$K" "$MOVE_S" \
  "${DP_HIL_GNSS_HZ:-10}"
rc=$?
echo "run_paper_move.sh: closed-loop run exit $rc after $(( $(date +%s) - start )) s wall"
[[ $rc -eq 0 ]] || exit 1
/usr/bin/python3 "$HERE/check_closed_loop.py" "$OUT" "$REPO/firmware/protocol/dp_can.dbc" \
  --north 100 --east 100 --heading-deg 30 --tol-m 1.0 --tol-deg 1.0 --hold-s 100
rc=$?
echo "run_paper_move.sh: checks exit $rc, total $(( $(date +%s) - start )) s wall"
exit $rc

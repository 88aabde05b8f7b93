#!/usr/bin/env bash
# run_closed_loop.sh -- the closed-loop HIL runs of issue 7: dpfw (default configuration: NMPC
# T = 9 s, observer, allocation, reference model) and dp-plant-node as separate processes on
# vcan0/vcan1 through tests/hil/run_with_vcan.sh (closed_loop_guest.sh), accelerated with
# --time-scale; then the case's host-side checks under /usr/bin/python3.
#
#   run_closed_loop.sh BUILD_DIR [OUT_DIR] --case paper_move|station_keeping|faults|bus_faults|hang|restart|pair|second_vessel
#                      [--time-scale K]
#                      [--duration-s S] [--mode auto|host|vm] [--clock virtual|real]
#                      [--gnss-hz HZ|file] [--no-check]
#
# Cases:
#   paper_move       test 1: condition 2 (sim_host/data/scenarios/paper_condition2_calm.toml),
#                    engage at the estimate, 10 s later setpoint (100 m, 100 m, 30 deg), then S
#                    (default 600) simulated seconds; check_closed_loop.py: target held within
#                    1 m and 1 deg over the last 100 s, canmatrix decoding, bus load.
#   station_keeping  test 2: condition 1 (sim_host/scenarios/paper/environment/condition1.toml),
#                    engage at the estimate (0, 0, 0 deg), hold S (default 1380) simulated
#                    seconds, judged from 180 s on; check_station_keeping.py: errors, thrust
#                    utilisation, timing.
#   faults           issue 13: the failure sequence of sim_host/scenarios/faults/hil/ in
#                    condition 2; check_faults.py.
#   bus_faults       issue 13: the bus faults of sim_host/scenarios/faults/hil/bus_sequence.toml
#                    (loss, delay and reordering, corruption, a babbler, interfaces down) on the
#                    VM's vcan, station keeping in condition 2; check_bus_faults.py.
#   hang             issue 13: condition 2, dpfw stopped (SIGSTOP) 60 s after the engage and
#                    continued 10 s later; check_hang.py: the drives ramped to zero on their
#                    command timeout, DP resumed, position and heading kept.
#   restart          issue 13: condition 2, dpfw killed (SIGKILL) 60 s after the engage and
#                    started again 3 s later with the same --state-file, a thruster that drove
#                    off before (restart_sequence.toml) latched; check_restart.py: DP resumed at
#                    the held setpoint, the latch kept, position and heading kept.
#   second_vessel    issue 14: the MSS supply vessel (82.8 m) with its own package
#                    (firmware/config/vessels/mss_supply_82m, given to dpfw and dp-plant-node with
#                    --vessel) and plant, condition 2: engage, then setpoint (100 m, 100 m,
#                    30 deg) as paper_move; check_closed_loop.py: held within 1 m and 1 deg.
# --duration-s S: simulated seconds after the setpoint (paper_move, second_vessel) or the engage.
# --gnss-hz: dp-plant-node --gnss-rate-hz (default $DP_HIL_GNSS_HZ or 10, the NMEA 2000 rate the
#   estimator is tuned for; "file" keeps the plant's sensor file, 1 Hz receivers).
# --no-check: run only (the time-scale test compares two runs itself).
# --clock (VM mode): virtual (default) = the guest's deterministic instruction-counted clock;
#   real = the guest follows the host's clock.
set -uo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)
REPO=$(cd "$HERE/../../.." && pwd -P)
BUILD=$(cd "${1:?usage: run_closed_loop.sh BUILD_DIR [OUT_DIR] --case CASE [options]}" && pwd -P)
shift
OUT=""
if [[ $# -gt 0 && $1 != --* ]]; then OUT=$1; shift; fi
CASE=""
FAULTS=""
RESTART=()
HANG=()
PAIR=()
ATTACKS=()
HARNESS=()
VESSEL=()
K=10
DURATION=""
MODE=auto
CLOCK=virtual
GNSS_HZ=${DP_HIL_GNSS_HZ:-10}
CHECK=1
while [[ $# -gt 0 ]]; do
  case $1 in
    --case) CASE=$2; shift 2 ;;
    --time-scale) K=$2; shift 2 ;;
    --duration-s|--move-s) DURATION=$2; shift 2 ;;
    --mode) MODE=$2; shift 2 ;;
    --clock) CLOCK=$2; shift 2 ;;
    --gnss-hz) GNSS_HZ=$2; shift 2 ;;
    --no-check) CHECK=0; shift ;;
    *) echo "run_closed_loop.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
case $CASE in
  paper_move)
    SCENARIO=$REPO/sim_host/data/scenarios/paper_condition2_calm.toml
    SETPOINT=(100 100 30)
    DURATION=${DURATION:-600} ;;
  station_keeping)
    SCENARIO=$REPO/sim_host/scenarios/paper/environment/condition1.toml
    SETPOINT=()
    DURATION=${DURATION:-1380} ;;
  faults)
    # Issue 13: four single failures in one boot (dp-plant-node --faults), station keeping in
    # condition 2 (condition 1's fault-free heading already exceeds the 3 deg criterion).
    SCENARIO=$REPO/sim_host/scenarios/paper/environment/condition2.toml
    FAULTS=$REPO/sim_host/scenarios/faults/hil/hil_sequence.toml
    SETPOINT=()
    DURATION=${DURATION:-540} ;;
  bus_faults)
    SCENARIO=$REPO/sim_host/scenarios/paper/environment/condition2.toml
    FAULTS=$REPO/sim_host/scenarios/faults/hil/bus_sequence.toml
    # Frames reach the receivers through the interface's qdisc, where netem acts (run_with_vcan.sh).
    HARNESS=(--vcan-echo)
    SETPOINT=()
    DURATION=${DURATION:-600} ;;
  hang)
    SCENARIO=$REPO/sim_host/scenarios/paper/environment/condition2.toml
    HANG=(--hang 60 10)
    SETPOINT=()
    DURATION=${DURATION:-180} ;;
  restart)
    SCENARIO=$REPO/sim_host/scenarios/paper/environment/condition2.toml
    RESTART=(--restart 60 3)
    FAULTS=$REPO/sim_host/scenarios/faults/hil/restart_sequence.toml
    SETPOINT=()
    DURATION=${DURATION:-180} ;;
  pair)
    # Issue 13: a redundant pair of dpfw on the same buses (closed_loop_guest.sh --pair): the
    # active one killed, restarted, then the other one hung, then the active one's own sensor
    # interface down; check_pair.py.
    SCENARIO=$REPO/sim_host/scenarios/paper/environment/condition2.toml
    PAIR=(--pair)
    SETPOINT=()
    DURATION=${DURATION:-210} ;;
  second_vessel)
    SCENARIO=$REPO/sim_host/scenarios/mss_supply/environment/condition2.toml
    VESSEL=(--vessel "$REPO/firmware/config/vessels/mss_supply_82m")
    SETPOINT=(100 100 30)
    DURATION=${DURATION:-600} ;;
  attacks)
    # Issue 16: dp-rogue's attacks on the authenticated bus while dpfw holds station in
    # condition 2 (closed_loop_guest.sh --attacks); checked by check_attacks.py.
    SCENARIO=$REPO/sim_host/scenarios/paper/environment/condition2.toml
    ATTACKS=(--attacks "$OUT/bin/dp-rogue")
    SETPOINT=()
    DURATION=${DURATION:-20} ;;  # after the attacks (about 140 s of them)
  *) echo "run_closed_loop.sh: --case paper_move|station_keeping|faults|bus_faults|hang|restart|pair|second_vessel|attacks required" >&2; exit 2 ;;
esac
[[ -z $OUT ]] && OUT=$(mktemp -d "${TMPDIR:-/tmp}/dp-hil-$CASE.XXXXXX")
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd -P)

PLANT=$BUILD/sim_host/can_node/dp-plant-node
DPFW=$BUILD/firmware/programs/dpfw
DPCTL=$BUILD/firmware/programs/dpctl
KEYGEN=$BUILD/firmware/programs/dpfw-keygen  # the run's bus keys (issue 16)
for b in "$PLANT" "$DPFW" "$DPCTL" "$KEYGEN"; do
  [[ -x $b ]] || { echo "run_closed_loop.sh: missing $b (build it first)" >&2; exit 2; }
done

# The guest copies the programs into its RAM (closed_loop_guest.sh): give it copies without
# the debug sections (dpfw 52 MB -> 0.4 MB, dp-plant-node 57 MB -> 1 MB).
mkdir -p "$OUT/bin"
ROGUE=$BUILD/tests/hil/security/dp-rogue
[[ ${#ATTACKS[@]} -gt 0 ]] && { [[ -x $ROGUE ]] || { echo "run_closed_loop.sh: $ROGUE not built" >&2; exit 1; }; }
for b in "$PLANT" "$DPFW" "$DPCTL" "$KEYGEN" $([[ ${#ATTACKS[@]} -gt 0 ]] && echo "$ROGUE"); do
  strip --strip-debug -o "$OUT/bin/$(basename "$b")" "$b" || cp "$b" "$OUT/bin/"
done

echo "run_closed_loop.sh: case $CASE, clock $CLOCK, time scale $K, $DURATION s, GNSS $GNSS_HZ Hz, logs in $OUT"
start=$(date +%s)
"$REPO/tests/hil/run_with_vcan.sh" --mode "$MODE" --clock "$CLOCK" "${HARNESS[@]}" --timeout 1800 --share "$REPO" --share "$OUT" \
  --share "$BUILD" --libs-for "$DPFW" --libs-for "$DPCTL" -- \
  bash "$HERE/closed_loop_guest.sh" ${FAULTS:+--faults "$FAULTS"} "${RESTART[@]}" "${HANG[@]}" "${PAIR[@]}" "${ATTACKS[@]}" "${VESSEL[@]}" "$OUT/bin/dp-plant-node" "$OUT/bin/dpfw" "$OUT/bin/dpctl" "$SCENARIO" "$OUT" "$K" "$DURATION" \
  "$GNSS_HZ" "${SETPOINT[@]}"
rc=$?
wall=$(( $(date +%s) - start ))
echo "run_closed_loop.sh: closed-loop run exit $rc after $wall s wall"
echo "$wall" >"$OUT/wall_s"
[[ $rc -eq 0 ]] || exit 1
[[ $CHECK -eq 1 ]] || exit 0
case $CASE in
  paper_move|second_vessel)
    /usr/bin/python3 "$HERE/check_closed_loop.py" "$OUT" "$REPO/firmware/protocol/dp_can.dbc" \
      --north 100 --east 100 --heading-deg 30 --tol-m 1.0 --tol-deg 1.0 --hold-s 100 ;;
  station_keeping)
    # Asserted: issue 12's condition-1 goals that the default meets (force variation <= 5 limits
    # per 100 s per axis, no alarm edge after start-up but a held saturation, low-frequency
    # position 0.5 m RMS and 2 m max), judged from 180 s after the engage as the SIL sets are,
    # and regression bounds on the total motion: the figures measured on 2026-12-21 with the
    # plant's two-time-scale loads (K = 1, virtual clock, 180-1380 s after the engage: 0.686 m
    # RMS, 2.491 m max, heading 0.606 / 2.835 deg RMS / max; low-frequency 0.433 m / 1.536 m,
    # 0.365 / 1.468 deg) plus about 25 %. The LF heading max is asserted too (1.468 against 1.5
    # deg: met by 2 %, and two runs, 4b7ed54 here and in CI's fresh clone, agreed to 0.001 deg);
    # the LF heading RMS goal is printed as a GOAL line (NOT MET,
    # sim_host/scenarios/station_keeping/README.md).
    /usr/bin/python3 "$HERE/check_station_keeping.py" "$OUT" --hold-s "$DURATION" \
      --start-up-s 180 --alarm-from-s 180 --assert-goal pos_rms --assert-goal pos_max \
      --assert-goal head_max \
      --max-pos-rms-m 0.85 --max-pos-max-m 3.1 --max-head-rms-deg 0.75 --max-head-max-deg 3.6 \
      --max-tv-limits-per-100s 5.0 ;;
  faults)
    /usr/bin/python3 "$HERE/check_faults.py" "$OUT" "$FAULTS" --hold-s "$DURATION" ;;
  bus_faults)
    /usr/bin/python3 "$HERE/check_bus_faults.py" "$OUT" "$FAULTS" --hold-s "$DURATION" ;;
  attacks)
    /usr/bin/python3 "$HERE/check_attacks.py" "$OUT" ;;
  hang)
    /usr/bin/python3 "$HERE/check_hang.py" "$OUT" --hold-s "$DURATION" --hang-at "${HANG[1]}" \
      --gap "${HANG[2]}" ;;
  pair)
    /usr/bin/python3 "$HERE/check_pair.py" "$OUT" --hold-s "$DURATION" ;;
  restart)
    /usr/bin/python3 "$HERE/check_restart.py" "$OUT" --hold-s "$DURATION" \
      --restart-at "${RESTART[1]}" --gap "${RESTART[2]}" --latched stern_tunnel_1 ;;
esac
rc=$?
echo "run_closed_loop.sh: checks exit $rc, total $(( $(date +%s) - start )) s wall"
exit $rc

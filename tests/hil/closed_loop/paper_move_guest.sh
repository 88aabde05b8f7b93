#!/bin/bash
# paper_move_guest.sh -- runs inside tests/hil/run_with_vcan.sh (vcan0 = sensor bus, vcan1 =
# control bus): dp-plant-node and dpfw as separate processes with the same --time-scale, dpctl
# engages DP at the present estimate and then sends the paper's setpoint (100 m, 100 m, 30 deg).
# Everything is logged to OUT_DIR (a host directory shared into the VM); the checks run on the
# host afterwards (check_closed_loop.py).
#
#   paper_move_guest.sh PLANT_NODE DPFW DPCTL SCENARIO OUT_DIR TIME_SCALE MOVE_S [GNSS_HZ]
#
# MOVE_S: simulated seconds after the setpoint was accepted; TIME_SCALE and MOVE_S integers.
set -u
plant=$1 dpfw=$2 dpctl=$3 scenario=$4 out=$5 k=$6 move_s=$7 gnss_hz=${8:-10}
mkdir -p "$out"
rm -rf "$out/plant"

# Simulated seconds -> wall seconds (integers; the guest has no awk/bc for sure).
wall() { local ms=$(( $1 * 1000 / k )); printf '%d.%03d' $((ms / 1000)) $((ms % 1000)); }

"$plant" "$scenario" --sensor-if vcan0 --control-if vcan1 --time-scale "$k" --duration-s 0 \
  --log-dir "$out/plant" --record-bus --gnss-rate-hz "$gnss_hz" >"$out/plant.out" 2>&1 &
plant_pid=$!
"$dpfw" --sensor-if vcan0 --control-if vcan1 --time-scale "$k" --duration-s 0 \
  --log-csv "$out/dpfw.csv" --no-realtime >"$out/dpfw.out" 2>&1 &
dpfw_pid=$!

stop_all() {
  kill -TERM "$dpfw_pid" "$plant_pid" 2>/dev/null
  wait "$dpfw_pid"; dpfw_rc=$?
  wait "$plant_pid"; plant_rc=$?
  echo "guest: dpfw exit $dpfw_rc, dp-plant-node exit $plant_rc"
}

# Let the estimator initialise (GNSS, gyros), then engage at the estimate (dpctl waits for it).
sleep "$(wall 5)"
if ! "$dpctl" --if vcan1 --time-scale "$k" --timeout-s 60 engage >"$out/engage.out" 2>&1; then
  echo "guest: dpctl engage failed:"; cat "$out/engage.out"
  stop_all; exit 1
fi
sleep "$(wall 10)"   # 10 s of station keeping at the start point
if ! "$dpctl" --if vcan1 --time-scale "$k" --timeout-s 30 setpoint 100 100 30 \
    >"$out/setpoint.out" 2>&1; then
  echo "guest: dpctl setpoint failed:"; cat "$out/setpoint.out"
  stop_all; exit 1
fi
sleep "$(wall "$move_s")"
"$dpctl" --if vcan1 --time-scale "$k" --timeout-s 10 status >"$out/status.out" 2>&1
stop_all
echo "guest: dp-plant-node output:"; cat "$out/plant.out"
echo "guest: dpfw output (tail):"; tail -n 40 "$out/dpfw.out"
[ "$dpfw_rc" -eq 0 ] && [ "$plant_rc" -eq 0 ]

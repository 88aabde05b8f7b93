#!/bin/bash
# station_guest.sh -- runs inside tests/hil/run_with_vcan.sh (vcan0 = sensor bus, vcan1 =
# control bus) for the operator station's live test (issue 18): dp-plant-node, dpfw and
# dp-station in real time (time scale 1: a browser on the host operates the page), until the
# host writes DONE_FILE (a 9p share) or MAX_S seconds have passed.
#
#   station_guest.sh PLANT_NODE DPFW DP_STATION SCENARIO FAULTS OUT_DIR USERS PORT DONE_FILE MAX_S
#
# dp-station holds the run's operator key (it is the operator panel: dpfw supervises its
# heartbeat) and listens on 0.0.0.0:PORT (run_with_vcan.sh --forward makes it the host's
# 127.0.0.1:PORT). Logs (plant/, dpfw.csv, *.out) are copied to OUT_DIR at the end.
set -u
plant_src=$1 dpfw_src=$2 station_src=$3 scenario=$4 faults=$5 out=$6 users=$7 port=$8 done_file=$9
max_s=${10}
repo=$(cd "$(dirname "$0")/../../.." && pwd)
mkdir -p "$out"
rm -rf "$out/plant"
work=/tmp/dp-station-live
rm -rf "$work"
bin=$work/bin log=$work/log
mkdir -p "$bin" "$log"
cp "$plant_src" "$bin/dp-plant-node" && cp "$dpfw_src" "$bin/dpfw" &&
  cp "$(dirname "$dpfw_src")/dpfw-keygen" "$bin/dpfw-keygen" && cp "$station_src" "$bin/dp-station" &&
  cp -r "$repo/firmware/config/vessels/paper_ship_76m" "$work/vessel" && cp "$users" "$work/users" &&
  chmod 600 "$work/users" || { echo "guest: cannot copy the programs into RAM"; exit 1; }
keys=$work/keys
"$bin/dpfw-keygen" --dir "$keys" >/dev/null || { echo "guest: dpfw-keygen failed"; exit 1; }

wait_for() {  # FILE PATTERN: up to 30 s
  local i=0
  while ! grep -q "$2" "$1" 2>/dev/null; do
    i=$((i + 1)); [ "$i" -gt 3000 ] && return 1
    sleep 0.01
  done
}
pids=()
finish() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  rc=0
  for p in "${pids[@]}"; do wait "$p" || rc=1; done
  cp -r "$log/." "$out/" || echo "guest: copying the logs to $out failed"
  echo "guest: dp-station output:"; cat "$out/station.out"
  echo "guest: dpfw output (tail):"; tail -n 20 "$out/dpfw.out"
  rm -rf "$work"
}
fail() { echo "guest: $*"; finish; exit 1; }

"$bin/dp-plant-node" "$scenario" --key-dir "$keys" --vessel "$work/vessel" --sensor-if vcan0 \
  --control-if vcan1 --duration-s 0 --log-dir "$log/plant" --record-bus --gnss-rate-hz 10 \
  --faults "$faults" >"$log/plant.out" 2>&1 &
pids+=($!)
wait_for "$log/plant.out" "^dp-plant-node: .* on vcan0" || fail "dp-plant-node did not start"
"$bin/dpfw" --key-dir "$keys" --vessel "$work/vessel" --sensor-if vcan0 --control-if vcan1 \
  --duration-s 0 --log-csv "$log/dpfw.csv" --state-file "$work/dpfw.state" --no-realtime \
  >"$log/dpfw.out" 2>&1 &
pids+=($!)
wait_for "$log/dpfw.out" "^dpfw: running" || fail "dpfw did not start"
"$bin/dp-station" --vessel "$work/vessel" --if vcan1 --key-dir "$keys" --users "$work/users" \
  --sensor-if vcan0 --listen 0.0.0.0 --port "$port" >"$log/station.out" 2>&1 &
pids+=($!)
wait_for "$log/station.out" "^dp-station: .* http://" || fail "dp-station did not start"
echo "guest: plant, dpfw and dp-station running; the station on port $port"
i=0
while [ ! -e "$done_file" ] && [ "$i" -lt $((max_s * 10)) ]; do
  sleep 0.1; i=$((i + 1))
done
[ -e "$done_file" ] && echo "guest: the host is done after $((i / 10)) s" ||
  echo "guest: no word from the host after $max_s s"
finish
echo "guest: processes exit $rc"
[ "$rc" -eq 0 ]

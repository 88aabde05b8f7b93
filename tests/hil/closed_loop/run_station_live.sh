#!/usr/bin/env bash
# run_station_live.sh -- the operator station on a live bus (issue 18): dpfw, dp-plant-node and
# dp-station in the HIL VM (tests/hil/run_with_vcan.sh, real clock; station_guest.sh), the
# station's port forwarded to the host, and check_station_live.py driving the page in headless
# Chromium on the host: log in, engage, move the setpoint, see the ship move, acknowledge the
# alarm of an injected thruster trip, be refused without login.
#
#   run_station_live.sh BUILD_DIR [OUT_DIR] [--mode auto|host|vm]
set -uo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)
REPO=$(cd "$HERE/../../.." && pwd -P)
BUILD=$(cd "${1:?usage: run_station_live.sh BUILD_DIR [OUT_DIR] [--mode M]}" && pwd -P)
shift
OUT=""
if [[ $# -gt 0 && $1 != --* ]]; then OUT=$1; shift; fi
MODE=auto
while [[ $# -gt 0 ]]; do
  case $1 in
    --mode) MODE=$2; shift 2 ;;
    *) echo "run_station_live.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[[ -z $OUT ]] && OUT=$(mktemp -d "${TMPDIR:-/tmp}/dp-hil-station.XXXXXX")
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd -P)
rm -f "$OUT/host_done"

PLANT=$BUILD/sim_host/can_node/dp-plant-node
DPFW=$BUILD/firmware/programs/dpfw
KEYGEN=$BUILD/firmware/programs/dpfw-keygen
STATION=$BUILD/sim_host/station/dp-station
mkdir -p "$OUT/bin"
for b in "$PLANT" "$DPFW" "$KEYGEN" "$STATION"; do
  [[ -x $b ]] || { echo "run_station_live.sh: missing $b (build it first)" >&2; exit 2; }
  strip --strip-debug -o "$OUT/bin/$(basename "$b")" "$b" || cp "$b" "$OUT/bin/"
done
# The operator's account, made as at install (dp-station passwd); the password only here.
PASSWORD="hil-operator-$(od -An -N6 -tx1 /dev/urandom | tr -d ' \n')"
rm -f "$OUT/users"
printf '%s\n' "$PASSWORD" | "$STATION" passwd --users "$OUT/users" operator >/dev/null ||
  { echo "run_station_live.sh: dp-station passwd failed" >&2; exit 1; }
PORT=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')

SCENARIO=$REPO/sim_host/scenarios/paper/environment/condition2.toml
FAULTS=$REPO/sim_host/scenarios/faults/hil/station_live_sequence.toml
echo "run_station_live.sh: port $PORT, logs in $OUT"
start=$(date +%s)
"$REPO/tests/hil/run_with_vcan.sh" --mode "$MODE" --clock real --timeout 900 --forward "$PORT:$PORT" \
  --share "$REPO" --share "$OUT" --share "$BUILD" --libs-for "$DPFW" --libs-for "$STATION" -- \
  bash "$HERE/station_guest.sh" "$OUT/bin/dp-plant-node" "$OUT/bin/dpfw" "$OUT/bin/dp-station" \
  "$SCENARIO" "$FAULTS" "$OUT" "$OUT/users" "$PORT" "$OUT/host_done" 600 >"$OUT/vm.out" 2>&1 &
vm=$!
# The page is served once the guest has booted and started the three programs.
up=0
for _ in $(seq 1 600); do
  kill -0 "$vm" 2>/dev/null || break
  if /usr/bin/python3 -c "import urllib.request,sys; urllib.request.urlopen('http://127.0.0.1:$PORT/api/state', timeout=2)" 2>/dev/null; then
    up=1; break
  fi
  sleep 0.5
done
if [[ $up -ne 1 ]]; then
  echo "run_station_live.sh: the station never answered on 127.0.0.1:$PORT" >&2
  touch "$OUT/host_done"; wait "$vm"; cat "$OUT/vm.out" >&2; exit 1
fi
echo "run_station_live.sh: station up after $(( $(date +%s) - start )) s"
DP_STATION_PASSWORD=$PASSWORD /usr/bin/python3 "$HERE/../../station/check_station_live.py" \
  "http://127.0.0.1:$PORT" "$OUT"
rc=$?
touch "$OUT/host_done"
wait "$vm"
vrc=$?
cat "$OUT/vm.out"
echo "run_station_live.sh: browser checks exit $rc, VM exit $vrc, $(( $(date +%s) - start )) s wall"
[[ $rc -eq 0 && $vrc -eq 0 ]]

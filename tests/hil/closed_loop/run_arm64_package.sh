#!/usr/bin/env bash
# run_arm64_package.sh -- issue 15's target-machine test: the arm64 dpfw package, made by cpack
# in the aarch64 cross build, installed into an arm64 machine (qemu-system-aarch64 "virt" with
# Debian's stock arm64 kernel and vcan, tests/hil/run_with_vcan.sh --arch arm64), dpfw started as
# the installed systemd unit starts it (--vessel /etc/dpfw/vessel --config /etc/dpfw/dpfw.json on
# can0/can1), in closed loop with the arm64 dp-plant-node of the same build; the paper's move
# (condition 2, setpoint 100 m, 100 m, 30 deg) must hold within 1 m and 1 deg over the last
# 100 s, checked on the host by check_closed_loop.py as for the x86_64 runs.
#
#   run_arm64_package.sh AARCH64_BUILD_DIR OUT_DIR [--duration-s S] [--clock virtual|real]
#                        [--notify-listener PATH]
#
# --duration-s: simulated seconds after the setpoint (default 500, as hil.closed_loop_paper_move).
# --clock: virtual (default, the guest's instruction-counted clock: deterministic, and idle time
# costs no wall time) or real.
# --notify-listener: the arm64 notify_listener (tests/hil/dpfw/notify_listener.cpp; default: the
# build's tests/hil/closed_loop/notify_listener), systemd's end of the unit's Type=notify and
# WatchdogSec in the guest: READY=1 must come, and WATCHDOG=1 never more than WatchdogSec apart.
set -uo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)
REPO=$(cd "$HERE/../../.." && pwd -P)
BUILD=$(cd "${1:?usage: run_arm64_package.sh AARCH64_BUILD_DIR OUT_DIR [--duration-s S]}" && pwd -P)
OUT=${2:?usage: run_arm64_package.sh AARCH64_BUILD_DIR OUT_DIR [--duration-s S]}
shift 2
DURATION=500
CLOCK=virtual
LISTENER=$BUILD/tests/hil/closed_loop/notify_listener
while [[ $# -gt 0 ]]; do
  case $1 in
    --duration-s) DURATION=$2; shift 2 ;;
    --clock) CLOCK=$2; shift 2 ;;
    --notify-listener) LISTENER=$2; shift 2 ;;
    *) echo "run_arm64_package.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
rm -rf "$OUT" && mkdir -p "$OUT/pkg" "$OUT/bin" && OUT=$(cd "$OUT" && pwd -P)

PLANT=$BUILD/sim_host/can_node/dp-plant-node
for b in "$PLANT" "$LISTENER"; do
  [[ -x $b ]] || { echo "run_arm64_package.sh: missing $b (aarch64 preset, DP_BUILD_PLANT_NODE)" >&2; exit 2; }
  file -b "$b" | grep -q 'ARM aarch64' || { echo "run_arm64_package.sh: $b is not an arm64 program" >&2; exit 2; }
done
(cd "$BUILD" && cpack --config CPackConfig.cmake -B "$OUT/pkg" >"$OUT/pkg/cpack.log" 2>&1) ||
  { cat "$OUT/pkg/cpack.log"; echo "run_arm64_package.sh: cpack failed" >&2; exit 1; }
DEB=$(ls "$OUT"/pkg/dpfw_*_arm64.deb 2>/dev/null | head -n 1)
[[ -n $DEB ]] || { ls "$OUT/pkg"; echo "run_arm64_package.sh: cpack made no dpfw_*_arm64.deb" >&2; exit 1; }
echo "run_arm64_package.sh: package $(basename "$DEB"), plant $(file -b "$PLANT" | cut -d, -f1-2)"
# The guest copies the plant into its RAM: without the debug sections (about 250 MB -> 2 MB).
aarch64-linux-gnu-strip --strip-debug -o "$OUT/bin/dp-plant-node" "$PLANT" || cp "$PLANT" "$OUT/bin/"
cp "$LISTENER" "$OUT/bin/notify_listener"

start=$(date +%s)
"$REPO/tests/hil/run_with_vcan.sh" --arch arm64 --clock "$CLOCK" --timeout 1500 --share "$REPO" --share "$OUT" -- \
  /bin/sh "$HERE/arm64_package_guest.sh" "$DEB" "$OUT/bin/dp-plant-node" "$OUT/bin/notify_listener" \
  "$REPO/firmware/config/vessels/paper_ship_76m" "$REPO/sim_host/data/scenarios/paper_condition2_calm.toml" \
  "$OUT" "$DURATION"
rc=$?
echo "run_arm64_package.sh: arm64 closed-loop run exit $rc after $(( $(date +%s) - start )) s wall"
[[ $rc -eq 0 ]] || exit 1
fails=0
# The service's supervision as systemd sees it: READY=1 once, then WATCHDOG=1 at least every
# WatchdogSec (the unit's, read from the installed unit in the guest; notify.log lines are
# "<guest monotonic ms> <message>").
wd_ms=$(sed -n 4p "$OUT/service.txt")
awk -v wd="$wd_ms" '
  NR == 1 { first = $2 } { final = $2 }
  $2 == "READY=1" { ready++; prev = $1; next }
  $2 == "WATCHDOG=1" && ready { n++; if ($1 - prev > gap) gap = $1 - prev; prev = $1 }
  END { printf "notify_first %s\nnotify_last %s\nnotify_watchdog_pings %d\n", first, final, n
        printf "notify_watchdog_max_gap_ms %d (WatchdogSec %d ms)\n", gap, wd
        exit !(first == "READY=1" && ready == 1 && final == "STOPPING=1" && n > 0 && gap < wd) }' "$OUT/notify.log" &&
  echo "PASS READY=1 first, WATCHDOG=1 within WatchdogSec throughout, STOPPING=1 last" ||
  { echo "FAIL systemd notify sequence"; head -5 "$OUT/notify.log"; fails=$((fails + 1)); }
# The arm64 loop's timing on the guest's virtual CPU (about 1e9 instructions/s): every cycle on
# time (the 100 ms period; the x86_64 tests run the same loop).
grep -E '^loop\.(cycles|overruns|cycle_time\.p99_us|cycle_time\.max_us|lateness\.p99_us) ' "$OUT/dpfw.out"
if grep -q '^loop\.overruns 0$' "$OUT/dpfw.out" && grep -q -E '^loop\.cycles [1-9][0-9]{3,}$' "$OUT/dpfw.out"; then
  echo "PASS dpfw ran its cycles with no overrun"
else echo "FAIL dpfw cycles or overruns"; fails=$((fails + 1)); fi
/usr/bin/python3 "$HERE/check_closed_loop.py" "$OUT" "$REPO/firmware/protocol/dp_can.dbc" \
  --north 100 --east 100 --heading-deg 30 --tol-m 1.0 --tol-deg 1.0 --hold-s 100 \
  --sensor-if can0 --control-if can1 || fails=$((fails + 1))
exit $(( fails > 0 ))

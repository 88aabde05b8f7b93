#!/bin/sh
# arm64_package_guest.sh -- runs inside an arm64 VM (tests/hil/run_with_vcan.sh --arch arm64,
# busybox ash): installs the arm64 dpfw package, brings up can0 and can1 as the package's site
# configuration names them, starts dpfw exactly as the installed systemd unit does (its
# ExecStart line) beside the arm64 dp-plant-node, and flies the paper's move with the installed
# dpctl (issue 15).
#
#   arm64_package_guest.sh DEB PLANT_NODE NOTIFY_LISTENER PLANT_VESSEL SCENARIO OUT_DIR HOLD_S
#
# DEB: the arm64 .deb (cpack of the aarch64 build); PLANT_NODE: the arm64 dp-plant-node;
# NOTIFY_LISTENER: systemd's end of the notify protocol (the unit is Type=notify, WatchdogSec);
# PLANT_VESSEL: the vessel package the plant's drives and sensors use; HOLD_S: simulated seconds
# after the setpoint was confirmed. OUT_DIR (a 9p share of the host) receives the logs in the
# layout check_closed_loop.py reads: dpfw.csv, dpfw.out, plant.out, plant/, install.out; and
# notify.log (the datagrams dpfw sent) and service.txt (ExecStart, the interfaces, WatchdogSec).
#
# No systemd runs in the guest, so what the unit asks of it is done here and said: the
# StateDirectory and LogsDirectory are made, NOTIFY_SOCKET and WATCHDOG_USEC are set as systemd
# sets them, and dpfw runs as root instead of User=dpfw (busybox has no sysusers; the postinst
# skips the user when systemd-sysusers is absent). The command line is the unit's, unchanged.
set -u
deb=$1 plant_src=$2 listener_src=$3 plant_vessel=$4 scenario=$5 out=$6 hold_s=$7
mkdir -p "$out"
work=/tmp/dp-arm64
log=$work/log
mkdir -p "$work/bin" "$log"

say() { echo "guest: $*"; }
fail() { say "$*"; finish; exit 1; }
plant_pid="" dpfw_pid="" panel_pid="" listener_pid=""
finish() {
  [ -n "$panel_pid" ] && kill -TERM "$panel_pid" 2>/dev/null
  dpfw_rc=1 plant_rc=1
  if [ -n "$dpfw_pid" ]; then kill -TERM "$dpfw_pid" 2>/dev/null; wait "$dpfw_pid"; dpfw_rc=$?; fi
  if [ -n "$plant_pid" ]; then kill -TERM "$plant_pid" 2>/dev/null; wait "$plant_pid"; plant_rc=$?; fi
  [ -n "$listener_pid" ] && kill -TERM "$listener_pid" 2>/dev/null && wait "$listener_pid"
  say "dpfw exit $dpfw_rc, dp-plant-node exit $plant_rc"
  cp /var/log/dpfw/dpfw.csv "$log/dpfw.csv" 2>/dev/null
  cp -r "$log/." "$out/" || say "copying the logs to $out failed"
  say "dpfw output (tail):"; tail -n 30 "$out/dpfw.out" 2>/dev/null
}
# wait_for FILE PATTERN: up to 30 s of guest time.
wait_for() {
  i=0
  while ! grep -q "$2" "$1" 2>/dev/null; do
    i=$((i + 1)); [ "$i" -gt 3000 ] && return 1
    sleep 0.01
  done
}

say "machine $(uname -m), kernel $(uname -r)"
# 1. Install the package as dpkg does on a fresh system (busybox dpkg: unpack, conffiles, the
#    package database). Its Depends (libc6, libstdc++6) are present in the guest but not in
#    this empty database, hence --force-depends. Busybox's dpkg runs the maintainer scripts
#    without their argument, so the postinst (which acts on "configure" only) is run again as
#    Debian's dpkg runs it.
mkdir -p /var/lib/dpkg/info /var/lib/dpkg/updates && : >/var/lib/dpkg/status
dpkg -i --force-depends "$deb" >"$log/install.out" 2>&1 || fail "dpkg -i failed: $(cat "$log/install.out")"
/var/lib/dpkg/info/dpfw.postinst configure >>"$log/install.out" 2>&1 ||
  fail "postinst configure failed: $(cat "$log/install.out")"
dpkg -l >>"$log/install.out" 2>&1
grep -q '^ii  *dpfw ' "$log/install.out" || fail "dpfw not installed: $(cat "$log/install.out")"
[ -s /etc/dpfw/keys/operator.key ] && [ -s /etc/dpfw/keys/dpfw.key ] || fail "the postinst made no keys"
say "installed: $(grep '^ii  *dpfw ' "$log/install.out" | tr -s ' ' | cut -d' ' -f2-3); keys: $(ls -l /etc/dpfw/keys | tail -n +2 | awk '{print $1, $NF}' | tr '\n' ' ')"
unit=/usr/lib/systemd/system/dpfw.service
exec_start=$(sed -n 's/^ExecStart=//p' "$unit")
[ -n "$exec_start" ] || fail "no ExecStart in $unit"
sensor_if=$(sed -n 's/.*"sensor_interface": *{"value": *"\([^"]*\)".*/\1/p' /etc/dpfw/dpfw.json)
control_if=$(sed -n 's/.*"control_interface": *{"value": *"\([^"]*\)".*/\1/p' /etc/dpfw/dpfw.json)
[ -n "$sensor_if" ] && [ -n "$control_if" ] || fail "no interfaces in /etc/dpfw/dpfw.json"
grep -q '^Type=notify$' "$unit" || fail "$unit is not Type=notify"
watchdog_s=$(sed -n 's/^WatchdogSec=\([0-9][0-9]*\)s$/\1/p' "$unit")
[ -n "$watchdog_s" ] || fail "no WatchdogSec=Ns in $unit"
printf '%s\n%s\n%s\n%s\n' "$exec_start" "$sensor_if" "$control_if" "$((watchdog_s * 1000))" >"$log/service.txt"

# 2. The CAN interfaces the site configuration names (on the ship: can0/can1 with
#    systemd-networkd, here virtual ones).
for ifname in "$sensor_if" "$control_if"; do
  ip link add dev "$ifname" type vcan && ip link set "$ifname" up || fail "cannot bring up $ifname"
done
# What systemd makes for the unit (StateDirectory=dpfw, LogsDirectory=dpfw).
mkdir -p /var/lib/dpfw /var/log/dpfw

# 3. The plant (drives verify dpfw's commands with the key the postinst made).
cp "$plant_src" "$work/bin/dp-plant-node" || fail "cannot copy dp-plant-node"
"$work/bin/dp-plant-node" "$scenario" --key-dir /etc/dpfw/keys --vessel "$plant_vessel" \
  --sensor-if "$sensor_if" --control-if "$control_if" --duration-s 0 --log-dir "$log/plant" \
  --record-bus --gnss-rate-hz 10 >"$log/plant.out" 2>&1 &
plant_pid=$!
wait_for "$log/plant.out" "^dp-plant-node: .* on $sensor_if" || fail "dp-plant-node did not start: $(cat "$log/plant.out")"

# 4. dpfw as the unit starts it, supervised as systemd supervises it.
cp "$listener_src" "$work/bin/notify_listener" || fail "cannot copy notify_listener"
"$work/bin/notify_listener" /run/dpfw-notify.sock "$log/notify.log" &
listener_pid=$!
i=0; while [ ! -S /run/dpfw-notify.sock ] && [ "$i" -lt 300 ]; do sleep 0.01; i=$((i + 1)); done
say "starting: $exec_start (NOTIFY_SOCKET, WATCHDOG_USEC=$((watchdog_s * 1000000)))"
# shellcheck disable=SC2086 # the unit's words, split as systemd splits them (no quotes in it)
NOTIFY_SOCKET=/run/dpfw-notify.sock WATCHDOG_USEC=$((watchdog_s * 1000000)) $exec_start >"$log/dpfw.out" 2>&1 &
dpfw_pid=$!
wait_for "$log/dpfw.out" "dpfw: running" || fail "dpfw did not start"
grep -m1 "version" "$log/dpfw.out" | sed 's/^/guest: /'

# 5. The operator: engage at the estimate after 5 s, the panel's heartbeat, the paper's setpoint
#    10 s later, then HOLD_S seconds.
dpctl="dpctl --key-dir /etc/dpfw/keys --if $control_if"
sleep 5
$dpctl --timeout-s 60 engage >"$log/engage.out" 2>&1 || fail "dpctl engage failed: $(cat "$log/engage.out")"
$dpctl panel >/dev/null 2>&1 &
panel_pid=$!
sleep 10
$dpctl --timeout-s 30 setpoint 100 100 30 >"$log/setpoint.out" 2>&1 ||
  fail "dpctl setpoint failed: $(cat "$log/setpoint.out")"
sleep "$hold_s"
$dpctl --timeout-s 10 status >"$log/status.out" 2>&1
finish
[ "$dpfw_rc" -eq 0 ] && [ "$plant_rc" -eq 0 ]

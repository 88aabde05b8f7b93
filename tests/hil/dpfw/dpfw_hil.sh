#!/bin/bash
# dpfw HIL cases, run inside run_with_vcan.sh (vcan0 = sensor bus, vcan1 = control bus).
#   dpfw_hil.sh frames|ifdown|dpctl DPFW DPCTL LOGDIR VESSEL_DIR NOTIFY_LISTENER
# Frame logs come from dpfw_hil_player (built with the tests, see CMakeLists.txt) and are
# replayed with canplayer; dpfw prints its counters on exit ("name value" per line).
set -u
CASE=$1
DPFW=$2
DPCTL=$3
LOGS=$4
VESSEL=$5  # the vessel package (firmware/config/vessels/paper_ship_76m)
LISTENER=$6  # systemd's end of the notify protocol (notify_listener.cpp)
OUT=$(mktemp -d /tmp/dpfw-hil.XXXXXX)
# The bus keys of this run (issue 16), made by dpfw-keygen as on a ship, in the run's directory.
KEYS=$OUT/keys
"$(dirname "$DPFW")/dpfw-keygen" --dir "$KEYS" >/dev/null || { echo "FAIL: dpfw-keygen"; exit 1; }
FAILS=0
check() {  # check NAME OP VALUE  (against dpfw's report)
    local got
    got=$(awk -v k="$1" '$1 == k {print $2}' "$OUT/report.txt")
    if [ -z "$got" ]; then
        echo "FAIL: $1 missing from the report"; FAILS=$((FAILS + 1)); return
    fi
    if [ "$2" = "==" ] && [ "$got" = "$3" ]; then echo "ok: $1 = $got"; return; fi
    if [ "$2" = ">=" ] && [ "$got" -ge "$3" ] 2>/dev/null; then echo "ok: $1 = $got >= $3"; return; fi
    if [ "$2" = "<=" ] && [ "$got" -le "$3" ] 2>/dev/null; then echo "ok: $1 = $got <= $3"; return; fi
    echo "FAIL: $1 = $got, expected $2 $3"; FAILS=$((FAILS + 1))
}
wait_sockets() {  # until dpfw's filters are registered on both interfaces
    local i=0
    until { grep -q vcan0 /proc/net/can/rcvlist_all && grep -q vcan1 /proc/net/can/rcvlist_all; } 2>/dev/null ||
          [ $i -ge 100 ]; do sleep 0.1; i=$((i + 1)); done
    sleep 0.3
}
start_dpfw() {
    "$DPFW" --key-dir "$KEYS" --vessel "$VESSEL" --sensor-if vcan0 --control-if vcan1 --no-realtime "$@" >"$OUT/report.txt" 2>"$OUT/dpfw.err" &
    DPFW_PID=$!
    wait_sockets
}
stop_dpfw() {
    kill -INT "$DPFW_PID" 2>/dev/null
    wait "$DPFW_PID"
    local rc=$?
    cat "$OUT/dpfw.err"
    if [ $rc -ne 0 ]; then echo "FAIL: dpfw exit status $rc"; FAILS=$((FAILS + 1)); fi
}

case $CASE in
frames)
    # 8 s of a vessel at rest with thruster feedback and operator heartbeat, plus per second
    # 3 frames the kernel filters must drop and 4 the decoder must reject.
    start_dpfw
    canplayer -I "$LOGS/frames.log"
    sleep 0.3
    stop_dpfw
    check decoder.unknown_id == 0        # filtered: 0x555 never reaches dpfw
    check decoder.not_for_us == 0        # filtered: 0x110 (thruster command) never reaches dpfw
    check decoder.wrong_bus == 0
    check decoder.wrong_length == 8      # feedback 1 with DLC 4, once per second
    check decoder.unknown_source == 8    # position from source 99
    check decoder.not_available == 8     # latitude "not available" from source 10
    check decoder.e2e_rejected '>=' 8    # feedback 0 with a wrong CRC
    check decoder.e2e_rejected '<=' 12
    check decoder.frames '>=' 1380       # 8 s: 10.1 sensor + 7.1 control frames per 100 ms + bad ones
    check node.rx_sensor_frames '>=' 820
    check node.rx_control_frames '>=' 580
    check encoder.non_finite == 0
    check alarm_raises.estimator_invalid '<=' 1
    check final.mode == 0
    ;;
ifdown)
    # Sensor bus down for 3 s while dpfw runs: alarm, no crash, recovery on up.
    canplayer -I "$LOGS/rest_control.log" vcan1=vcan1 &
    CTRL=$!
    start_dpfw
    canplayer -I "$LOGS/rest_sensors_a.log"
    ip link set vcan0 down
    sleep 3
    ip link set vcan0 up
    canplayer -I "$LOGS/rest_sensors_b.log"
    stop_dpfw
    kill "$CTRL" 2>/dev/null
    check alarm_raises.sensor_bus_down '>=' 1
    check sensor_bus.rx_io_errors '<=' 1000000
    check encoder.non_finite == 0
    if grep -q '^sensor_bus.state active$' "$OUT/report.txt"; then echo "ok: sensor bus active again"
    else echo "FAIL: sensor bus not active at the end"; FAILS=$((FAILS + 1)); fi
    alarms=$(awk '$1 == "final.alarms" {print $2}' "$OUT/report.txt")
    if [ -n "$alarms" ] && [ $(( alarms & (1 << 8) )) -eq 0 ] && [ $(( alarms & (1 << 2) )) -eq 0 ]; then
        echo "ok: final alarms $alarms without sensor_bus_down and dead_reckoning"
    else echo "FAIL: final alarms $alarms"; FAILS=$((FAILS + 1)); fi
    ;;
dpctl)
    canplayer -I "$LOGS/dpctl_control.log" vcan1=vcan1 &
    CTRL=$!
    canplayer -I "$LOGS/dpctl_sensors.log" vcan0=vcan0 &
    SENS=$!
    # The CSV log with a 3 kB cap and two rotated files (issue 15): the run writes about 11 kB.
    # Supervised as systemd would (Type=notify, WatchdogSec=1): the listener records the
    # datagrams; at the end dpfw is stopped (SIGSTOP) for 3 s, a hang to the watchdog.
    "$LISTENER" "$OUT/notify.sock" "$OUT/notify.log" &
    LIST=$!
    sleep 0.3
    # stderr as if to the journal ($JOURNAL_STREAM): each line with its syslog priority.
    export NOTIFY_SOCKET="$OUT/notify.sock" WATCHDOG_USEC=1000000 JOURNAL_STREAM=8:12345
    start_dpfw --log-csv "$OUT/dpfw.csv" --log-csv-max-mb 0.003 --log-csv-keep 2 --health-period-s 2
    unset NOTIFY_SOCKET WATCHDOG_USEC JOURNAL_STREAM
    sleep 2
    "$DPCTL" --key-dir "$KEYS" --if vcan1 --timeout-s 15 engage >"$OUT/engage.txt" 2>&1; rc=$?
    cat "$OUT/engage.txt"
    if [ $rc -eq 0 ] && grep -q -E '^mode DP' "$OUT/engage.txt"; then echo "ok: dpctl engage"
    else echo "FAIL: dpctl engage rc=$rc"; FAILS=$((FAILS + 1)); fi
    "$DPCTL" --key-dir "$KEYS" --if vcan1 --timeout-s 10 status >"$OUT/status.txt" 2>&1; rc=$?
    cat "$OUT/status.txt"
    if [ $rc -eq 0 ] && grep -q -E '^mode DP' "$OUT/status.txt"; then echo "ok: dpctl status shows DP"
    else echo "FAIL: dpctl status rc=$rc"; FAILS=$((FAILS + 1)); fi
    # Issue 16: status shows the setpoint dpfw holds, the error to it, and each thruster's
    # command and feedback.
    if grep -q -E '^setpoint north .* m east .* m heading' "$OUT/status.txt" &&
       grep -q -E '^error north .* distance' "$OUT/status.txt" &&
       grep -q -E '^thruster 1 command on .* feedback ready' "$OUT/status.txt"
    then echo "ok: dpctl status shows setpoint, error and thruster command/feedback"
    else echo "FAIL: dpctl status lacks setpoint, error or thrusters"; FAILS=$((FAILS + 1)); fi
    # The version on the bus (DpVersion, issue 15) is the one dpfw --version prints, to the
    # commit's first 7 hex digits.
    want=$("$DPFW" --version | awk '{print $2}')
    shown=$(awk '$1 == "dpfw" && $2 == "version" {print $3}' "$OUT/status.txt")
    short=$(echo "$want" | sed -E 's/^([0-9.]+\+g[0-9a-f]{7})[0-9a-f]*/\1/')
    if [ -n "$shown" ] && [ "$shown" = "$short" ]; then echo "ok: dpctl status shows dpfw version $shown ($want)"
    else echo "FAIL: dpctl status version '$shown', dpfw --version '$want'"; FAILS=$((FAILS + 1)); fi
    # The operator's thruster reset: sent without a setpoint, confirmed by thruster_mismatch
    # clear in five status frames.
    "$DPCTL" --key-dir "$KEYS" --if vcan1 --timeout-s 10 reset-thrusters >"$OUT/reset.txt" 2>&1; rc=$?
    cat "$OUT/reset.txt"
    if [ $rc -eq 0 ] && grep -q 'reset-thrusters confirmed' "$OUT/reset.txt"; then echo "ok: dpctl reset-thrusters"
    else echo "FAIL: dpctl reset-thrusters rc=$rc"; FAILS=$((FAILS + 1)); fi
    # A move relative to the present estimate (issue 14): the setpoint dpctl computes is printed.
    "$DPCTL" --key-dir "$KEYS" --if vcan1 --timeout-s 10 move --north 5 --east -3 --heading 10 >"$OUT/move.txt" 2>&1; rc=$?
    cat "$OUT/move.txt"
    if [ $rc -eq 0 ] && grep -q 'dpctl: move: from the estimate' "$OUT/move.txt" &&
       grep -q 'move confirmed' "$OUT/move.txt"; then echo "ok: dpctl move"
    else echo "FAIL: dpctl move rc=$rc"; FAILS=$((FAILS + 1)); fi
    # An absolute setpoint (issue 14): latitude/longitude converted with the datum dpfw sends
    # (DpDatum; the package's 60 N 2.5 E, following the ship), which status shows.
    if grep -q -E '^datum 60\.00000 deg N 2\.50000 deg E \(follows the ship in STANDBY\)$' "$OUT/status.txt"
    then echo "ok: dpctl status shows dpfw's datum"
    else echo "FAIL: no datum line in dpctl status"; FAILS=$((FAILS + 1)); fi
    "$DPCTL" --key-dir "$KEYS" --if vcan1 --timeout-s 10 goto 60.00005 2.5001 20 >"$OUT/goto.txt" 2>&1; rc=$?
    cat "$OUT/goto.txt"
    if [ $rc -eq 0 ] &&
       grep -q -E "^dpctl: goto: 60\.0000500 deg N, 2\.5001000 deg E is 5\.57 m N, 5\.58 m E of dpfw's datum \(60\.00000 deg N, 2\.50000 deg E\)" "$OUT/goto.txt" &&
       grep -q -E 'goto confirmed: dpfw holds 5\.6 m N, 5\.6 m E, 20\.00 deg' "$OUT/goto.txt"
    then echo "ok: dpctl goto (latitude/longitude setpoint)"
    else echo "FAIL: dpctl goto rc=$rc"; FAILS=$((FAILS + 1)); fi
    "$DPCTL" --key-dir "$KEYS" --if vcan1 --timeout-s 10 setpoint 2000 0 30 >"$OUT/far.txt" 2>&1; rc=$?
    cat "$OUT/far.txt"
    if [ $rc -eq 1 ] && grep -q 'setpoint_refused' "$OUT/far.txt" &&
       grep -q 'setpoint REFUSED (refused: setpoint too far from the estimate)' "$OUT/far.txt"
    then echo "ok: far setpoint refused, with the reason dpfw echoed"
    else echo "FAIL: far setpoint rc=$rc"; FAILS=$((FAILS + 1)); fi
    # Issue 16: the next setpoint is confirmed by dpfw's echo although the refusal's caution is
    # still held (dpctl used to report REFUSED then), and status shows the setpoint held.
    "$DPCTL" --key-dir "$KEYS" --if vcan1 --timeout-s 10 move --north 2 >"$OUT/near.txt" 2>&1; rc=$?
    cat "$OUT/near.txt"
    if [ $rc -eq 0 ] && grep -q 'setpoint_refused' "$OUT/near.txt" &&
       grep -q -E 'move confirmed: dpfw holds' "$OUT/near.txt" &&
       grep -q -E '^setpoint north .* m east .* m heading' "$OUT/near.txt" &&
       grep -q -E '^last command \(freshness [0-9]+\): accepted' "$OUT/near.txt"
    then echo "ok: setpoint confirmed by the echo while the old refusal is held"
    else echo "FAIL: near setpoint after the refusal rc=$rc"; FAILS=$((FAILS + 1)); fi
    # Issue 16: status lists the standing alerts as `alerts` does (priority, unit, state, time).
    "$DPCTL" --key-dir "$KEYS" --if vcan1 --timeout-s 10 status >"$OUT/status_alerts.txt" 2>&1; rc=$?
    cat "$OUT/status_alerts.txt"
    if [ $rc -eq 0 ] && grep -q -E '^caution +setpoint_refused +- +active-acknowledged +[0-9.]+ s$' "$OUT/status_alerts.txt" &&
       grep -q -E '^[1-9][0-9]* alerts? standing$' "$OUT/status_alerts.txt" && grep -q -E '^mode DP' "$OUT/status_alerts.txt"
    then echo "ok: dpctl status lists the standing refusal with its state and time"
    else echo "FAIL: dpctl status lacks the standing alerts rc=$rc"; FAILS=$((FAILS + 1)); fi
    # Alert management (issue 13): the refusal is a caution, standing without acknowledgement.
    "$DPCTL" --key-dir "$KEYS" --if vcan1 --timeout-s 10 alerts >"$OUT/alerts1.txt" 2>&1; rc=$?
    cat "$OUT/alerts1.txt"
    if [ $rc -eq 0 ] && grep -q -E '^caution +setpoint_refused +- +active-acknowledged' "$OUT/alerts1.txt"
    then echo "ok: dpctl alerts lists the refusal as a caution"
    else echo "FAIL: dpctl alerts rc=$rc"; FAILS=$((FAILS + 1)); fi
    "$DPCTL" --key-dir "$KEYS" --if vcan1 --timeout-s 15 standby >"$OUT/standby.txt" 2>&1; rc=$?
    cat "$OUT/standby.txt"
    if [ $rc -eq 0 ] && grep -q '^mode STANDBY' "$OUT/standby.txt"; then echo "ok: dpctl standby"
    else echo "FAIL: dpctl standby rc=$rc"; FAILS=$((FAILS + 1)); fi
    # No panel for 4 s: operator_heartbeat_lost (a warning) rises; dpctl alerts only watches
    # (no heartbeat: issue 16), so it is still active there; the ack's dpctl is a panel again
    # (heartbeat: rectified) and acknowledges it by name.
    sleep 4
    "$DPCTL" --key-dir "$KEYS" --if vcan1 --timeout-s 10 alerts >"$OUT/alerts2.txt" 2>&1; rc=$?
    cat "$OUT/alerts2.txt"
    if [ $rc -eq 0 ] && grep -q -E '^warning +operator_heartbeat_lost +- +active-unacknowledged' "$OUT/alerts2.txt"
    then echo "ok: dpctl alerts lists the heartbeat loss, unacknowledged"
    else echo "FAIL: dpctl alerts after the heartbeat loss rc=$rc"; FAILS=$((FAILS + 1)); fi
    "$DPCTL" --key-dir "$KEYS" --if vcan1 --timeout-s 10 ack operator_heartbeat_lost >"$OUT/ack1.txt" 2>&1; rc=$?
    cat "$OUT/ack1.txt"
    if [ $rc -eq 0 ] && grep -q 'ack confirmed' "$OUT/ack1.txt" &&
       ! grep -q -E '^warning +operator_heartbeat_lost .*unacknowledged' "$OUT/ack1.txt"; then echo "ok: dpctl ack by name, echoed"
    else echo "FAIL: dpctl ack operator_heartbeat_lost rc=$rc"; FAILS=$((FAILS + 1)); fi
    "$DPCTL" --key-dir "$KEYS" --if vcan1 --timeout-s 10 ack --all >"$OUT/ack2.txt" 2>&1; rc=$?
    cat "$OUT/ack2.txt"
    if [ $rc -eq 0 ]; then echo "ok: dpctl ack --all"
    else echo "FAIL: dpctl ack --all rc=$rc"; FAILS=$((FAILS + 1)); fi
    "$DPCTL" --key-dir "$KEYS" --if vcan1 --timeout-s 10 status >"$OUT/status2.txt" 2>&1; rc=$?
    if [ $rc -eq 0 ] && grep -q '^unacknowledged alarm=0 warning=0' "$OUT/status2.txt" &&
       grep -q -E '^[0-9]+ alerts? standing$' "$OUT/status2.txt" && ! grep -q -E 'unacknowledged +[0-9.]+ s$' "$OUT/status2.txt"; then
        echo "ok: nothing unacknowledged in DpStatus nor in the alerts status lists"
    else echo "FAIL: DpStatus after ack --all rc=$rc"; cat "$OUT/status2.txt"; FAILS=$((FAILS + 1)); fi
    kill -STOP "$DPFW_PID"; sleep 3; kill -CONT "$DPFW_PID"; sleep 2
    stop_dpfw
    sleep 0.3; kill -TERM "$LIST" 2>/dev/null; wait "$LIST" 2>/dev/null
    # READY=1 first, STOPPING=1 last, pings at about 0.5 s, none in the 3 s hang, pings after it.
    awk 'NR == 1 { first = $2 } { last = $2 }
         $2 == "WATCHDOG=1" { n++; if (prev) { gap = $1 - prev; if (gap > maxgap) { maxgap = gap; after = 0 } }
                              prev = $1; after++ }
         END { printf "notify: first %s last %s pings %d longest gap %d ms pings after it %d\n",
                      first, last, n, maxgap, after - 1
               ok = first == "READY=1" && last == "STOPPING=1" && n >= 10 && maxgap >= 2800 && after - 1 >= 2
               exit ok ? 0 : 1 }' "$OUT/notify.log"
    if [ $? -eq 0 ]; then echo "ok: systemd notify: READY, pings, none while hung, STOPPING"
    else echo "FAIL: systemd notify sequence"; head -5 "$OUT/notify.log"; FAILS=$((FAILS + 1)); fi
    kill "$CTRL" "$SENS" 2>/dev/null
    check mode.engage_accepted == 1
    check mode.standby_requests '>=' 1
    check node.setpoints_refused '>=' 1
    check node.setpoints_accepted '>=' 2
    check log.csv_rotations '>=' 2
    check log.csv_rotate_failures == 0
    check log.csv_dropped == 0
    check alerts.acknowledged '>=' 1
    check alerts.ack_unknown == 0
    check node.alert_events_lost == 0
    check log.alert_changes_lost == 0
    check supervision.send_failures == 0
    check supervision.watchdog_pings '>=' 10
    for f in "$OUT/dpfw.csv" "$OUT/dpfw.csv.1" "$OUT/dpfw.csv.2"; do
        size=$(wc -c <"$f" 2>/dev/null || echo missing)
        if [ "$size" != missing ] && [ "$size" -le 3000 ] && head -1 "$f" | grep -q '^time_s,mode,'; then
            echo "ok: $(basename "$f") $size bytes, starts with the header"
        else echo "FAIL: $(basename "$f") size $size or no header"; FAILS=$((FAILS + 1)); fi
    done
    for pat in '^<6>dpfw: version ' '^<6>dpfw: running: ' '^<5>dpfw: mode DP ' \
               '^<5>dpfw: alert raised setpoint_refused .*\[caution\]$' \
               '^<4>dpfw: alert raised operator_heartbeat_lost .*\[warning\]$' \
               '^<5>dpfw: alert acknowledged operator_heartbeat_lost ' \
               '^<6>dpfw: health at [0-9]* s: '; do
        if grep -q "$pat" "$OUT/dpfw.err"; then echo "ok: journal line $pat"
        else echo "FAIL: no journal line $pat"; FAILS=$((FAILS + 1)); fi
    done
    if grep -v -q '^<[3-6]>dpfw: ' "$OUT/dpfw.err"; then
        echo "FAIL: a stderr line without its priority:"; grep -v '^<[3-6]>dpfw: ' "$OUT/dpfw.err" | head -3
        FAILS=$((FAILS + 1))
    else echo "ok: every stderr line has its priority"; fi
    if [ -e "$OUT/dpfw.csv.3" ]; then echo "FAIL: dpfw.csv.3 kept"; FAILS=$((FAILS + 1)); else echo "ok: at most 2 rotated files"; fi
    check final.mode == 0
    ;;
*)
    echo "unknown case $CASE"; exit 2 ;;
esac
echo "--- dpfw report ---"
grep -E '^(loop|decoder|node|mode|final)\.' "$OUT/report.txt"
rm -rf "$OUT"
[ $FAILS -eq 0 ] && echo "dpfw_hil $CASE: PASS" || echo "dpfw_hil $CASE: $FAILS FAILED"
[ $FAILS -eq 0 ]

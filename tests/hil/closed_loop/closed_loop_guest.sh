#!/bin/bash
# closed_loop_guest.sh -- runs inside tests/hil/run_with_vcan.sh (vcan0 = sensor bus, vcan1 =
# control bus): dp-plant-node and dpfw as separate processes with the same --time-scale; dpctl
# engages DP at the present estimate 5 s after both run, then (optionally, 10 s later) sends a
# setpoint, then the loop runs HOLD_S more simulated seconds.
#
#   closed_loop_guest.sh [--faults TIMELINE] [--restart AT GAP] [--vessel DIR] PLANT_NODE DPFW
#                        DPCTL SCENARIO OUT_DIR TIME_SCALE HOLD_S GNSS_HZ [NORTH EAST HEADING_DEG]
#
# --vessel: the vessel package dpfw loads (default: the repository's paper_ship_76m, which the
# host shares; copied into the guest's RAM with the programs).
# --faults: dp-plant-node --faults TIMELINE (sim_host/faults/README.md; a path the guest sees).
# HOLD_S: simulated seconds after the setpoint was accepted (after the engage without a
# setpoint); TIME_SCALE and HOLD_S integers. GNSS_HZ: dp-plant-node --gnss-rate-hz ("file" =
# keep the sensor file's rates).
#
# Determinism and honesty under the virtual clock: the programs are copied into the guest's RAM
# and log into it (copied to OUT_DIR, a 9p share of the host, at the end), so no loop waits for
# the host's file I/O; dpfw starts once the plant runs, and the operator's schedule starts once
# dpfw runs (their start-up costs wall time that the time scale would otherwise turn into
# simulated seconds: at K = 20 the plant was not up at the engage).
set -u
faults_opt=()
restart_at="" restart_gap=""
hang_at="" hang_gap=""
rogue_src=""
pair=0
vessel_src=$(cd "$(dirname "$0")/../../.." && pwd)/firmware/config/vessels/paper_ship_76m
while :; do
  case "${1:-}" in
    --faults) faults_opt=(--faults "$2"); shift 2 ;;
    # --restart AT GAP: AT s after the engage dpfw is killed (SIGKILL) and GAP s later started
    # again with the same --state-file (the supervised restart, issue 13); dpfw2.csv/.out.
    --restart) restart_at=$2 restart_gap=$3; shift 3 ;;
    --vessel) vessel_src=$2; shift 2 ;;
    # --hang AT GAP: AT s after the engage dpfw is stopped (SIGSTOP: a hung process, no watchdog
    # here) and GAP s later continued (SIGCONT), issue 13.
    --hang) hang_at=$2 hang_gap=$3; shift 3 ;;
    # --attacks ROGUE: 10 s after the engage, dp-rogue (tests/hil/security) runs its attacks one
    # after the other, 15 s apart, while dpctl now and then moves the setpoint by nothing (real
    # operator commands to take over and record); its summary lines in rogue.out (issue 16).
    --attacks) rogue_src=$2; shift 2 ;;
    # --pair: a redundant pair (issue 13): dpfw A (dpfw.csv/.out) and B (dpfw_b.*), each with its
    # site file (redundancy_instance) and state file. 60 s after the engage the active A is
    # killed (SIGKILL), 30 s later started again (dpfw_a2.*); 30 s later B, active by then, is
    # stopped (SIGSTOP) for 3 s and continued: it must come back as the standby. A's sensor
    # interface is its own, vcan2, joined to vcan0 by can-gw both ways; 30 s after B's stop,
    # A (active again) loses it for 20 s (ip link set vcan2 down): it reports its health
    # degraded and B, with every reference, takes over. B's control interface is its own too,
    # vcan3, joined to vcan1 by can-gw both ways; 10 s after A's sensor interface is back, B
    # (active) loses the route vcan1 -> vcan3 for 20 s (deaf: its frames still go out) and A
    # takes over; 10 s later, for 20 s, that route and A's sensor interface's drop A's state
    # (DpRedundancyA 0x18A and its authenticator 0x58A: a key fault) while A's commands still
    # reach B; 10 s later, for 20 s, the control bus route alone drops it (the sensor bus, the
    # pair's second path, still brings it). The stern tunnels and the starboard main sit on a
    # segment of their own, vcan4, joined to vcan1 and vcan3 by can-gw; 10 s later, for 20 s,
    # the control bus is cut between vcan1 (A, the panel, four drives) and vcan3 + vcan4 (B, the
    # three far drives); 10 s later A is hung for 1 s (B takes over, A comes back as the
    # standby), and 14 s after that the same cut, for 20 s, leaves the active B with the far
    # drives and the standby A with the panel.
    --pair) pair=1; shift ;;
    *) break ;;
  esac
done
plant_src=$1 dpfw_src=$2 dpctl_src=$3 scenario=$4 out=$5 k=$6 hold_s=$7 gnss_hz=$8
sp_n=${9:-} sp_e=${10:-} sp_deg=${11:-}
mkdir -p "$out"
rm -rf "$out/plant"
# A fixed name per output directory (not mktemp: the guest's time counts instructions, and a
# random path would make runs differ); in host mode it keeps runs with other outputs apart.
work=/tmp/dp-closed-loop-$(basename "$out")
rm -rf "$work"
bin=$work/bin
log=$work/log
mkdir -p "$bin" "$log"
cp "$plant_src" "$bin/dp-plant-node" && cp "$dpfw_src" "$bin/dpfw" && cp "$(dirname "$dpfw_src")/dpfw-keygen" "$bin/dpfw-keygen" && cp "$dpctl_src" "$bin/dpctl" &&
  cp -r "$vessel_src" "$work/vessel" || {
  echo "guest: cannot copy the programs and the vessel package into RAM"; exit 1; }
plant=$bin/dp-plant-node dpfw=$bin/dpfw dpctl=$bin/dpctl
if [ -n "$rogue_src" ]; then cp "$rogue_src" "$bin/dp-rogue" || { echo "guest: cannot copy dp-rogue"; exit 1; }; fi
# The bus keys of this run (issue 16), made by dpfw-keygen as on a ship; every node gets --key-dir.
keys=$work/keys
"$bin/dpfw-keygen" --dir "$keys" >/dev/null || { echo "guest: dpfw-keygen failed"; exit 1; }

# Simulated seconds -> wall seconds (integers; the guest has no awk/bc for sure).
wall() { local ms=$(( $1 * 1000 / k )); printf '%d.%03d' $((ms / 1000)) $((ms % 1000)); }
# Wait (up to 30 s of guest time) until FILE has a line matching PATTERN.
wait_for() {
  local i=0
  while ! grep -q "$2" "$1" 2>/dev/null; do
    i=$((i + 1)); [ "$i" -gt 3000 ] && return 1
    sleep 0.01
  done
}

gnss_opt=()
[ "$gnss_hz" != file ] && gnss_opt=(--gnss-rate-hz "$gnss_hz")
far_opt=()
if [ "$pair" = 1 ]; then
  # The control bus as two segments joined by can-gw: the stern tunnels and the starboard main
  # on vcan4 (dp-plant-node writes their frames there and takes their commands from there), so
  # that a cut between drives can be made (issue 13).
  ip link add dev vcan4 type vcan && ip link set vcan4 up || { echo "guest: ip link add vcan4 failed"; exit 1; }
  far_opt=(--control-far-if vcan4 --far-thrusters stern_tunnel_1,stern_tunnel_2,main_starboard)
fi
"$plant" "$scenario" --key-dir "$keys" --vessel "$work/vessel" --sensor-if vcan0 --control-if vcan1 --time-scale "$k" --duration-s 0 \
  --log-dir "$log/plant" --record-bus "${gnss_opt[@]}" "${faults_opt[@]}" "${far_opt[@]}" >"$log/plant.out" 2>&1 &
plant_pid=$!
dpfw_pid=""
pid_b=""
panel_pid=""

finish() {
  [ -n "$panel_pid" ] && kill -TERM "$panel_pid" 2>/dev/null
  [ -n "$dpfw_pid" ] && kill -TERM "$dpfw_pid" 2>/dev/null
  kill -TERM "$plant_pid" 2>/dev/null
  [ -n "$pid_b" ] && kill -TERM "$pid_b" 2>/dev/null
  dpfw_rc=1
  [ -n "$dpfw_pid" ] && { wait "$dpfw_pid"; dpfw_rc=$?; }
  if [ -n "$pid_b" ]; then
    wait "$pid_b"; rc_b=$?
    echo "guest: dpfw B exit $rc_b"
    [ "$rc_b" -eq 0 ] || dpfw_rc=$rc_b
  fi
  wait "$plant_pid"; plant_rc=$?
  echo "guest: dpfw exit $dpfw_rc, dp-plant-node exit $plant_rc"
  cp -r "$log/." "$out/" || echo "guest: copying the logs to $out failed"
  rm -rf "$work"
  echo "guest: dp-plant-node output:"; cat "$out/plant.out"
  echo "guest: dpfw output (tail):"; tail -n 40 "$out/dpfw.out" 2>/dev/null
}
fail() { echo "guest: $*"; finish; exit 1; }

wait_for "$log/plant.out" "^dp-plant-node: .* on vcan0" || fail "dp-plant-node did not start"
start_dpfw() {  # start_dpfw NAME [STATE SITE [SENSOR_IF [CONTROL_IF]]]: logs NAME.csv, NAME.out; state STATE.state
  local site=()
  [ -n "${3:-}" ] && site=(--config "$3")
  "$dpfw" --key-dir "$keys" --vessel "$work/vessel" --sensor-if "${4:-vcan0}" --control-if "${5:-vcan1}" --time-scale "$k" --duration-s 0 \
    --log-csv "$log/$1.csv" --state-file "$work/${2:-dpfw}.state" "${site[@]}" --no-realtime >"$log/$1.out" 2>&1 &
  dpfw_pid=$!
  wait_for "$log/$1.out" "^dpfw: running" || fail "$1 did not start"
}
if [ "$pair" = 1 ]; then
  for i in A B; do
    printf '{"name": "HIL pair, instance %s", "redundancy_instance": {"value": "%s", "source": "closed_loop_guest.sh --pair"}}\n' "$i" "$i" \
      >"$work/site_$i.json"
  done
  # A's own sensor interface (its CAN card): vcan2, bridged to the sensor bus vcan0 (-e: the
  # routed frames reach the sockets on the destination, as on a wire; one hop, no loop).
  ip link add dev vcan2 type vcan && ip link set vcan2 up || fail "ip link add vcan2"
  cangw -A -s vcan0 -d vcan2 -e && cangw -A -s vcan2 -d vcan0 -e || fail "cangw (can-gw.ko loaded?)"
  # B's own control interface: vcan3, bridged to the control bus vcan1.
  ip link add dev vcan3 type vcan && ip link set vcan3 up || fail "ip link add vcan3"
  cangw -A -s vcan1 -d vcan3 -e && cangw -A -s vcan3 -d vcan1 -e || fail "cangw vcan1 <-> vcan3"
  # The far drives' segment vcan4, joined to both (can-gw routes one hop: no frame goes round).
  cangw -A -s vcan1 -d vcan4 -e && cangw -A -s vcan4 -d vcan1 -e &&
    cangw -A -s vcan3 -d vcan4 -e && cangw -A -s vcan4 -d vcan3 -e || fail "cangw vcan4 <-> vcan1, vcan3"
  start_dpfw dpfw dpfw_a "$work/site_A.json" vcan2
  pid_a=$dpfw_pid
  start_dpfw dpfw_b dpfw_b "$work/site_B.json" vcan0 vcan3
  pid_b=$dpfw_pid
  dpfw_pid=$pid_a
else
  start_dpfw dpfw
fi

# Let the estimator initialise (GNSS, gyros), then engage at the estimate (dpctl waits for it).
sleep "$(wall 5)"
"$dpctl" --key-dir "$keys" --if vcan1 --time-scale "$k" --timeout-s 60 engage >"$log/engage.out" 2>&1 ||
  fail "dpctl engage failed: $(cat "$log/engage.out")"
# The operator station stays on the bus for the whole run (its heartbeat; a panel that falls
# silent is a fault that dpfw alarms, issue 12's fault-free runs have none).
"$dpctl" --key-dir "$keys" --if vcan1 --time-scale "$k" panel >/dev/null 2>&1 &
panel_pid=$!
if [ -n "$sp_n" ]; then
  sleep "$(wall 10)"   # 10 s of station keeping at the start point
  "$dpctl" --key-dir "$keys" --if vcan1 --time-scale "$k" --timeout-s 30 setpoint "$sp_n" "$sp_e" "$sp_deg" \
    >"$log/setpoint.out" 2>&1 || fail "dpctl setpoint failed: $(cat "$log/setpoint.out")"
fi
if [ -n "$rogue_src" ]; then
  sleep "$(wall 10)"
  # A real operator command every 2 s for S seconds (a setpoint move by nothing).
  operate() {
    local n=$(( $1 / 2 )) i=0
    while [ "$i" -lt "$n" ]; do
      "$dpctl" --key-dir "$keys" --if vcan1 --time-scale "$k" --timeout-s 5 move --north 0 \
        >>"$log/operate.out" 2>&1
      sleep 1; i=$((i + 1))
    done
  }
  for a in forge-operator:4 takeover:8 thrusters:4 replay:8 replay-late:8 spoof-gnss:10; do
    name=${a%%:*} secs=${a##*:}
    case $name in takeover|replay|replay-late) operate "$secs" & op_pid=$! ;; *) op_pid="" ;; esac
    "$bin/dp-rogue" --control-if vcan1 --sensor-if vcan0 "$name" "$secs" >>"$log/rogue.out" 2>&1 ||
      fail "dp-rogue $name failed: $(tail -3 "$log/rogue.out")"
    [ -n "$op_pid" ] && wait "$op_pid"
    sleep "$(wall 15)"   # quiet: each attack is its own alert (frame_auth_rejected holds 10 s)
  done
  echo "guest: attacks done"
fi
if [ -n "$hang_at" ]; then
  sleep "$(wall "$hang_at")"
  kill -STOP "$dpfw_pid"
  echo "guest: dpfw hung (SIGSTOP) $hang_at s after the engage"
  sleep "$(wall "$hang_gap")"
  kill -CONT "$dpfw_pid"
  echo "guest: dpfw continued (SIGCONT) after $hang_gap s"
  hold_s=$((hold_s - hang_at - hang_gap))
fi
if [ -n "$restart_at" ]; then
  sleep "$(wall "$restart_at")"
  kill -KILL "$dpfw_pid"; wait "$dpfw_pid" 2>/dev/null
  echo "guest: dpfw killed (SIGKILL) $restart_at s after the engage"
  sleep "$(wall "$restart_gap")"
  start_dpfw dpfw2
  echo "guest: dpfw started again after $restart_gap s"
  hold_s=$((hold_s - restart_at - restart_gap))
fi
if [ "$pair" = 1 ]; then
  sleep "$(wall 60)"
  kill -KILL "$dpfw_pid"; wait "$dpfw_pid" 2>/dev/null
  echo "guest: dpfw A killed (SIGKILL) 60 s after the engage"
  sleep "$(wall 30)"
  start_dpfw dpfw_a2 dpfw_a "$work/site_A.json" vcan2
  echo "guest: dpfw A started again 30 s later"
  sleep "$(wall 30)"
  kill -STOP "$pid_b"
  echo "guest: dpfw B hung (SIGSTOP) 120 s after the engage"
  sleep "$(wall 3)"
  kill -CONT "$pid_b"
  echo "guest: dpfw B continued (SIGCONT) after 3 s"
  sleep "$(wall 30)"
  ip link set vcan2 down
  echo "guest: dpfw A's sensor interface down 153 s after the engage"
  sleep "$(wall 20)"
  ip link set vcan2 up
  echo "guest: dpfw A's sensor interface up after 20 s"
  sleep "$(wall 10)"
  cangw -D -s vcan1 -d vcan3 -e && cangw -D -s vcan4 -d vcan3 -e || fail "cangw -D vcan1, vcan4 -> vcan3"
  echo "guest: dpfw B deaf on the control bus 183 s after the engage"
  sleep "$(wall 20)"
  cangw -A -s vcan1 -d vcan3 -e && cangw -A -s vcan4 -d vcan3 -e || fail "cangw -A vcan1, vcan4 -> vcan3"
  echo "guest: dpfw B hears the control bus again after 20 s"
  sleep "$(wall 10)"
  # The route SRC -> DST without A's state (DpRedundancyA 0x18A and its authenticator 0x58A;
  # the inverted filter passes the frames whose identifier's low 10 bits are not 0x18A), and
  # back to everything.
  drop_a_state() {
    cangw -D -s "$1" -d "$2" -e && cangw -A -s "$1" -d "$2" -e -f 18A~3FF ||
      fail "cangw $1 -> $2 without A's state"
  }
  pass_a_state() {
    cangw -D -s "$1" -d "$2" -e -f 18A~3FF && cangw -A -s "$1" -d "$2" -e ||
      fail "cangw $1 -> $2 restored"
  }
  # On both paths of A's state (a key fault): the control bus route to B, and A's sensor
  # interface.
  drop_a_state vcan1 vcan3 && drop_a_state vcan2 vcan0
  echo "guest: dpfw B does not receive A's state 213 s after the engage"
  sleep "$(wall 20)"
  pass_a_state vcan1 vcan3 && pass_a_state vcan2 vcan0
  echo "guest: dpfw B receives A's state again after 20 s"
  sleep "$(wall 10)"
  # On the control bus route alone: the sensor bus (the pair's second path) still brings it.
  drop_a_state vcan1 vcan3
  echo "guest: dpfw B receives A's state on the sensor bus alone 243 s after the engage"
  sleep "$(wall 20)"
  pass_a_state vcan1 vcan3
  echo "guest: dpfw B receives A's state on both buses again after 20 s"
  sleep "$(wall 10)"
  # The control bus cut in two (a broken cable) between vcan1 (A, the panel, four drives) and
  # vcan3 + vcan4 (B and the far drives, which stay joined). No frame crosses.
  cut() {
    cangw -D -s vcan1 -d vcan3 -e && cangw -D -s vcan3 -d vcan1 -e &&
      cangw -D -s vcan1 -d vcan4 -e && cangw -D -s vcan4 -d vcan1 -e || fail "cangw: the cut"
  }
  heal() {
    cangw -A -s vcan1 -d vcan3 -e && cangw -A -s vcan3 -d vcan1 -e &&
      cangw -A -s vcan1 -d vcan4 -e && cangw -A -s vcan4 -d vcan1 -e || fail "cangw: the heal"
  }
  cut  # A active: the standby's side cut off
  echo "guest: the control bus cut in two 273 s after the engage"
  sleep "$(wall 20)"
  heal
  echo "guest: the control bus whole again after 20 s"
  sleep "$(wall 10)"
  # B active first: A hung for 1 s (SIGSTOP; B takes over, and A comes back as the standby);
  # then the same cut leaves the active B with the far drives, the standby A with the panel and
  # the near ones.
  kill -STOP "$dpfw_pid"
  echo "guest: dpfw A hung (SIGSTOP) 303 s after the engage"
  sleep "$(wall 1)"
  kill -CONT "$dpfw_pid"
  echo "guest: dpfw A continued (SIGCONT) after 1 s"
  sleep "$(wall 14)"
  cut
  echo "guest: the control bus cut in two again 318 s after the engage (B active)"
  sleep "$(wall 20)"
  heal
  echo "guest: the control bus whole again after 20 s"
  hold_s=$((hold_s - 338))
fi
sleep "$(wall "$hold_s")"
"$dpctl" --key-dir "$keys" --if vcan1 --time-scale "$k" --timeout-s 10 status >"$log/status.out" 2>&1
finish
[ "$dpfw_rc" -eq 0 ] && [ "$plant_rc" -eq 0 ]

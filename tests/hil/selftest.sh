#!/usr/bin/env bash
# selftest.sh -- checks run_with_vcan.sh end to end.
# Usage: tests/hil/selftest.sh [--mode auto|host|vm]     (default: auto)
# Exits 0 only if every check passed.
set -uo pipefail

HIL_DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)
RUNNER=$HIL_DIR/run_with_vcan.sh
MODE_ARGS=()
[[ ${1:-} == --mode ]] && MODE_ARGS=(--mode "${2:?--mode needs a value}")

WORK=$(mktemp -d "${TMPDIR:-/tmp}/dp-hil-selftest.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
cd "$WORK" || exit 1   # cwd is shared into the VM: out.log appears here

FAILS=0
pass() { echo "selftest: PASS: $*"; }
fail() { echo "selftest: FAIL: $*"; FAILS=$((FAILS + 1)); }

# 1. Two frames (standard + extended id) on vcan0, captured by candump into a
#    file in the shared cwd.  Wait until candump's socket is registered
#    (/proc/net/can/rcvlist_all) instead of guessing a sleep: TCG is slow.
SCRIPT='
candump -L -n 2 vcan0 >out.log &
pid=$!
i=0
until grep -q vcan0 /proc/net/can/rcvlist_all 2>/dev/null || [ $i -ge 50 ]; do sleep 0.1; i=$((i+1)); done
sleep 0.2
cansend vcan0 123#DEADBEEF
cansend vcan0 12345678#00112233
ip link show vcan1 >/dev/null || exit 10
wait $pid
'
"$RUNNER" "${MODE_ARGS[@]}" --timeout 180 -- sh -c "$SCRIPT" 2>"$WORK/runner.err"
rc=$?
cat "$WORK/runner.err" >&2
if [[ $rc -eq 0 ]] && grep -q ' vcan0 123#DEADBEEF$' out.log && grep -q ' vcan0 12345678#00112233$' out.log; then
    pass "candump saw both frames (out.log on the host):"
    sed 's/^/    /' out.log
else
    fail "frame test (rc=$rc); out.log: $(cat out.log 2>/dev/null || echo '<missing>')"
fi
grep -q '^dp-hil: mode=' "$WORK/runner.err" && pass "runner reported its mode" || fail "no 'dp-hil: mode=' line"

# 2. Exit status propagation.
"$RUNNER" "${MODE_ARGS[@]}" --timeout 180 -- sh -c 'exit 3' 2>/dev/null
rc=$?
[[ $rc -eq 3 ]] && pass "exit status 3 propagated" || fail "expected exit status 3, got $rc"

# 3. Arguments with awkward characters and DP_* environment pass through intact.
out=$(DP_SELFTEST_VAR="x 'y' \$z" "$RUNNER" "${MODE_ARGS[@]}" --timeout 180 -- \
      sh -c 'printf "<%s>\n" "$@" "$DP_SELFTEST_VAR"' argv0 "a b" "it's" '$HOME' 2>/dev/null)
want=$(printf '<%s>\n' "a b" "it's" '$HOME' "x 'y' \$z")
[[ $out == "$want" ]] && pass "arguments and DP_* env passed intact" || fail "argument/env passing: got [$out]"

# 4. A hung command must fail (non-zero), never pass.
"$RUNNER" "${MODE_ARGS[@]}" --timeout 20 -- sleep 600 2>"$WORK/timeout.err"
rc=$?
if [[ $rc -ne 0 ]] && grep -q 'timed out' "$WORK/timeout.err"; then
    pass "timeout reported as failure (rc=$rc)"
else
    fail "timeout case: rc=$rc, stderr: $(cat "$WORK/timeout.err")"
fi

if [[ $FAILS -eq 0 ]]; then echo "selftest: all checks passed"; exit 0; fi
echo "selftest: $FAILS check(s) failed"
exit 1

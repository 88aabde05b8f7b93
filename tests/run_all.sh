#!/usr/bin/env bash
# The test command: set-up, build and every test suite. This is what .ci/run runs.
#
#   phase        preset         what
#   setup        -              toolchain/setup-host.sh (Debian packages; quick when present)
#   host         host           build (-O2, assertions on), then ctest -L unit
#   static       host           clang-tidy and clang-format on firmware/, hal/, sim_host/; cppcheck on firmware/, hal/
#   hil          host           ctest -L hil: real vcan (host, or a qemu VM with Debian's kernel)
#   slurm        host           ctest -L slurm: a capability campaign through single-node Slurm
#   asan         asan           build (ASan + UBSan, -O1) of firmware/, hal/, sim_host/ and their
#                               tests (benchmarks off), ctest -L unit
#   fuzz         fuzz           clang 14 libFuzzer targets (decoder, E2E, codec), ctest -L fuzz
#   aarch64      aarch64        cross build, ctest -L cross under qemu-aarch64 (the arm64 .deb too)
#   armhf        armhf          cross build, ctest -L cross under qemu-arm (the armhf .deb too;
#                               DP_ARMHF_TESTS=0: the firmware and HAL libraries and the .deb only)
#
# Every phase runs even if an earlier one failed, so one run shows everything; the exit status
# is non-zero if any phase failed. The last line is the total "N passed, N failed".
set -uo pipefail
cd "$(dirname "$0")/.."
src=$(pwd)
jobs=${DP_JOBS:-$(nproc)}
logdir=${DP_LOG_DIR:-$src/build/logs}
mkdir -p "$logdir"
# ccache (toolchain/setup-host.sh installs it; CMakeLists.txt uses it as the launcher): paths
# relative to this clone and no build-directory hash, so CI's fresh clones share the cache.
export CCACHE_BASEDIR="$src" CCACHE_NOHASHDIR=1

declare -a summary=()
total_pass=0
total_fail=0
failed_phases=0

now() { date +%s; }

# run_phase NAME CMD...: runs a phase, records its wall time and result.
run_phase() {
  local name=$1; shift
  local t0 rc
  t0=$(now)
  echo
  echo "=================== phase: $name ==================="
  "$@"
  rc=$?
  local dt=$(( $(now) - t0 ))
  if [[ $rc -eq 0 ]]; then
    summary+=("$(printf '%-8s %5ss  ok  (%s GB free)' "$name" "$dt" "$(free_gb)")")
  else
    summary+=("$(printf '%-8s %5ss  FAILED (exit %s)  (%s GB free)' "$name" "$dt" "$rc" "$(free_gb)")")
    failed_phases=$((failed_phases + 1))
  fi
  return 0
}

build() { # build PRESET
  cmake --preset "$1" >"$logdir/configure-$1.log" 2>&1 || { cat "$logdir/configure-$1.log"; return 1; }
  cmake --build --preset "$1" -j "$jobs" >"$logdir/build-$1.log" 2>&1 \
    || { tail -n 80 "$logdir/build-$1.log"; echo "full build log: $logdir/build-$1.log"; return 1; }
  echo "built preset $1 ($(grep -c '^\[' "$logdir/build-$1.log") build steps; log $logdir/build-$1.log)"
}

tests() { # tests TEST_PRESET: runs ctest, prints its summary, adds its counts to the totals.
  local log="$logdir/ctest-$1.log" rc
  ctest --preset "$1" 2>&1 | tee "$log"
  rc=${PIPESTATUS[0]}
  # "100% tests passed, 0 tests failed out of 17"
  local line n f
  line=$(grep -E 'tests passed, [0-9]+ tests? failed out of [0-9]+' "$log" | tail -n 1)
  if [[ -n $line ]]; then
    n=$(sed -E 's/.*out of ([0-9]+).*/\1/' <<<"$line")
    f=$(sed -E 's/.* ([0-9]+) tests? failed.*/\1/' <<<"$line")
    total_pass=$((total_pass + n - f))
    total_fail=$((total_fail + f))
    [[ $f -eq 0 ]] || digest_failures "$1" "$log"
  else
    echo "ctest preset $1 ran no test" >&2
    total_fail=$((total_fail + 1))
    rc=1
  fi
  return "$rc"
}

# CI keeps only the tail of this script's output, so the summary repeats, for every failed test,
# its name and the lines of its output that say why (a failed assertion, FAIL, NOT MET, an
# error): the cause of a failure in an early phase then survives the later phases' output.
declare -a failures=()
digest_failures() { # digest_failures TEST_PRESET LOG
  local name why
  while read -r name; do
    why=$(awk -v t="$name" '
        index($0, "Test #") && index($0, ": " t " ") { on = 1; next }
        on && /^ *(Start|[0-9]+\/[0-9]+ Test) / { on = 0 }
        on && /(FAIL|Failure|NOT MET|error|Error|[Ee]xpected|Which is|overrun)/ { print; if (++k == 6) exit }
      ' "$2" | cut -c1-240)
    failures+=("$1: $name")
    [[ -z $why ]] || while IFS= read -r l; do failures+=("    $l"); done <<<"$why"
  done < <(sed -n '/The following tests FAILED:/,$p' "$2" | sed -nE 's/^[[:space:]]+[0-9]+ - ([^ ]+) .*/\1/p')
}

phase_setup()   { toolchain/setup-host.sh; }
phase_host()    { build host && tests host-unit; }
phase_static()  { [[ -f build/host/build.ninja ]] || build host || return 1; tests host-static; }
phase_hil()     { [[ -f build/host/build.ninja ]] || build host || return 1; tests host-hil; }
phase_slurm()   { [[ -f build/host/build.ninja ]] || build host || return 1; tests host-slurm; }
phase_asan()    { build asan && tests asan-unit; }
phase_fuzz()    { build fuzz && tests fuzz; }
phase_aarch64() { build aarch64 && tests aarch64-cross; }
phase_armhf() {
  if [[ ${DP_ARMHF_TESTS:-1} == 1 ]]; then
    build armhf && tests armhf-cross
  else
    cmake --preset armhf >"$logdir/configure-armhf.log" 2>&1 || { cat "$logdir/configure-armhf.log"; return 1; }
    cmake --build --preset armhf -j "$jobs" --target dp_firmware_all >"$logdir/build-armhf.log" 2>&1 \
      || { tail -n 80 "$logdir/build-armhf.log"; return 1; }
    echo "armhf: firmware and HAL libraries build (DP_ARMHF_TESTS=0: unit tests left out)"
    tests armhf-package  # the armhf .deb of dpfw (tests/unit/install/check_deb.sh)
  fi
}

# Free disk where the builds go: a full disk fails a phase with "No space left on device" in
# the middle of a compile (seen in CI on 2026-12-24, asan and both cross phases). The builds
# take about 9 GB with ccache's own (measured 2026-12-24), so below 12 GB this says so at once.
free_gb() { df -Pk "$src" | awk 'NR==2 {printf "%d", $4 / 1048576}'; }
echo "disk: $(free_gb) GB free on $(df -P "$src" | awk 'NR==2 {print $6}') for $src"
if [[ $(free_gb) -lt 12 ]]; then
  echo "disk: WARNING under 12 GB free; the builds need about 9 GB and may fail for space" >&2
fi

t_start=$(now)
run_phase setup phase_setup
if [[ $failed_phases -ne 0 ]]; then
  echo "set-up failed; nothing else can run" >&2
  exit 1
fi
run_phase host phase_host
run_phase static phase_static
run_phase hil phase_hil
run_phase slurm phase_slurm
run_phase asan phase_asan
run_phase fuzz phase_fuzz
run_phase aarch64 phase_aarch64
run_phase armhf phase_armhf

echo
echo "=================== summary ==================="
printf '%s\n' "${summary[@]}"
if [[ ${#failures[@]} -gt 0 ]]; then
  echo "failed tests (name, then the lines of its output that say why):"
  printf '  %s\n' "${failures[@]}"
fi
echo "total wall time: $(( $(now) - t_start )) s"
echo "disk: build/ $(du -sh build 2>/dev/null | cut -f1), $(free_gb) GB free at the end"
echo "$total_pass passed, $total_fail failed"
[[ $failed_phases -eq 0 && $total_fail -eq 0 ]]

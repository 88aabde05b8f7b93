#!/usr/bin/env bash
# Proves both guards of the firmware rules (-fno-exceptions -fno-rtti) still bite:
# 1. the force-included build_guard.hpp stops a compile with exceptions or RTTI enabled, and
#    lets a compile with both flags through;
# 2. dp_check_firmware_targets() refuses to configure a firmware target without the flags.
set -uo pipefail
src=$1
cxx=${CXX:-g++}
guard="$src/hal/base/build_guard.hpp"
fail=0
try() { # try EXPECT(pass|fail) FLAGS...
  local expect=$1; shift
  if echo 'int main() { return 0; }' | "$cxx" -std=c++20 -fsyntax-only -x c++ -include "$guard" "$@" - 2>/dev/null; then
    got=pass
  else
    got=fail
  fi
  if [[ $got == "$expect" ]]; then echo "ok: compile with [$*] -> $got"; else echo "WRONG: compile with [$*] -> $got, expected $expect"; fail=1; fi
}
try pass -fno-exceptions -fno-rtti
try fail -fno-rtti
try fail -fno-exceptions
try fail

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if out=$(cmake -S "$src/tests/static/firmware_flags_probe" -B "$tmp" -DDP_REAL_SOURCE_DIR="$src" 2>&1); then
  echo "WRONG: a firmware target without dp_firmware_flags configured"; fail=1
elif grep -q "does not use dp_firmware_flags" <<<"$out"; then
  echo "ok: configure refuses a firmware target without dp_firmware_flags"
else
  echo "WRONG: configure failed for another reason:"; echo "$out"; fail=1
fi
exit $fail

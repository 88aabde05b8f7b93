#!/usr/bin/env bash
# The install tree of dpfw (issue 15): `cmake --install BUILD --component dpfw --prefix /usr` into
# a DESTDIR gives exactly the expected files with the expected modes (the vessel packages' files
# from the source tree's packages), the unit passes `systemd-analyze verify`, and the installed
# dpfw accepts the installed vessel package and site file (--check-vessel), and says its version.
#   check_install.sh BUILD_DIR SOURCE_DIR
set -u
build=$1 src=$2
. "$(dirname "$0")/expected_files.sh"
dest=$(mktemp -d "${TMPDIR:-/tmp}/dpfw-install.XXXXXX")
trap 'rm -rf "$dest"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

DESTDIR=$dest cmake --install "$build" --component dpfw --prefix /usr >/dev/null || { echo "FAIL: cmake --install"; exit 1; }

expected=$(mktemp)
expected_files "$src" >"$expected"
got=$(cd "$dest" && find . \( -type f -o -type l \) -printf '%m %P\n' | sort -k2)
if diff <(echo "$got") "$expected" >/dev/null; then
  echo "ok: $(wc -l <"$expected") files, each with its mode"
else
  fail "install tree differs (< installed, > expected):"; diff <(echo "$got") "$expected"
fi
rm -f "$expected"
# Installed config files are byte-identical to their sources.
cmp -s "$dest/etc/dpfw/vessel/thrusters.json" "$src/firmware/config/vessels/paper_ship_76m/thrusters.json" ||
  fail "etc/dpfw/vessel differs from the package"

# The unit, with its ExecStart pointed into the DESTDIR (verify checks the binary exists).
unit=$(mktemp -d)/dpfw.service
sed "s#/usr/bin/dpfw#$dest/usr/bin/dpfw#" "$dest/usr/lib/systemd/system/dpfw.service" >"$unit"
if out=$(systemd-analyze verify --man=no "$unit" 2>&1); then echo "ok: systemd-analyze verify"
else fail "systemd-analyze verify: $out"; fi
exposure=$(systemd-analyze security --offline=true "$unit" 2>/dev/null | sed -n 's/.*Overall exposure level for dpfw.service: \([0-9.]*\).*/\1/p')
echo "systemd-analyze security: exposure ${exposure:-?}"
rm -rf "$(dirname "$unit")"

# The installed program with the installed files, as the unit starts it (no bus opened).
if out=$("$dest/usr/bin/dpfw" --check-vessel "$dest/etc/dpfw/vessel" --config "$dest/etc/dpfw/dpfw.json" 2>&1) &&
   echo "$out" | grep -q ': OK$' && echo "$out" | grep -q '^vessel paper_ship_76m:'; then
  echo "ok: installed dpfw --check-vessel /etc/dpfw/vessel --config /etc/dpfw/dpfw.json"
else fail "installed dpfw --check-vessel: $out"; fi
v=$("$dest/usr/bin/dpfw" --version)
case $v in "dpfw 0."*"+"*) echo "ok: $v" ;; *) fail "dpfw --version: $v" ;; esac
[ $fails -eq 0 ] && echo "install tree: all checks passed"
exit $((fails > 0))

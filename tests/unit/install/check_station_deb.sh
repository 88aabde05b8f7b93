#!/usr/bin/env bash
# The Debian package of the operator station (issue 18): `cpack` in BUILD_DIR makes
# dp-station_<version>_amd64.deb beside dpfw's. Checked: control fields, conffiles (the vessel
# package under /etc/dp-station), maintainer scripts, files with modes, owners, the stripped
# binary, the unit (systemd-analyze verify), lintian (tests/unit/install/lintian-explained.txt),
# and the postinst run into a scratch root: it makes the users file (mode 600, a header and no
# user) and the key directory (700); dp-station passwd then adds an operator, a second postinst
# (an upgrade) keeps it, and the installed dp-station loads the installed vessel and the file.
#   check_station_deb.sh BUILD_DIR SOURCE_DIR
set -u
build=$1 src=$2
out=$(mktemp -d "${TMPDIR:-/tmp}/dp-station-deb.XXXXXX")
trap 'rm -rf "$out"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

(cd "$build" && cpack --config CPackConfig.cmake -B "$out" >"$out/cpack.log" 2>&1) ||
  { cat "$out/cpack.log"; echo "FAIL: cpack"; exit 1; }
deb=$(ls "$out"/dp-station_*_amd64.deb 2>/dev/null | head -1)
[ -n "$deb" ] || { ls "$out"; echo "FAIL: no dp-station_*_amd64.deb"; exit 1; }
echo "package: $(basename "$deb") ($(stat -c %s "$deb") bytes)"
field() { dpkg-deb -f "$deb" "$1"; }
[ "$(field Package)" = dp-station ] || fail "Package: $(field Package)"
[ "$(field Architecture)" = amd64 ] || fail "Architecture: $(field Architecture)"
case "$(field Description)" in "DP operator station"*) echo "ok: Description" ;; *) fail "Description: $(field Description)" ;; esac
case "$(field Depends)" in *libstdc++6*libcpp-httplib0.11*libssl3*) echo "ok: Depends $(field Depends)" ;; *) fail "Depends: $(field Depends)" ;; esac

ctl="$out/control"
mkdir -p "$ctl" && dpkg-deb -e "$deb" "$ctl"
expected_conf=$(for f in "$src"/firmware/config/vessels/paper_ship_76m/*; do echo "/etc/dp-station/vessel/$(basename "$f")"; done | sort)
if [ "$(sort "$ctl/conffiles")" = "$expected_conf" ]; then echo "ok: conffiles: the vessel package ($(wc -l <"$ctl/conffiles"))"
else fail "conffiles:"; diff <(sort "$ctl/conffiles") <(echo "$expected_conf"); fi
for s in postinst postrm; do
  [ -x "$ctl/$s" ] && sh -n "$ctl/$s" && echo "ok: $s" || fail "maintainer script $s"
done

root="$out/root"
mkdir -p "$root" && dpkg-deb -x "$deb" "$root"
expected=$( { for f in "$src"/firmware/config/vessels/paper_ship_76m/*; do echo "644 etc/dp-station/vessel/$(basename "$f")"; done
              echo "755 usr/bin/dp-station"
              echo "644 usr/lib/systemd/system/dp-station.service"
              echo "644 usr/lib/sysusers.d/dp-station.conf"
              echo "644 usr/share/doc/dp-station/README.md"
              echo "644 usr/share/doc/dp-station/changelog.gz"
              echo "644 usr/share/doc/dp-station/copyright"; } | sort -k2)
got=$(cd "$root" && find . -type f -printf '%m %P\n' | sort -k2)
if [ "$got" = "$expected" ]; then echo "ok: $(echo "$got" | wc -l) files, each with its mode"
else fail "package files differ (< package, > expected):"; diff <(echo "$got") <(echo "$expected"); fi
owners=$(dpkg-deb -c "$deb" | awk '{print $2}' | sort -u)
[ "$owners" = "root/root" ] && echo "ok: every file root/root" || fail "owners: $owners"
desc=$(file -b "$root/usr/bin/dp-station")
case $desc in *x86-64*"not stripped"*) fail "dp-station not stripped" ;; *x86-64*stripped*) echo "ok: dp-station: x86-64, stripped" ;; *) fail "dp-station: $desc" ;; esac

unit=$(mktemp -d)/dp-station.service
sed "s#/usr/bin/dp-station#$root/usr/bin/dp-station#" "$root/usr/lib/systemd/system/dp-station.service" >"$unit"
if out_v=$(systemd-analyze verify --man=no "$unit" 2>&1); then echo "ok: systemd-analyze verify"
else fail "systemd-analyze verify: $out_v"; fi
exposure=$(systemd-analyze security --offline=true "$unit" 2>/dev/null | sed -n 's/.*Overall exposure level for dp-station.service: \([0-9.]*\).*/\1/p')
echo "systemd-analyze security: exposure ${exposure:-?}"
rm -rf "$(dirname "$unit")"

if command -v lintian >/dev/null 2>&1; then
  explained="$src/tests/unit/install/lintian-explained.txt"
  tags=$(lintian --no-cfg --suppress-tags-from-file <(grep -v '^#' "$explained" | awk '{print $1}') "$deb" 2>&1 | grep -E '^[EW]: ' || true)
  if [ -z "$tags" ]; then echo "ok: lintian: no error, no warning beyond the explained tags"
  else fail "lintian:"; echo "$tags"; fi
fi

# The postinst's files, made in a scratch root (its paths rewritten; no user creation there).
scratch="$out/scratch"
mkdir -p "$scratch/etc/dp-station"
sed -e "s#/etc/dp-station#$scratch/etc/dp-station#g" -e 's#systemd-sysusers dp-station.conf#true#' \
    -e 's#getent passwd dp-station#false#' "$ctl/postinst" >"$out/postinst"
sh "$out/postinst" configure || fail "postinst configure"
users="$scratch/etc/dp-station/users"
[ "$(stat -c %a "$users" 2>/dev/null)" = 600 ] && echo "ok: postinst made the users file, mode 600" || fail "users file: $(ls -l "$users" 2>&1)"
[ "$(grep -vc '^#' "$users")" = 0 ] && echo "ok: the users file holds no user (nothing in the repository)" || fail "users file not empty"
[ "$(stat -c %a "$scratch/etc/dp-station/keys" 2>/dev/null)" = 700 ] && echo "ok: postinst made the key directory, mode 700" || fail "key directory"
printf 'pw for the test\n' | "$root/usr/bin/dp-station" passwd --users "$users" operator1 >/dev/null || fail "dp-station passwd"
[ "$(stat -c %a "$users")" = 600 ] && [ "$(grep -c '^operator1:pbkdf2-sha256:' "$users")" = 1 ] &&
  echo "ok: dp-station passwd added operator1, the file still mode 600" || fail "after passwd: $(cat "$users")"
sh "$out/postinst" configure && grep -q '^operator1:' "$users" &&
  echo "ok: the postinst of an upgrade keeps the operators" || fail "postinst again lost the users"
# The installed program loads the installed vessel and the users file (a replay of the
# committed log stands in for the bus; it exits on SIGTERM).
log="$out/replay.log"
xz -dc "$src/tests/station/data/paper_move_hil_90s.log.xz" >"$log"
"$root/usr/bin/dp-station" --vessel "$root/etc/dp-station/vessel" --replay "$log" --users "$users" \
  --port 0 >"$out/station.out" 2>&1 &
pid=$!
for _ in $(seq 1 50); do grep -q "http://" "$out/station.out" && break; sleep 0.1; done
kill -TERM "$pid" 2>/dev/null; wait "$pid"; rc=$?
grep -q "paper_ship_76m on replay of vcan1, viewer, 1 operator(s)" "$out/station.out" && [ $rc -eq 0 ] &&
  echo "ok: the installed dp-station loads the installed vessel and the users file" ||
  fail "installed dp-station: exit $rc: $(cat "$out/station.out")"
[ $fails -eq 0 ] && echo "package: all checks passed"
exit $((fails > 0))

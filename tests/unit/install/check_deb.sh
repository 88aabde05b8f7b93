#!/usr/bin/env bash
# The Debian package of dpfw (issue 15): `cpack` in BUILD_DIR makes dpfw_<version>_<ARCH>.deb;
# its control fields (name, version = project version + commit, architecture, depends), its
# conffiles (everything under /etc/dpfw), its maintainer scripts, its files (the install
# component dpfw: the same list as check_install.sh) and the machine of its binaries are checked;
# lintian, when installed, must report no error and no warning beyond the tags explained in
# tests/unit/install/lintian-explained.txt (each with its reason).
#   check_deb.sh BUILD_DIR SOURCE_DIR ARCH
set -u
build=$1 src=$2 arch=$3
. "$(dirname "$0")/expected_files.sh"
out=$(mktemp -d "${TMPDIR:-/tmp}/dpfw-deb.XXXXXX")
trap 'rm -rf "$out"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

(cd "$build" && cpack --config CPackConfig.cmake -B "$out" >"$out/cpack.log" 2>&1) ||
  { cat "$out/cpack.log"; echo "FAIL: cpack"; exit 1; }
deb=$(ls "$out"/dpfw_*_"$arch".deb 2>/dev/null | head -1)
[ -n "$deb" ] || { ls "$out"; echo "FAIL: no dpfw_*_$arch.deb"; exit 1; }
echo "package: $(basename "$deb") ($(stat -c %s "$deb") bytes)"

field() { dpkg-deb -f "$deb" "$1"; }
[ "$(field Package)" = dpfw ] || fail "Package: $(field Package)"
[ "$(field Architecture)" = "$arch" ] || fail "Architecture: $(field Architecture)"
case "$(field Version)" in 0.*+g*|0.*+unknown) echo "ok: Version $(field Version)" ;; *) fail "Version: $(field Version)" ;; esac
case "$(field Depends)" in *libc6*libstdc++6*) echo "ok: Depends $(field Depends)" ;; *) fail "Depends: $(field Depends)" ;; esac

ctl="$out/control"
mkdir -p "$ctl" && dpkg-deb -e "$deb" "$ctl"
expected_conf=$( { echo /etc/dpfw/dpfw.json
                   for f in "$src"/firmware/config/vessels/paper_ship_76m/*; do echo "/etc/dpfw/vessel/$(basename "$f")"; done; } | sort)
if [ "$(sort "$ctl/conffiles")" = "$expected_conf" ]; then echo "ok: conffiles: every file under /etc/dpfw ($(wc -l <"$ctl/conffiles"))"
else fail "conffiles:"; diff <(sort "$ctl/conffiles") <(echo "$expected_conf"); fi
for s in postinst prerm postrm; do
  [ -x "$ctl/$s" ] && sh -n "$ctl/$s" && echo "ok: $s" || fail "maintainer script $s"
done

# Files: what cmake --install --component dpfw gives (expected_files.sh), modes included.
expected=$(expected_files "$src")
root="$out/root"
mkdir -p "$root" && dpkg-deb -x "$deb" "$root"
got=$(cd "$root" && find . -type f -printf '%m %P\n' | sort -k2)
if [ "$got" = "$expected" ]; then echo "ok: $(echo "$got" | wc -l) files, each with its mode"
else fail "package files differ (< package, > expected):"; diff <(echo "$got") <(echo "$expected"); fi
owners=$(dpkg-deb -c "$deb" | awk '{print $2}' | sort -u)
[ "$owners" = "root/root" ] && echo "ok: every file root/root" || fail "owners: $owners"

# The binaries are for the package's architecture (and stripped).
case $arch in amd64) machine="x86-64" ;; arm64) machine="ARM aarch64" ;; armhf) machine="ARM, EABI5" ;; esac
for b in dpfw dpctl; do
  desc=$(file -b "$root/usr/bin/$b")
  case $desc in *"$machine"*stripped*) case $desc in *"not stripped"*) fail "$b not stripped" ;; *) echo "ok: $b: $machine, stripped" ;; esac ;;
                *) fail "$b: $desc" ;; esac
done

if command -v lintian >/dev/null 2>&1; then
  explained="$src/tests/unit/install/lintian-explained.txt"
  tags=$(lintian --no-cfg --suppress-tags-from-file <(grep -v '^#' "$explained" | awk '{print $1}') "$deb" 2>&1 | grep -E '^[EW]: ' || true)
  if [ -z "$tags" ]; then echo "ok: lintian: no error, no warning beyond $(grep -vc '^#' "$explained") explained tags"
  else fail "lintian:"; echo "$tags"; fi
else
  echo "lintian: not installed (toolchain/setup-host.sh installs it): not run"
fi
[ $fails -eq 0 ] && echo "package: all checks passed"
exit $((fails > 0))

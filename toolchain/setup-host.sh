#!/usr/bin/env bash
# Installs every Debian package the build, the tests, the HIL harness, the plots and the cross
# builds need. Idempotent: when everything is present it only checks (well under a second).
# Run as root on Debian 12 (bookworm).
set -euo pipefail

packages=(
  # build
  cmake ninja-build g++ git pkg-config ccache
  libeigen3-dev libgtest-dev libgmock-dev googletest libbenchmark-dev
  nlohmann-json3-dev libtomlplusplus-dev coinor-libipopt-dev libcli11-dev
  # dp-station (the operator station): HTTP server (built with OpenSSL, zlib, brotli)
  libcpp-httplib-dev
  # static checks
  clang-tidy clang-format cppcheck
  # fuzz preset: clang 14 with libFuzzer and the sanitizer runtimes
  clang-14 libclang-rt-14-dev
  # cross builds (aarch64, armhf) and their unit tests under qemu-user
  g++-aarch64-linux-gnu g++-arm-linux-gnueabihf qemu-user
  # HIL harness: qemu VM with Debian's stock kernel, busybox initramfs, can-utils, tc (netem)
  qemu-system-x86 busybox-static can-utils cpio iproute2 kmod xz-utils zstd
  # the arm64 VM of the arm64 package's closed-loop test (qemu-system-aarch64; its kernel and
  # busybox come from Debian's arm64 archive through the harness's private apt lists)
  qemu-system-arm
  # the install tree test: systemd-analyze verify / security of the dpfw unit
  systemd
  # the Debian package test: lintian on the dpfw .deb (tests/unit/install/check_deb.sh)
  lintian
  # capability campaigns through a single-node Slurm (tests/slurm): controller, node, munge
  slurm-wlm munge
  # dp-station's page in a real browser: headless Chromium driven through chromedriver
  chromium chromium-driver python3-selenium
  # plots, bus decoding (scripts run under /usr/bin/python3)
  python3 python3-numpy python3-matplotlib python3-can python3-canmatrix
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "setup-host: all ${#packages[@]} packages present"
  exit 0
fi

if [[ $(id -u) -ne 0 ]]; then
  echo "setup-host: missing packages (${missing[*]}); run as root to install them" >&2
  exit 1
fi
echo "setup-host: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
log=$(mktemp /tmp/setup-host.XXXXXX.log)
if ! { apt-get update -qq && apt-get install -y -qq --no-install-recommends "${missing[@]}"; } >"$log" 2>&1; then
  tail -n 30 "$log" >&2
  echo "setup-host: apt-get failed; full log in $log" >&2
  exit 1
fi
echo "setup-host: done (log in $log)"

#!/usr/bin/env bash
# run_with_vcan.sh -- run a command with virtual CAN interfaces vcan0 and vcan1 up.
#
# Usage: tests/hil/run_with_vcan.sh [--share DIR]... [--timeout SECONDS]
#            [--mode auto|host|vm] [--clock real|virtual] [--env NAME[=VALUE]]...
#            [--libs-for FILE]... [--forward HOST_PORT:GUEST_PORT]... [--arch amd64|arm64]
#            [--vcan-echo] -- COMMAND [ARGS...]
#
# Modes:
#   host  The host kernel supports vcan (root, vcan module loadable).  vcan0/1
#         are created in a private network namespace (unshare -n) so concurrent
#         runs cannot clash and the links vanish with the namespace.  Without
#         unshare it falls back to the global namespace, serialised by a lock.
#   vm    Boot Debian's stock kernel under qemu (TCG, no KVM needed) with a
#         busybox initramfs, create vcan0/1 there and run the command.  Host
#         directories (cwd, the command's directory, --share DIRs) are shared
#         via virtio-9p and mounted at the same absolute paths, so inputs and
#         outputs (logs, CSVs) are the host's own files; so are the
#         directories of absolute paths given as arguments.  The shared libraries
#         of the command (and of any ELF file named on the command line or via
#         --libs-for) are copied into the initramfs.  Bare command names are
#         resolved in the guest: busybox applets, bash, can-utils, iproute2 ip;
#         other host ELF programs found on PATH are copied in with their libs.
#   auto  host if it works, else vm (default).
#
# --forward (issue 18: the operator station's page, served in the guest, read by a browser on
# the host): vm mode gives the guest a user-mode network (qemu -netdev user, restrict=on: the
# guest reaches nothing outside) with eth0 at 10.0.2.15 and forwards 127.0.0.1:HOST_PORT on the
# host to GUEST_PORT in the guest. Host mode runs in the global network namespace instead of a
# private one, so the port is the host's own.
#
# --arch arm64 (issue 15: the arm64 package on an arm64 machine; vm mode only): the guest is a
# qemu-system-aarch64 "virt" machine with Debian's stock arm64 kernel (the package that
# linux-image-arm64 depends on) and Debian's arm64 busybox-static, both fetched with apt through
# a private apt state for arm64 in the cache (the host's dpkg and apt configuration stay as they
# are), and the arm64 C and C++ run-time of the cross toolchain (/usr/aarch64-linux-gnu/lib).
# Nothing of the host's userland goes in (no bash, can-utils or tc: the command is an arm64
# program or a busybox sh script); /bin/sh is busybox ash.
#
# --vcan-echo (issue 13's bus faults): vcan loaded with echo=1, so a sent frame reaches the other
# sockets through the interface's qdisc and the driver's echo, as a real bus delivers it,
# instead of the CAN core's local loopback before the qdisc. Only then does a netem qdisc on
# the interface (loss, delay, corruption) act on what the receivers get. Host mode: the loaded
# vcan module must already have echo=1 (/sys/module/vcan/parameters/echo), else it refuses.
#
# Clock (vm mode only; host mode always runs in real time):
#   real     the guest's clocks follow the host's (qemu TCG, 2 vCPUs by default): emulation
#            speed and host load show up as wake-up lateness in the guest.
#   virtual  deterministic lock-step time: one vCPU, single-threaded TCG and
#            -icount shift=S,sleep=off. The guest's clocks advance 2^S ns per executed guest
#            instruction (S = DP_HIL_ICOUNT_SHIFT, default 0: a 1e9 instructions/s machine),
#            and jump to the next timer when every task sleeps. A program's cycle costs what
#            its instructions cost on that virtual CPU, whatever the host's load, and idle
#            time costs no wall time, so a mostly idle 10 Hz control loop runs many times
#            faster than real time. Boot to command: about 2.5 s of guest time.
#
# Exit status: the command's status.  Harness failures (no qemu, no kernel,
# guest setup failure, timeout, crash) exit non-zero (125 unless the command's
# status is known) with a "dp-hil: ERROR" message; the full console log path
# is printed.  The runner never exits 0 without having run the command.
#
# Environment knobs: DP_HIL_CACHE (cache dir, default
# ${XDG_CACHE_HOME:-$HOME/.cache}/dp-hil), DP_HIL_MEM (MiB, 1024), DP_HIL_SMP
# (vCPUs, 2), DP_HIL_KERNEL_DEB (use this linux-image .deb instead of
# apt-get download), DP_HIL_KEEP=1 (keep the per-run dir), DP_HIL_QEMU,
# DP_HIL_NO_NETNS=1 (host mode: use the global namespace), DP_HIL_KERNEL_ARGS, DP_HIL_ARCH
# (default of --arch).
# Passed into the guest: DP_*, GTEST_*, CTEST_*, and --env names.
set -euo pipefail

HIL_DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)
SELF=$HIL_DIR/$(basename "${BASH_SOURCE[0]}")
PROG=dp-hil

die() { echo "$PROG: ERROR: $*" >&2; exit 125; }
# set -e safety net: say where an unexpected failure happened.
trap 'echo "$PROG: ERROR: internal error (status $?) at line $LINENO: $BASH_COMMAND" >&2' ERR
note() { echo "$PROG: $*" >&2; }

usage() {
    sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "${BASH_SOURCE[0]}" >&2
    exit 2
}

# Note: with pipefail, never pipe into a reader that exits early (head, awk
# exit): the writer's SIGPIPE would abort the script under set -e.

# ---------------------------------------------------------------- arguments
MODE=auto
TIMEOUT=600
CLOCK=real
SHARES=()
EXTRA_ENV=()
LIBS_FOR=()
FORWARDS=()
ARCH=${DP_HIL_ARCH:-amd64}
VCAN_ECHO=0
while [[ $# -gt 0 ]]; do
    case $1 in
        --share) [[ $# -ge 2 ]] || usage; SHARES+=("$2"); shift 2 ;;
        --share=*) SHARES+=("${1#*=}"); shift ;;
        --timeout) [[ $# -ge 2 ]] || usage; TIMEOUT=$2; shift 2 ;;
        --timeout=*) TIMEOUT=${1#*=}; shift ;;
        --mode) [[ $# -ge 2 ]] || usage; MODE=$2; shift 2 ;;
        --mode=*) MODE=${1#*=}; shift ;;
        --clock) [[ $# -ge 2 ]] || usage; CLOCK=$2; shift 2 ;;
        --clock=*) CLOCK=${1#*=}; shift ;;
        --env) [[ $# -ge 2 ]] || usage; EXTRA_ENV+=("$2"); shift 2 ;;
        --env=*) EXTRA_ENV+=("${1#*=}"); shift ;;
        --libs-for) [[ $# -ge 2 ]] || usage; LIBS_FOR+=("$2"); shift 2 ;;
        --libs-for=*) LIBS_FOR+=("${1#*=}"); shift ;;
        --forward) [[ $# -ge 2 ]] || usage; FORWARDS+=("$2"); shift 2 ;;
        --forward=*) FORWARDS+=("${1#*=}"); shift ;;
        --arch) [[ $# -ge 2 ]] || usage; ARCH=$2; shift 2 ;;
        --arch=*) ARCH=${1#*=}; shift ;;
        --vcan-echo) VCAN_ECHO=1; shift ;;
        -h|--help) usage ;;
        --) shift; break ;;
        *) echo "$PROG: unknown option: $1" >&2; usage ;;
    esac
done
[[ $# -ge 1 ]] || { echo "$PROG: no command given" >&2; usage; }
[[ $MODE =~ ^(auto|host|vm)$ ]] || die "--mode must be auto, host or vm (got '$MODE')"
[[ $CLOCK =~ ^(real|virtual)$ ]] || die "--clock must be real or virtual (got '$CLOCK')"
[[ $ARCH =~ ^(amd64|arm64)$ ]] || die "--arch must be amd64 or arm64 (got '$ARCH')"
if [[ $ARCH == arm64 ]]; then
    # The host runs x86_64 programs only: an arm64 guest is always a VM.
    [[ $MODE == host ]] && die "--arch arm64 runs in a VM; --mode host cannot run it"
    MODE=vm
fi
[[ $TIMEOUT =~ ^[0-9]+$ && $TIMEOUT -gt 0 ]] || die "--timeout must be a positive integer (got '$TIMEOUT')"
for f in "${FORWARDS[@]}"; do
    [[ $f =~ ^[0-9]+:[0-9]+$ ]] || die "--forward must be HOST_PORT:GUEST_PORT (got '$f')"
done
# A forwarded port must be reachable from the host: no private namespace in host mode.
[[ ${#FORWARDS[@]} -eq 0 ]] || export DP_HIL_NO_NETNS=1

# ---------------------------------------------------------------- host mode
HOST_REASON=""
HOST_NETNS=0
host_probe() {
    if [[ $EUID -ne 0 ]]; then HOST_REASON="not root"; return 1; fi
    if ! command -v ip >/dev/null; then HOST_REASON="no 'ip' (iproute2)"; return 1; fi
    if [[ $VCAN_ECHO -eq 1 ]]; then
        modprobe -q vcan echo=1 2>/dev/null || true
    else
        modprobe -q vcan 2>/dev/null || true
    fi
    modprobe -q can_raw 2>/dev/null || true
    if [[ $VCAN_ECHO -eq 1 && $(cat /sys/module/vcan/parameters/echo 2>/dev/null) != Y ]]; then
        HOST_REASON="--vcan-echo: the host's vcan module is loaded without echo=1"
        return 1
    fi
    local err
    if [[ ${DP_HIL_NO_NETNS:-0} != 1 ]] && unshare --net true 2>/dev/null; then
        # Probe inside a throw-away namespace: touches no global state.
        HOST_NETNS=1
        err=$(unshare --net ip link add dev vcan0 type vcan 2>&1) && return 0
    else
        HOST_NETNS=0
        local probe="dphil$$"
        probe=${probe:0:15}
        if err=$(ip link add dev "$probe" type vcan 2>&1); then
            ip link del dev "$probe" 2>/dev/null || true
            return 0
        fi
    fi
    HOST_REASON="'ip link add type vcan' failed: ${err//$'\n'/ }"
    return 1
}

run_host() {
    if [[ $HOST_NETNS -eq 1 ]]; then
        note "mode=host (private network namespace) clock=real"
        # Setup failures exit 125 before the command is exec'd.
        local rc=0
        unshare --net -- bash -c '
            set -e
            ip link set lo up
            for i in 0 1; do
                ip link add dev vcan$i type vcan && ip link set vcan$i up ||
                    { echo "dp-hil: ERROR: cannot bring up vcan$i in netns" >&2; exit 125; }
            done
            exec timeout -k 10 "$@"' dp-hil "$TIMEOUT" "$@" || rc=$?
        host_exit "$rc"
    fi
    # No unshare: global namespace.  Serialise runs with a lock (ctest should
    # mark these tests RUN_SERIAL anyway); remove only links we created.
    note "mode=host (global network namespace, serialised by lock) clock=real"
    local lock=/tmp/dp-hil-host.lock
    [[ -d /run/lock && -w /run/lock ]] && lock=/run/lock/dp-hil-host.lock
    exec 8>"$lock"
    flock 8
    local created=()
    cleanup_host() { local l; for l in "${created[@]}"; do ip link del dev "$l" 2>/dev/null || true; done; }
    trap cleanup_host EXIT
    trap 'exit 143' TERM
    trap 'exit 130' INT
    local i
    for i in 0 1; do
        if ! ip link show dev "vcan$i" >/dev/null 2>&1; then
            ip link add dev "vcan$i" type vcan || die "cannot create vcan$i"
            created+=("vcan$i")
        fi
        ip link set "vcan$i" up || die "cannot bring up vcan$i"
    done
    local rc=0
    timeout -k 10 "$TIMEOUT" "$@" || rc=$?
    host_exit "$rc"
}
host_exit() {
    [[ $1 -eq 124 ]] && echo "$PROG: ERROR: command timed out after ${TIMEOUT}s (or exited with 124)" >&2
    exit "$1"
}

if [[ $MODE != vm ]]; then
    if host_probe; then
        run_host "$@"
    elif [[ $MODE == host ]]; then
        die "--mode host requested but host has no usable vcan: $HOST_REASON"
    fi
fi
[[ -n $HOST_REASON ]] || HOST_REASON="forced by --mode vm"

# ---------------------------------------------------------------- vm mode
if [[ $ARCH == arm64 ]]; then
    QEMU=${DP_HIL_QEMU:-qemu-system-aarch64} QEMU_PKG=qemu-system-arm
else
    QEMU=${DP_HIL_QEMU:-qemu-system-x86_64} QEMU_PKG=qemu-system-x86
fi
command -v "$QEMU" >/dev/null ||
    die "host has no vcan ($HOST_REASON) and $QEMU is not installed (Debian package $QEMU_PKG)"
for tool in cpio gzip depmod modprobe dpkg-deb ldd flock timeout realpath sha256sum; do
    command -v "$tool" >/dev/null || die "VM mode needs '$tool' (see tests/hil/README.md for packages)"
done
BUSYBOX=/bin/busybox
[[ -x $BUSYBOX ]] && "$BUSYBOX" --list >/dev/null 2>&1 ||
    die "VM mode needs a static busybox at $BUSYBOX (Debian package busybox-static)"
[[ -x /usr/bin/candump ]] || die "VM mode needs can-utils installed on the host (copied into the guest)"
[[ -x /usr/sbin/ip ]] || die "VM mode needs iproute2 on the host (copied into the guest)"

CACHE=${DP_HIL_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/dp-hil}
mkdir -p "$CACHE"/{debs,kernel,initramfs,runs} || die "cannot create cache dir $CACHE"

# Modules to load in the guest; dependencies are resolved from modules.dep.
# sch_netem: the SocketCAN back-pressure test delays frames with a netem qdisc.
REQ_MODULES=(can_raw vcan 9pnet_virtio 9p virtio_pci sch_netem virtio_net)
OPT_MODULES=(can_bcm can_gw can_isotp can_j1939)
# arm64: the command's output leaves through a virtio console (the virt machine has one UART).
[[ $ARCH == arm64 ]] && REQ_MODULES+=(virtio_console)

# Builds of the shared cache are serialised across concurrent runs.
with_cache_lock() { exec 9>"$CACHE/.lock"; flock 9; }
cache_unlock() { flock -u 9; exec 9>&-; }

# --- apt for the guest's architecture: the host's own for amd64; for arm64 a private state in
# the cache (lists and archives only), refreshed when older than a week or absent.
APT_OPTS=()
if [[ $ARCH == arm64 ]]; then
    APT_STATE=$CACHE/apt-arm64
    APT_OPTS=(-o "Dir::State::Lists=$APT_STATE/lists" -o "Dir::Cache=$APT_STATE/cache"
              -o APT::Architecture=arm64 -o APT::Architectures=arm64)
fi
apt_arch_update() {
    [[ $ARCH == arm64 ]] || return 0
    local fresh
    fresh=$(find "$APT_STATE/lists" -maxdepth 1 -name '*_Packages*' -mtime -7 2>/dev/null | head -n 1 || true)
    [[ -n $fresh ]] && return 0
    mkdir -p "$APT_STATE/lists/partial" "$APT_STATE/cache/archives/partial"
    note "apt-get update for arm64 (private lists in $APT_STATE, ~10 MB)"
    apt-get -q "${APT_OPTS[@]}" update >"$APT_STATE/update.log" 2>&1 ||
        note "warning: apt-get update for arm64 failed (log $APT_STATE/update.log); using the lists there are"
}
# apt_download PKG=VERSION DEST: the .deb of PKG (guest architecture) at DEST.
apt_download() {
    local dl
    dl=$(mktemp -d "$CACHE/debs/dl.XXXXXX")
    chmod 755 "$dl"
    (cd "$dl" && apt-get download -q "${APT_OPTS[@]}" "$1" 2>&1 | grep -v 'unsandboxed' >&2) || true
    local got=("$dl"/*.deb)
    [[ -s ${got[0]} ]] || { rm -rf "$dl"; return 1; }
    mv "${got[0]}" "$2"
    rm -rf "$dl"
}

# --- kernel: package linux-image-$ARCH depends on, extracted into the cache
resolve_kernel_pkg() {
    KPKG="" KVERSION=""
    if [[ -n ${DP_HIL_KERNEL_DEB:-} ]]; then
        [[ -f $DP_HIL_KERNEL_DEB ]] || die "DP_HIL_KERNEL_DEB=$DP_HIL_KERNEL_DEB does not exist"
        KPKG=$(dpkg-deb -f "$DP_HIL_KERNEL_DEB" Package)
        KVERSION=$(dpkg-deb -f "$DP_HIL_KERNEL_DEB" Version)
        return 0
    fi
    command -v apt-cache >/dev/null || return 1
    # apt-cache takes 1-2 s; memoise its answer against the state of the apt lists.
    local sig s memo
    apt_arch_update
    local lists=/var/lib/apt/lists
    [[ $ARCH == arm64 ]] && lists=$APT_STATE/lists
    memo="$CACHE/kernel/resolve-$ARCH.memo"
    sig=$(stat_sig "$lists" "$lists"/*Packages* /etc/apt/preferences* /etc/apt/preferences.d 2>&1 | sha256sum | cut -c1-16)
    if [[ -f $memo ]] && { read -r s KPKG KVERSION <"$memo"; [[ $s == "$sig" && -n $KVERSION ]]; }; then
        return 0
    fi
    KPKG=$(apt-cache "${APT_OPTS[@]}" depends "linux-image-$ARCH" 2>/dev/null |
        awk '$1 == "Depends:" && $2 ~ /^linux-image-[0-9]/ && !n++ { print $2 }')
    [[ -n $KPKG ]] || return 1
    KVERSION=$(apt-cache "${APT_OPTS[@]}" show --no-all-versions "$KPKG" 2>/dev/null | awk '/^Version:/ && !n++ { print $2 }')
    [[ -n $KVERSION ]] || return 1
    echo "$sig $KPKG $KVERSION" >"$memo.$$" && mv "$memo.$$" "$memo"
}

build_kernel_dir() { # $1 = destination dir (created atomically)
    local dest=$1 deb
    if [[ -n ${DP_HIL_KERNEL_DEB:-} ]]; then
        deb=$DP_HIL_KERNEL_DEB
    else
        deb="$CACHE/debs/${KPKG}_${KVERSION//:/%3a}_$ARCH.deb"
        if [[ ! -s $deb ]]; then
            note "downloading $KPKG $KVERSION (one-time, ~70 MB)"
            rm -f "$CACHE/debs/${KPKG}"_*.deb   # keep only the current kernel package
            apt_download "$KPKG=$KVERSION" "$deb" ||
                die "apt-get download $KPKG=$KVERSION failed (network/apt lists?); set DP_HIL_KERNEL_DEB to a local linux-image .deb"
        fi
    fi
    local tmp
    tmp=$(mktemp -d "$CACHE/kernel/tmp.XXXXXX")
    note "extracting $deb"
    dpkg-deb -x "$deb" "$tmp/x" || die "dpkg-deb -x $deb failed"
    local kver
    local mdirs=("$tmp"/x/lib/modules/*/)
    kver=$(basename "${mdirs[0]}")
    [[ -f $tmp/x/boot/vmlinuz-$kver ]] || die "no vmlinuz-$kver in $deb"
    # The package ships no modules.dep (postinst runs depmod); generate it.
    depmod -b "$tmp/x" "$kver" || die "depmod failed for $kver"
    mkdir -p "$tmp/modules"
    : >"$tmp/modules.load"
    local kind m line path rel seen=" "
    for kind in req opt; do
        local list
        if [[ $kind == req ]]; then list=("${REQ_MODULES[@]}"); else list=("${OPT_MODULES[@]}"); fi
        for m in "${list[@]}"; do
            local deps
            if ! deps=$(modprobe -d "$tmp/x" -S "$kver" --show-depends "$m" 2>&1); then
                [[ $kind == opt ]] && continue
                die "kernel $kver: cannot resolve module $m: $deps"
            fi
            while read -r line; do
                [[ $line == insmod\ * ]] || continue   # skip "builtin xyz"
                path=${line#insmod }; path=${path%% *}
                rel=${path#"$tmp/x/lib/modules/$kver/"}
                # busybox insmod cannot decompress: store plain .ko files.
                local out="${rel%.xz}"; out="${out%.zst}"; out="${out%.gz}"
                [[ $seen == *" $out "* ]] && continue
                seen+="$out "
                mkdir -p "$tmp/modules/$(dirname "$out")"
                case $path in
                    *.xz) xz -dc "$path" >"$tmp/modules/$out" ;;
                    *.zst) zstd -qdc "$path" >"$tmp/modules/$out" ;;
                    *.gz) gzip -dc "$path" >"$tmp/modules/$out" ;;
                    *) cp "$path" "$tmp/modules/$out" ;;
                esac
                printf '%s\t%s\n' "$kind" "$out" >>"$tmp/modules.load"
            done <<<"$deps"
        done
    done
    cp "$tmp/x/boot/vmlinuz-$kver" "$tmp/vmlinuz"
    echo "$kver" >"$tmp/kver"
    rm -rf "$tmp/x"   # ~400 MB; the .deb stays in debs/ for rebuilds
    rm -rf "$dest"
    mv "$tmp" "$dest"
}

ensure_kernel() {
    local modkey
    modkey=$(echo "${REQ_MODULES[*]}|${OPT_MODULES[*]}" | sha256sum | cut -c1-8)
    if resolve_kernel_pkg; then
        KDIR="$CACHE/kernel/${KPKG}_${KVERSION//:/%3a}_$modkey"
        if [[ ! -f $KDIR/kver ]]; then
            with_cache_lock
            [[ -f $KDIR/kver ]] || build_kernel_dir "$KDIR"
            cache_unlock
        fi
    else
        # apt unavailable (no lists/offline): fall back to the newest cached kernel.
        KDIR=$(ls -dt "$CACHE"/kernel/linux-image-*-"$ARCH"_*_"$modkey" 2>/dev/null | head -1 || true)
        [[ -n $KDIR && -f $KDIR/kver ]] ||
            die "host has no vcan ($HOST_REASON) and no kernel package obtainable: 'apt-cache depends linux-image-$ARCH' failed and nothing cached in $CACHE/kernel (run apt-get update, or set DP_HIL_KERNEL_DEB)"
        note "apt cannot resolve linux-image-$ARCH; using cached $(basename "$KDIR")"
    fi
    KVER=$(cat "$KDIR/kver")
}

# --- copying host programs + their shared libraries into a staging tree.
# Files go to the same absolute path they have on the host (ldd's view), in
# real directories (no merged-/usr symlinks) so that concatenated cpio
# archives never fight over symlink-vs-directory.
ldd_deps() { # print absolute paths of the shared libs of ELF $1 (incl. loader)
    local out
    out=$(LC_ALL=C ldd "$1" 2>&1) || return 0   # static or not ELF: nothing
    if grep -q 'not found' <<<"$out"; then
        note "warning: $1: $(grep 'not found' <<<"$out" | tr -s ' \t' ' ' | tr '\n' ';')"
    fi
    awk '$2 == "=>" && $3 ~ /^\// { print $3 } $1 ~ /^\// { print $1 }' <<<"$out"
}
is_elf() { [[ -f $1 && -r $1 ]] && [[ $(head -c4 "$1" | od -An -c | tr -d ' ') == 177ELF ]]; }
stage_file() { # $1 = stage root, $2 = host absolute path (copied dereferenced)
    [[ -e $1$2 ]] && return 0
    mkdir -p "$1$(dirname "$2")"
    cp -L --preserve=mode "$2" "$1$2"
}

# --- arm64: Debian's busybox-static for arm64, extracted into the cache (its version from the
# arm64 lists; the host's busybox-static is the same source package, so its applet list serves).
ensure_arm64_busybox() {
    local ver dir
    ver=$(apt-cache "${APT_OPTS[@]}" show --no-all-versions busybox-static 2>/dev/null | awk '/^Version:/ && !n++ { print $2 }')
    if [[ -z $ver ]]; then
        dir=$(ls -dt "$CACHE"/busybox-arm64-* 2>/dev/null | head -1 || true)
        [[ -n $dir && -x $dir/bin/busybox ]] || die "no arm64 busybox-static: apt cannot resolve it and nothing is cached"
    else
        dir="$CACHE/busybox-arm64-${ver//:/%3a}"
        if [[ ! -x $dir/bin/busybox ]]; then
            local deb="$CACHE/debs/busybox-static_${ver//:/%3a}_arm64.deb"
            [[ -s $deb ]] || apt_download "busybox-static=$ver" "$deb" ||
                die "apt-get download busybox-static:arm64=$ver failed (network/apt lists?)"
            rm -rf "$dir.tmp" && dpkg-deb -x "$deb" "$dir.tmp" && mv "$dir.tmp" "$dir" ||
                die "cannot extract $deb"
        fi
    fi
    ARM64_BUSYBOX=$dir/bin/busybox
}
ARM64_SYSROOT=/usr/aarch64-linux-gnu

# --- the cached base initramfs: busybox, bash, can-utils, ip, libs, modules, init
base_inputs() { # print "guest-path<TAB>host-path" for every file of the base image
    local f l
    if [[ $ARCH == arm64 ]]; then
        # busybox (also /bin/sh: ash) and the cross toolchain's arm64 run-time, in the
        # directories an arm64 Debian system has them in (the loader in /lib, as the programs'
        # PT_INTERP names it; the libraries in /lib/aarch64-linux-gnu and /lib, which the
        # loader searches without an ld.so.cache).
        printf '/bin/busybox\t%s\n' "$ARM64_BUSYBOX"
        printf '/lib/ld-linux-aarch64.so.1\t%s\n' "$ARM64_SYSROOT/lib/ld-linux-aarch64.so.1"
        for l in libc.so.6 libm.so.6 libstdc++.so.6 libgcc_s.so.1 libpthread.so.0 libdl.so.2 librt.so.1; do
            [[ -e $ARM64_SYSROOT/lib/$l ]] || die "arm64 run-time: no $ARM64_SYSROOT/lib/$l (Debian package g++-aarch64-linux-gnu)"
            printf '/lib/aarch64-linux-gnu/%s\t%s\n/lib/%s\t%s\n' "$l" "$ARM64_SYSROOT/lib/$l" "$l" "$ARM64_SYSROOT/lib/$l"
        done
        base_modules_and_init
        return 0
    fi
    local progs=(/usr/bin/bash /usr/bin/dash /usr/sbin/ip /usr/sbin/tc)
    # Real versions of tools that exec other programs: busybox's own applets
    # would run busybox 'sh'/'ip' instead of the PATH ones (prefer-applets).
    for f in /usr/bin/{timeout,env,nohup,nice,xargs,setsid,unshare,flock,nsenter}; do
        [[ -x $f ]] && progs+=("$f")
    done
    for f in $(dpkg -L can-utils 2>/dev/null | grep -E '^/usr/s?bin/' || true); do
        [[ -f $f ]] && progs+=("$f")
    done
    [[ -x /usr/bin/candump ]] && [[ " ${progs[*]} " != *" /usr/bin/candump "* ]] &&
        progs+=(/usr/bin/candump /usr/bin/cansend /usr/bin/cangen /usr/bin/canplayer)
    printf '/bin/busybox\t%s\n' "$BUSYBOX"
    # /bin/sh is dash (as on the host): Debian's busybox-static sh always
    # prefers its own applets (e.g. its limited 'ip') over programs on PATH.
    printf '/bin/sh\t%s\n/bin/dash\t%s\n' /usr/bin/dash /usr/bin/dash
    printf '/bin/bash\t%s\n' /usr/bin/bash
    for f in "${progs[@]}"; do printf '%s\t%s\n' "$f" "$f"; done
    # Runtime of typical C++ test binaries, so programs started from scripts
    # (which we cannot scan) work too.
    local cxx=()
    for l in libstdc++.so.6 libgcc_s.so.1 libm.so.6; do
        f=$(/sbin/ldconfig -p 2>/dev/null | awk -v l="$l" '$1 == l && /x86-64/ && !n++ { print $NF }')
        [[ -n $f ]] && cxx+=("$f") && printf '%s\t%s\n' "$f" "$f"
    done
    for f in "${progs[@]}" "${cxx[@]}"; do
        for l in $(ldd_deps "$f"); do printf '%s\t%s\n' "$l" "$l"; done
    done
    base_modules_and_init
}
base_modules_and_init() {
    while IFS=$'\t' read -r _ m; do
        printf '/lib/modules/dp-hil/%s\t%s\n' "$m" "$KDIR/modules/$m"
    done <"$KDIR/modules.load"
    printf '/hil/modules.load\t%s\n' "$KDIR/modules.load"
    printf '/init\t%s\n' "$HIL_DIR/guest-init.sh"
}

build_base() { # $1 = manifest, $2 = output .cpio.gz
    local manifest=$1 out=$2 st g h a
    st=$(mktemp -d "$CACHE/initramfs/stage.XXXXXX")
    mkdir -p "$st"/{bin,sbin,usr/bin,usr/sbin,usr/local/bin,lib,lib64,usr/lib,etc,proc,sys,dev,tmp,run,root,hil,mnt}
    while IFS=$'\t' read -r g h; do
        mkdir -p "$st$(dirname "$g")"
        cp -L --preserve=mode "$h" "$st$g"
    done <"$manifest"
    chmod 755 "$st/init"
    # busybox applets as symlinks, unless a real program of that name is present
    for a in $("$BUSYBOX" --list-full); do
        local n=${a##*/}
        [[ -e $st/$a || -e $st/bin/$n || -e $st/sbin/$n || -e $st/usr/bin/$n || -e $st/usr/sbin/$n ]] && continue
        ln -s /bin/busybox "$st/$a"
    done
    printf 'root:x:0:0:root:/root:/bin/sh\n' >"$st/etc/passwd"
    printf 'root:x:0:\n' >"$st/etc/group"
    printf '127.0.0.1 localhost\n' >"$st/etc/hosts"
    printf 'passwd: files\ngroup: files\nhosts: files\n' >"$st/etc/nsswitch.conf"
    # names the guest can resolve on PATH / absolute paths it provides
    (cd "$st" && find . \( -type f -o -type l \) | sed 's|^\.||') >"$out.paths.tmp"
    (cd "$st" && find . -mindepth 0 | LC_ALL=C sort | cpio -o -H newc -R 0:0 --quiet) |
        gzip -1 >"$out.tmp"
    # Pad to 512 bytes so the per-run archive appended later starts aligned.
    local sz pad
    sz=$(stat -c %s "$out.tmp"); pad=$(( (512 - sz % 512) % 512 ))
    head -c "$pad" /dev/zero >>"$out.tmp"
    rm -rf "$st"
    mv "$out.paths.tmp" "$out.paths"
    mv "$out.tmp" "$out"
}

stat_sig() { stat -c '%n|%s|%Y|%Z|%i' -- "$@" 2>&1; }

ensure_base() {
    local manifest key memo
    # Fast path: computing the manifest needs ~40 ldd calls (~1-2 s), so the
    # result is memoised against stat data (size, mtime, ctime, inode) of
    # every input file; any change falls through to the full content hash.
    memo="$CACHE/initramfs/memo-$( { echo "$KDIR"; stat_sig "$SELF" "$HIL_DIR/guest-init.sh"; } | sha256sum | cut -c1-16)"
    local dpkglist=/var/lib/dpkg/info/can-utils.list   # new can-utils programs
    if [[ -f $memo ]]; then
        BASE=$(head -1 "$memo")
        local files
        mapfile -t files < <(tail -n +2 "$memo" | cut -d'|' -f1)
        if [[ -f $BASE && -f $BASE.paths && ${#files[@]} -gt 0 ]] &&
           [[ "$(tail -n +2 "$memo")" == "$(stat_sig "${files[@]}")" ]]; then
            touch "$BASE"
            return 0
        fi
    fi
    manifest=$(mktemp "$CACHE/initramfs/manifest.XXXXXX")
    base_inputs | awk -F'\t' '!seen[$1]++' >"$manifest"
    # Key: guest paths + content hashes of every input (and of this script,
    # which decides the layout), plus the busybox applet list and the kernel
    # dir (modules) -- rebuild when anything changes.
    key=$( { cut -f1 "$manifest"; { cut -f2 "$manifest"; echo "$SELF"; } | xargs -d '\n' sha256sum | cut -d' ' -f1;
             echo "$KDIR"; "$BUSYBOX" --list; } | sha256sum | cut -c1-16)
    BASE="$CACHE/initramfs/base-$key.cpio.gz"
    if [[ ! -f $BASE || ! -f $BASE.paths ]]; then
        with_cache_lock
        if [[ ! -f $BASE || ! -f $BASE.paths ]]; then
            note "building base initramfs ($(wc -l <"$manifest") files)"
            build_base "$manifest" "$BASE"
            # drop stale bases/memos from earlier inputs
            find "$CACHE/initramfs" -maxdepth 1 \( -name 'base-*' ! -name "base-$key.*" -o -name 'memo-*' \) \
                -mmin +60 -delete 2>/dev/null || true
        fi
        cache_unlock
    fi
    local inputs
    mapfile -t inputs < <(cut -f2 "$manifest"; echo "$SELF"; [[ -f $dpkglist ]] && echo "$dpkglist")
    { echo "$BASE"; stat_sig "${inputs[@]}"; } >"$memo.$$" && mv "$memo.$$" "$memo"
    rm -f "$manifest"
    touch "$BASE"   # for the stale-base cleanup above
}

# --- per-run part
sq() { local s=$1; printf "'%s'" "${s//\'/\'\\\'\'}"; }   # POSIX-sh single quoting

in_base() { grep -qxF -- "$1" "$BASE.paths"; }

# Guest-critical paths a share must not hide (share == or is an ancestor of).
PROTECTED=(/bin /sbin /lib /lib64 /usr/bin /usr/sbin /usr/lib /usr/local/bin /etc /hil /init
           /lib/modules/dp-hil /lib/x86_64-linux-gnu /usr/lib/x86_64-linux-gnu /lib/aarch64-linux-gnu
           /proc /sys /dev /run)
check_share() { # $1 = real path
    local p=$1 q
    [[ $p != / ]] || die "cannot share / into the VM (run from a project directory or use --share)"
    [[ $p != *$'\n'* && $p != *$'\t'* ]] || die "share path contains tab/newline: $p"
    for q in "${PROTECTED[@]}"; do
        [[ $q == "$p" || $q == "$p"/* ]] && die "cannot share $p into the VM: it would hide the guest's $q"
    done
    case $p in /proc/*|/sys/*|/dev/*|/run/*) die "cannot share $p into the VM" ;; esac
    return 0
}
is_system_path() { case $1 in /usr/*|/bin/*|/sbin/*|/lib/*|/lib64/*|/etc/*) return 0 ;; esac; return 1; }

ensure_kernel
[[ $ARCH == arm64 ]] && ensure_arm64_busybox
ensure_base
note "mode=vm (host has no vcan: $HOST_REASON) arch=$ARCH kernel=$KVER clock=$CLOCK"

RUN=$(mktemp -d "$CACHE/runs/run.XXXXXX")
find "$CACHE/runs" -mindepth 1 -maxdepth 1 -mtime +2 -exec rm -rf {} + 2>/dev/null || true
QPID=""
cleanup_vm() {
    local rc=$?
    [[ -n $QPID ]] && kill "$QPID" 2>/dev/null
    rm -f "$RUN/initrd" "$RUN/out.fifo"
    rm -rf "$RUN/stage"
    if [[ $rc -eq 0 && ${DP_HIL_KEEP:-0} != 1 ]]; then rm -rf "$RUN"; fi
}
trap cleanup_vm EXIT
STAGE=$RUN/stage
mkdir -p "$STAGE/hil"

# Shares: cwd, the command's directory (if it is a path), --share DIRs.
declare -a SHARE_REAL=() SHARE_ALIAS=()
add_share() { # $1 = dir as given (may be relative / contain symlinks)
    local real logical
    real=$(realpath -e -- "$1" 2>/dev/null) || die "--share: no such directory: $1"
    [[ -d $real ]] || die "--share: not a directory: $1"
    logical=$(realpath -s -- "$1")
    check_share "$real"
    SHARE_REAL+=("$real")
    [[ $logical != "$real" ]] && SHARE_ALIAS+=("$logical"$'\t'"$real")
    return 0
}
CWD_LOGICAL=$PWD
add_share "$PWD"
CMD=("$@")
ELF_SCAN=()
if [[ ${CMD[0]} == */* ]]; then
    cmdpath=$(realpath -s -- "${CMD[0]}")
    [[ -e $cmdpath ]] || die "command not found: ${CMD[0]}"
    if is_system_path "$(realpath -- "$cmdpath")"; then
        # e.g. /usr/bin/candump: never mount over system dirs; use the guest's
        # copy or copy the program in.
        in_base "$cmdpath" || { stage_file "$STAGE" "$cmdpath"; ELF_SCAN+=("$cmdpath"); }
    else
        add_share "$(dirname "$cmdpath")"
        ELF_SCAN+=("$cmdpath")
    fi
elif [[ $ARCH == arm64 ]]; then
    # The host's programs are x86_64: a bare name must be one the guest has (busybox).
    in_base "/bin/${CMD[0]}" || in_base "/usr/bin/${CMD[0]}" || in_base "/sbin/${CMD[0]}" ||
        in_base "/usr/sbin/${CMD[0]}" || die "'${CMD[0]}' is not a busybox applet of the arm64 guest"
elif ! in_base "/bin/${CMD[0]}" && ! in_base "/usr/bin/${CMD[0]}" &&
     ! in_base "/sbin/${CMD[0]}" && ! in_base "/usr/sbin/${CMD[0]}"; then
    # Not provided by the guest: bring the host's program (ELF only).
    hostcmd=$(command -v -- "${CMD[0]}" 2>/dev/null || true)
    if [[ $hostcmd == /* ]] && is_elf "$hostcmd"; then
        stage_file "$STAGE" "$hostcmd"
        ELF_SCAN+=("$hostcmd")
        CMD[0]=$hostcmd
    else
        note "warning: '${CMD[0]}' is not available in the guest (busybox/bash/can-utils/ip) and not a host ELF program"
    fi
fi
for s in "${SHARES[@]}"; do add_share "$s"; done
# Absolute host paths among the arguments (e.g. `sh /src/tests/hil/x.sh`,
# `--config /src/cfg.json`): share their directory so the guest sees them.
for a in "${CMD[@]:1}"; do
    [[ $a == /* && -e $a ]] || continue
    d=$a; [[ -d $d ]] || d=$(dirname "$a")
    r=$(realpath -- "$d")
    is_system_path "$r/" || [[ $r == / || $r == /tmp ]] || add_share "$d"
done

# Dedupe: drop shares nested inside another share.
mapfile -t SHARE_REAL < <(printf '%s\n' "${SHARE_REAL[@]}" | LC_ALL=C sort -u)
FINAL_SHARES=()
for s in "${SHARE_REAL[@]}"; do
    nested=0
    for t in "${SHARE_REAL[@]}"; do
        [[ $t != "$s" && $s == "$t"/* ]] && nested=1 && break
    done
    [[ $nested -eq 0 ]] && FINAL_SHARES+=("$s")
done
under_share() { local s; for s in "${FINAL_SHARES[@]}"; do [[ $1 == "$s" || $1 == "$s"/* ]] && return 0; done; return 1; }

# Shared libraries: of the command, of every ELF file on the command line,
# and of --libs-for files.  Libs already in the base or reachable through a
# share (e.g. RUNPATH into the build tree) are not copied.
for a in "${CMD[@]:1}"; do
    [[ $a == /* || $a == ./* || $a == ../* ]] && is_elf "$a" && ELF_SCAN+=("$(realpath -s -- "$a")")
done
for f in "${LIBS_FOR[@]}"; do
    is_elf "$f" || die "--libs-for: not an ELF file: $f"
    ELF_SCAN+=("$(realpath -s -- "$f")")
done
for f in "${ELF_SCAN[@]}"; do
    if ! under_share "$(realpath -- "$f")" && ! in_base "$f"; then stage_file "$STAGE" "$f"; fi
    for l in $(ldd_deps "$f"); do
        in_base "$l" || under_share "$(realpath -- "$l")" || stage_file "$STAGE" "$l"
    done
done

# Run description for the guest init.
QEMU_SHARE_ARGS=()
QEMU_NET_ARGS=()
if [[ ${#FORWARDS[@]} -gt 0 ]]; then
    fwd=""
    for f in "${FORWARDS[@]}"; do fwd+=",hostfwd=tcp:127.0.0.1:${f%%:*}-:${f##*:}"; done
    QEMU_NET_ARGS=(-netdev "user,id=n0,restrict=on$fwd" -device virtio-net-pci,netdev=n0)
fi
: >"$STAGE/hil/shares"
i=0
for s in "${FINAL_SHARES[@]}"; do
    printf 'hil%d\t%s\n' "$i" "$s" >>"$STAGE/hil/shares"
    # multidevs=remap: the share may span several host filesystems.
    QEMU_SHARE_ARGS+=(-virtfs "local,path=${s//,/,,},mount_tag=hil$i,security_model=none,multidevs=remap")
    i=$((i + 1))
done
printf '%s\n' "${SHARE_ALIAS[@]}" | grep -v '^$' >"$STAGE/hil/aliases" || true
printf '%s\n' "$CWD_LOGICAL" >"$STAGE/hil/cwd"
[[ $VCAN_ECHO -eq 1 ]] && echo echo=1 >"$STAGE/hil/vcan_params"
# The command's output channel (guest-init.sh): the second UART, or on arm64 a virtio console.
if [[ $ARCH == arm64 ]]; then echo /dev/hvc0; else echo /dev/ttyS1; fi >"$STAGE/hil/out_tty"
[[ $CWD_LOGICAL != *$'\n'* ]] || die "cwd contains a newline"

# Command + environment as a generated script: no quoting through the kernel
# command line, arbitrary arguments survive intact.
{
    echo "export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin"
    echo "export HOME=/tmp TMPDIR=/tmp LANG=C.UTF-8 DP_HIL_MODE=vm"
    while IFS= read -r name; do
        [[ $name =~ ^(DP|GTEST|CTEST)_[A-Za-z0-9_]*$ ]] || continue
        [[ $name == DP_HIL_MODE ]] && continue
        echo "export $name=$(sq "${!name}")"
    done < <(compgen -e)
    for e in "${EXTRA_ENV[@]}"; do
        n=${e%%=*}
        [[ $n =~ ^[A-Za-z_][A-Za-z0-9_]*$ ]] || die "--env: bad variable name: $n"
        if [[ $e == *=* ]]; then v=${e#*=}; else v=${!n-}; fi
        echo "export $n=$(sq "$v")"
    done
    printf 'exec'
    for a in "${CMD[@]}"; do printf ' %s' "$(sq "$a")"; done
    echo
} >"$STAGE/hil/cmd.sh"

# Per-run archive (uncompressed; small) appended after the cached base.
(cd "$STAGE" && find . -mindepth 1 | LC_ALL=C sort | cpio -o -H newc -R 0:0 --quiet) >"$RUN/run.cpio"
cat "$BASE" "$RUN/run.cpio" >"$RUN/initrd"

SMP=${DP_HIL_SMP:-2}
ACCEL=(-accel tcg)
if [[ $CLOCK == virtual ]]; then
    SHIFT=${DP_HIL_ICOUNT_SHIFT:-0}
    [[ $SHIFT =~ ^[0-9]+$ && $SHIFT -le 10 ]] || die "DP_HIL_ICOUNT_SHIFT must be 0..10 (got '$SHIFT')"
    # icount needs single-threaded TCG; a second vCPU stalls the boot (secondary CPU
    # delay calibration takes ~20 s of guest time under icount).
    SMP=1
    ACCEL=(-accel tcg,thread=single -icount "shift=$SHIFT,sleep=off")
fi
MEM=${DP_HIL_MEM:-1024}
CONSOLE_LOG=$RUN/console.log
: >"$RUN/output.log"
mkfifo "$RUN/out.fifo"
# quiet/loglevel: keep the console log short; panic=-1 + -no-reboot: a panic
# ends qemu at once; the rest trims boot time under TCG (~0.5-1 s).
KERNEL_ARGS="quiet loglevel=3 panic=-1 oops=panic rdinit=/init mitigations=off"
# The second serial port / the virtio console carries the command's output (guest-init.sh).
if [[ $ARCH == arm64 ]]; then
    KERNEL_ARGS="console=ttyAMA0 $KERNEL_ARGS"
    MACHINE=(-M virt -cpu max)
    OUT_ARGS=(-serial "file:$CONSOLE_LOG" -device virtio-serial-pci -chardev stdio,id=hilout
              -device virtconsole,chardev=hilout)
else
    KERNEL_ARGS="console=ttyS0 $KERNEL_ARGS 8250.nr_uarts=2 i8042.noaux i8042.nokbd i8042.nopnp"
    KERNEL_ARGS+=" no_timer_check tsc=reliable"
    MACHINE=(-cpu max)
    OUT_ARGS=(-serial "file:$CONSOLE_LOG" -serial stdio)
fi
# Command output (guest ttyS1 or hvc0) -> fifo -> tee -> our stdout (+ output.log).
tee -a "$RUN/output.log" <"$RUN/out.fifo" &
TEEPID=$!
# stdin is /dev/null and no TTY is needed: -serial file/stdio, -monitor none.
timeout -k 10 "$TIMEOUT" "$QEMU" \
    "${ACCEL[@]}" "${MACHINE[@]}" -m "$MEM" -smp "$SMP" \
    -nographic -nodefaults -no-reboot -monitor none \
    -kernel "$KDIR/vmlinuz" -initrd "$RUN/initrd" \
    -append "$KERNEL_ARGS ${DP_HIL_KERNEL_ARGS:-}" \
    "${OUT_ARGS[@]}" \
    "${QEMU_SHARE_ARGS[@]}" "${QEMU_NET_ARGS[@]}" \
    </dev/null >"$RUN/out.fifo" 2>"$RUN/qemu.stderr" &
QPID=$!
trap 'kill -TERM $QPID 2>/dev/null; INTERRUPTED=1' INT TERM
INTERRUPTED=0
QRC=0
while :; do
    wait "$QPID" && QRC=0 || QRC=$?
    kill -0 "$QPID" 2>/dev/null || break   # wait returned because of a trap
done
QPID=""
wait "$TEEPID" 2>/dev/null || true

ERRLOG="full console log: $CONSOLE_LOG (command output: $RUN/output.log, qemu stderr: $RUN/qemu.stderr)"
marker=$(grep -a -o '@@DP_HIL_EXIT=[0-9]*@@' "$CONSOLE_LOG" | tail -1 || true)
if [[ -n $marker ]]; then
    rc=${marker#@@DP_HIL_EXIT=}; rc=${rc%@@}
    [[ $rc -eq 0 ]] || note "command exited with status $rc; $ERRLOG"
    exit "$rc"
fi
# No exit marker: say what happened.
setup=$(grep -a -o '@@DP_HIL_SETUP_FAILED=.*@@' "$CONSOLE_LOG" | tail -1 || true)
if [[ $INTERRUPTED -eq 1 ]]; then
    why="interrupted by signal"
elif [[ -n $setup ]]; then
    setup=${setup#@@DP_HIL_SETUP_FAILED=}; why="guest setup failed before running the command: ${setup%@@}"
elif [[ $QRC -eq 124 || $QRC -eq 137 ]]; then
    why="timed out after ${TIMEOUT}s"
elif grep -aq 'Kernel panic' "$CONSOLE_LOG"; then
    why="guest kernel panic: $(grep -a -m1 -o 'Kernel panic.*' "$CONSOLE_LOG" | tr -d '\r')"
elif [[ $QRC -ne 0 ]]; then
    why="qemu failed (status $QRC): $(tail -3 "$RUN/qemu.stderr" | tr '\n' ' ')"
else
    why="the VM stopped without reporting the command's exit status"
fi
echo "$PROG: ERROR: $why" >&2
echo "$PROG: $ERRLOG" >&2
tail -n 15 "$CONSOLE_LOG" | tr -d '\r' | sed 's/\x1b\[[0-9;?]*[A-Za-z]//g; s/\x1bc//g' | sed 's/^/dp-hil: console: /' >&2 || true
exit 125

#!/bin/sh
# dp-hil guest /init -- runs as PID 1 (busybox ash) inside the qemu VM started
# by run_with_vcan.sh.  It is baked into the cached base initramfs; everything
# specific to one run lives in /hil/ (appended as a second cpio archive):
#   /hil/modules.load  "req|opt<TAB>relative/path.ko" in dependency order (base)
#   /hil/shares        "tag<TAB>/abs/path" 9p shares to mount at the same path
#   /hil/aliases       "/logical/path<TAB>/real/path" symlinks to recreate
#   /hil/cwd           directory to run the command in
#   /hil/cmd.sh        generated script: exports the environment, execs command
#   /hil/out_tty       the command's output device (/dev/ttyS1; arm64: /dev/hvc0)
#   /hil/vcan_params   module parameters of vcan.ko ("echo=1" with run_with_vcan.sh --vcan-echo)
# Runs under dash (/bin/sh; arm64: busybox ash); busybox provides the other tools via symlinks.
# Console (ttyS0; arm64 ttyAMA0) carries boot noise + our markers; the command's own
# stdout/stderr (merged) go to the output device, which the host streams to its stdout, so
# kernel messages can never interleave with test output.
export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin

# No /dev/console node in the initramfs (building it would need mknod/root),
# so stdio is unset until devtmpfs is mounted.
mount -t devtmpfs devtmpfs /dev
exec </dev/null >/dev/console 2>&1

fail() {
    echo "@@DP_HIL_SETUP_FAILED=$*@@"
    sync
    poweroff -f
    sleep 60
}

mount -t proc proc /proc || fail "mount /proc"
mount -t sysfs sysfs /sys || fail "mount /sys"
mkdir -p /dev/pts /dev/shm
mount -t devpts devpts /dev/pts
mount -t tmpfs tmpfs /dev/shm
# /tmp and /run stay on the rootfs (already a tmpfs): per-run files may have
# been placed under /tmp (e.g. a library outside the shares).
chmod 1777 /tmp
TAB=$(printf '\t')

# Kernel modules (CAN + virtio/9p), resolved from modules.dep at build time.
while IFS="$TAB" read -r kind mod; do
    [ -n "$mod" ] || continue
    params=""
    case $mod in */vcan.ko) params=$(cat /hil/vcan_params 2>/dev/null) ;; esac
    # shellcheck disable=SC2086 # module parameters, one word each
    insmod "/lib/modules/dp-hil/$mod" $params || [ "$kind" = opt ] || fail "insmod $mod $params"
done </hil/modules.load

ip link set lo up
# A forwarded port (run_with_vcan.sh --forward): qemu's user network, guest address 10.0.2.15.
if [ -e /sys/class/net/eth0 ]; then
    ip link set eth0 up || fail "ip link set eth0 up"
    ip addr add 10.0.2.15/24 dev eth0 || fail "ip addr add 10.0.2.15/24 dev eth0"
fi
for i in 0 1; do
    ip link add dev "vcan$i" type vcan || fail "ip link add dev vcan$i type vcan"
    ip link set "vcan$i" up || fail "ip link set vcan$i up"
done

# 9p shares, mounted at the same absolute path as on the host.
while IFS="$TAB" read -r tag path; do
    [ -n "$tag" ] || continue
    mkdir -p "$path" || fail "mkdir $path"
    n=0
    until mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144,cache=mmap "$tag" "$path"; do
        n=$((n + 1))
        [ $n -lt 20 ] || fail "mount 9p $tag at $path"
        sleep 0.1
    done
done </hil/shares
while IFS="$TAB" read -r alias real; do
    [ -n "$alias" ] || continue
    [ -e "$alias" ] || { mkdir -p "${alias%/*}" && ln -s "$real" "$alias"; } || fail "alias $alias"
done </hil/aliases

OUT_TTY=$(cat /hil/out_tty)
# Raw mode: no CR/LF translation of the command's output on the way out.
stty -F "$OUT_TTY" raw -echo || fail "stty $OUT_TTY"
cd "$(cat /hil/cwd)" || fail "cd $(cat /hil/cwd)"

echo "@@DP_HIL_START@@"
# The command writes into a pipe, not the tty (as under ctest on the host:
# isatty() is false, no colour codes); cat forwards it to the output device.
mkfifo /run/out.fifo
cat /run/out.fifo >"$OUT_TTY" &
catpid=$!
env -i /bin/sh /hil/cmd.sh </dev/null >/run/out.fifo 2>&1
rc=$?
# cat ends at EOF; if a background child still holds the pipe open, give up
# after 2 s rather than waiting for it.
(sleep 2; kill $catpid 2>/dev/null) &
wait $catpid
# tcsetattr(TCSADRAIN) waits until the UART has sent everything, so the tail
# of the output is not lost when we power off.
stty -F "$OUT_TTY" raw
echo "@@DP_HIL_EXIT=$rc@@"
sync
poweroff -f
sleep 60

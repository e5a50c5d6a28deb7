#!/bin/busybox sh
# /init (PID 1) of the vcan test VM. Runs under busybox ash inside the initramfs
# that vm-run.sh builds. Not meant to be run on the host.
#
# Layout of the initramfs (made by vm-run.sh):
#   /bin/busybox            busybox-static from the host
#   /modules/order          module file names, in insmod (dependency) order
#   /modules/*.ko           uncompressed kernel modules
#   /job/config             MARKER=... (sourced)
#   /job/job.sh             POSIX sh script run via chroot: env, cd, exec COMMAND
#   /job/rw                 lines "TAG PATH": extra read-write 9p shares
#
# Output protocol on /dev/ttyS1 (second serial port; ttyS0 is the console):
#   COMMAND's stdout+stderr, then one line  "$MARKER:EXIT:<rc>"
#   or, if the guest side itself failed,    "$MARKER:ERROR:<reason>".
# The host decides pass/fail from that line only (QEMU exits 0 even on panic).

PATH=/bin
export PATH
/bin/busybox mkdir -p /proc /sys /dev /tmp /mnt
/bin/busybox --install -s /bin
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev

. /job/config
OUT=/dev/ttyS1
stty -F "$OUT" raw -echo 2>/dev/null

log() { echo "vcan-harness(guest): $*" >/dev/console; }
report() {
    # The close of the last fd of a tty waits until the UART has sent everything,
    # so the line is out before we power off.
    printf '%s:%s\n' "$MARKER" "$1" >"$OUT"
}
finish() {
    sync
    poweroff -f
    sleep 10   # poweroff -f does not return; never let PID 1 exit (panic)
}
die() {
    log "$*"
    echo "vcan-harness(guest): $*" >"$OUT"
    report "ERROR:$(echo "$*" | tr -c 'A-Za-z0-9_.,=-' '_')"
    finish
}

# --- kernel modules, in dependency order (there is no modules.dep) ---
while read -r m; do
    [ -n "$m" ] || continue
    insmod "/modules/$m" || die "insmod $m failed"
done </modules/order

# --- network: lo (with multicast, for DDS discovery) and vcan0 ---
hostname vcan-vm
ip link set lo up
ip link set lo multicast on 2>/dev/null
ip route add 224.0.0.0/4 dev lo 2>/dev/null
ip link add dev vcan0 type vcan || die "ip link add vcan0 type vcan failed"
ip link set vcan0 up || die "ip link set vcan0 up failed"

# --- host root over 9p (read-only), writable overlay on top (writes are discarded) ---
NINEP="trans=virtio,version=9p2000.L,msize=262144"
mkdir -p /mnt/lower /mnt/upper /mnt/root
mount -t 9p -o "$NINEP,ro,cache=loose" hostroot /mnt/lower || die "mount of host root over 9p failed"
mount -t tmpfs -o mode=0755 tmpfs /mnt/upper
mkdir -p /mnt/upper/u /mnt/upper/w
R=/mnt/root
if ! mount -t overlay -o lowerdir=/mnt/lower,upperdir=/mnt/upper/u,workdir=/mnt/upper/w overlay "$R" 2>/dev/null; then
    # Fallback: read-only host root with fresh tmpfs on the usual scratch dirs.
    log "overlay over 9p failed, using read-only root with tmpfs /tmp /var/tmp"
    R=/mnt/lower
    for d in /tmp /var/tmp; do
        [ -d "$R$d" ] && mount -t tmpfs -o mode=1777 tmpfs "$R$d"
    done
fi
mount -t proc proc "$R/proc" || die "mount /proc in chroot failed"
mount -t sysfs sysfs "$R/sys" || die "mount /sys in chroot failed"
mount -t devtmpfs devtmpfs "$R/dev" || die "mount /dev in chroot failed"
mkdir -p "$R/dev/pts" "$R/dev/shm"
mount -t devpts -o newinstance,ptmxmode=0666 devpts "$R/dev/pts"
mount -t tmpfs -o mode=1777 tmpfs "$R/dev/shm"
[ -d "$R/run" ] && mount -t tmpfs -o mode=0755 tmpfs "$R/run"

# --- extra read-write shares (vm-run.sh --rw DIR): written through to the host ---
if [ -s /job/rw ]; then
    while read -r tag path; do
        mkdir -p "$R$path" 2>/dev/null
        mount -t 9p -o "$NINEP" "$tag" "$R$path" || die "mount of rw share $path failed"
    done </job/rw
fi

# --- run the job: host's /bin/sh in the chroot, output to ttyS1 through a pipe ---
set -o pipefail
env -i chroot "$R" /bin/sh -c "$(cat /job/job.sh)" </dev/null 2>&1 | cat >"$OUT"
rc=$?
report "EXIT:$rc"
finish

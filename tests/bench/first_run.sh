#!/usr/bin/env bash
# The first run on a fresh machine, measured: a minimal Debian 12 root file system made with
# mmdebstrap (variant minbase: fewer packages than a fresh installation has, so the figure is
# an upper bound), a clean clone of this repository copied in, and `deploy/demo.sh` run in it
# as root (chroot, in a network namespace of its own so no other DDS traffic reaches it).
# Prints the time of each phase: the demo's package installs, its build, its run.
#
#   tests/bench/first_run.sh [--keep] [--mirror URL] [WORK_DIR]
# WORK_DIR (default /var/tmp/teleop-first-run) holds the root file system, made anew each
# run and removed at the end unless --keep. Needs root, network access to the Debian mirror
# (default: the first deb.debian.org-like URI of /etc/apt, else http://deb.debian.org/debian)
# and mmdebstrap (installed with apt-get if missing). Not part of ctest: a measurement.
set -euo pipefail

keep=0
mirror=""
work="/var/tmp/teleop-first-run"
while [ $# -gt 0 ]; do
  case "$1" in
    --keep) keep=1; shift ;;
    --mirror) mirror="$2"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "first_run: unknown option '$1'" >&2; exit 2 ;;
    *) work="$1"; shift ;;
  esac
done
[ "$(id -u)" -eq 0 ] || { echo "first_run: needs root (chroot, network namespace)" >&2; exit 1; }
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
git -C "$src" rev-parse --git-dir >/dev/null 2>&1 || { echo "first_run: $src is not a git clone" >&2; exit 1; }
if [ -z "$mirror" ]; then
  mirror=$(grep -rhoE '^(URIs:|deb) +https?://[^ ]+/debian/?' /etc/apt/sources.list /etc/apt/sources.list.d 2>/dev/null |
           awk '{print $2}' | head -1 || true)
  mirror="${mirror:-http://deb.debian.org/debian}"
fi
command -v mmdebstrap >/dev/null || { apt-get update -q && apt-get install -y -q mmdebstrap; }

root="$work/root"
ns="tfr$$"
cleanup() {
  local rc=$?
  trap - EXIT
  for m in dev/shm dev/pts dev sys proc; do umount -l "$root/$m" 2>/dev/null || true; done
  ip netns del "$ns" 2>/dev/null || true
  if [ "$keep" = 0 ]; then rm -rf "$root"; else echo "first_run: kept $root"; fi
  exit "$rc"
}
trap cleanup EXIT
rm -rf "$root"
mkdir -p "$work"

t0=$SECONDS
echo "first_run: making a minbase Debian 12 (bookworm) from $mirror"
mmdebstrap --variant=minbase --include=ca-certificates bookworm "$root" \
  "deb $mirror bookworm main" "deb $mirror bookworm-updates main" >"$work/mmdebstrap.log" 2>&1 ||
  { tail -5 "$work/mmdebstrap.log"; echo "first_run: mmdebstrap failed ($work/mmdebstrap.log)" >&2; exit 1; }
t_rootfs=$((SECONDS - t0))

# A clean clone: what a lab gets, nothing of this tree's build folders.
git clone -q "$src" "$root/root/teleop-dds"
for m in proc sys dev dev/pts dev/shm; do mkdir -p "$root/$m"; done
mount -t proc proc "$root/proc"
mount --rbind /sys "$root/sys"
mount --bind /dev "$root/dev"
mount --bind /dev/pts "$root/dev/pts"
mount -t tmpfs tmpfs "$root/dev/shm"
cp /etc/resolv.conf "$root/etc/resolv.conf" 2>/dev/null || true
# The namespace has only lo for DDS; the mirror is reached through the host's network, so
# apt runs outside it (setup.sh is the demo's first step and is timed on its own below).
ip netns add "$ns"
ip -n "$ns" link set lo up

echo "first_run: deploy/setup.sh --runtime (the demo's own install step), timed"
t1=$SECONDS
chroot "$root" /bin/bash -c 'cd /root/teleop-dds && deploy/setup.sh --runtime' >"$work/setup.log" 2>&1 ||
  { tail -5 "$work/setup.log"; echo "first_run: setup failed ($work/setup.log)" >&2; exit 1; }
t_setup=$((SECONDS - t1))

echo "first_run: deploy/demo.sh --no-setup (build and run), timed"
t2=$SECONDS
ip netns exec "$ns" chroot "$root" /bin/bash -c 'cd /root/teleop-dds && deploy/demo.sh --no-setup' \
  >"$work/demo.log" 2>&1 || { tail -20 "$work/demo.log"; echo "first_run: the demo failed ($work/demo.log)" >&2; exit 1; }
t_demo=$((SECONDS - t2))
grep -E "^demo: |built in|configure" "$work/demo.log" | tail -5 || true
echo "first_run: root file system $t_rootfs s (not part of the first run); installs $t_setup s;" \
     "build and run $t_demo s; first run $((t_setup + t_demo)) s from a clean clone on a fresh minbase Debian 12"

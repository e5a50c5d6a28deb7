#!/bin/sh
# Runs INSIDE the vcan VM (vm-run.sh -- selftest-guest.sh [CAN_RAW_SELFTEST_BINARY]).
# 1. can-utils: candump vcan0 in the background, cansend 123#DEADBEEF, the frame must be seen.
# 2. the host-compiled can_raw_selftest binary: AF_CAN raw sockets bound to vcan0.
set -u
fail() { echo "selftest: FAIL: $*"; exit 1; }

echo "selftest: kernel $(uname -r) on $(hostname)"
ip -details link show vcan0 | grep -q vcan || fail "vcan0 missing"
for t in candump cansend; do command -v $t >/dev/null || { echo "selftest: $t not found (install can-utils)"; exit 77; }; done

log=/tmp/candump.log
timeout 20 candump -L -n 1 vcan0 >"$log" 2>&1 &
dump=$!
# candump may not have bound its socket yet (and /proc/net/can/rcvlist_all names vcan0 even
# with no receiver): send the frame every 0.2 s until candump has seen one and exited.
i=0
while kill -0 $dump 2>/dev/null; do
    cansend vcan0 123#DEADBEEF || fail "cansend failed"
    i=$((i + 1)); [ $i -le 90 ] || break
    sleep 0.2
done
wait $dump || fail "candump did not exit with one frame (rc $?): $(cat "$log")"
echo "selftest: candump saw: $(cat "$log")"
grep -q 'vcan0 123#DEADBEEF' "$log" || fail "frame 123#DEADBEEF not seen by candump"

if [ $# -ge 1 ]; then
    "$1" vcan0 || fail "can_raw_selftest failed (rc $?)"
fi
echo "selftest: PASS"

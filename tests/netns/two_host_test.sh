#!/usr/bin/env bash
# Two hosts on one machine (ctest label netns): two network namespaces joined by a veth pair,
# the operator role (deploy/operator.sh) in one and the robot role (deploy/robot.sh) in the
# other, each with the deploy scripts' own configuration, and a teleop-monitor on the robot
# side. Checks, from the monitor's --report JSON of one short run per phase:
#   flow   samples flow end to end over unicast_peers.xml: hand and arm states carry origin stamps
#   down   the veth link down: both servers report STALE_COMMAND (the hand then SAFE_POSE; command timeout
#          200 ms), the robot-side monitor still receives their states; down for longer than
#          the participants' 5 s lease, so the link's return needs rediscovery
#   up     the link up again: OK / TRACKING again, with nothing restarted
#   delay  two_host_delay_1s.xml (multicast LAN + delay_1s.xml): hand-state latency p50 1000..1100 ms
#   secure lan_multicast.xml (the roles' default) with DDS Security (docs/security.md):
#          certificates generated, one bundle per host, both roles --secure --peer (a secured
#          copy of a multicast profile discovers by unicast), a secured monitor: the flow as above
#
#   two_host_test.sh SOURCE_DIR BUILD_DIR
# Exit 0 passed, 1 failed, 77 skipped (not root, or namespaces or veth cannot be made: ctest's
# SKIP_RETURN_CODE). Addresses (10.251.X.0/30) exist only inside the two namespaces it makes;
# they, the veth pair and every process in them are removed on exit, failure included.
set -uo pipefail

readonly kSkip=77
[ $# -eq 2 ] || { echo "usage: $0 SOURCE_DIR BUILD_DIR" >&2; exit 2; }
src="$(realpath "$1")"
build="$(realpath "$2")"
here="$(dirname "$(realpath "${BASH_SOURCE[0]}")")"
source "$here/netns_lib.sh"

skip() { echo "SKIPPED: $*"; exit "$kSkip"; }
[ "$(id -u)" -eq 0 ] || skip "network namespaces need root"
command -v ip >/dev/null || skip "no ip (iproute2)"
command -v python3 >/dev/null || { echo "FAILED: python3 is needed to read the reports" >&2; exit 1; }
for exe in teleop-glove teleop-tracker teleop-mapper teleop-hand-sim teleop-hand-server teleop-arm-server teleop-monitor; do
  [ -x "$build/bin/$exe" ] || { echo "FAILED: $build/bin/$exe is missing (build first)" >&2; exit 1; }
done

# Names unique to this run; X from the pid (two runs may share X: each pair of namespaces
# has its own network, so their addresses never meet).
id="tdn$$"
ns_op="$id-op" ns_rb="$id-rb"
veth_op="${id}o" veth_rb="${id}r"
x=$(( $$ % 256 ))
addr_op="10.251.$x.1" addr_rb="10.251.$x.2"
work="$build/netns/$(date +%Y%m%d-%H%M%S)-$$"
mkdir -p "$work"
start_s=$SECONDS

# A DDS domain of the tests' range, held like TestDomain (tests/integration/support) holds it.
mkdir -p /tmp/teleop-dds-test-domains
domain=""
for d in $(seq 1 100); do
  exec 9>"/tmp/teleop-dds-test-domains/$d.lock"
  if flock -n 9; then domain=$d; break; fi
done
[ -n "$domain" ] || { echo "FAILED: no free DDS test domain in 1..100" >&2; exit 1; }

robot_pid="" op_pid=""
made_op=0 made_rb=0
cleanup() {
  local rc=$? pid t
  trap - EXIT INT TERM
  for pid in $op_pid $robot_pid; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in $op_pid $robot_pid; do
    for ((t = 0; t < 80; t++)); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
  done
  [ "$made_op" = 0 ] || netns_remove "$ns_op" netns
  [ "$made_rb" = 0 ] || netns_remove "$ns_rb" netns
  echo "netns: work folder $work ($((SECONDS - start_s)) s)"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

ip netns add "$ns_op" 2>"$work/netns.err" || skip "ip netns add failed: $(cat "$work/netns.err")"
made_op=1
ip netns add "$ns_rb" 2>"$work/netns.err" || skip "ip netns add failed: $(cat "$work/netns.err")"
made_rb=1
# Both ends are created inside the namespaces: nothing appears in this host's own network.
ip link add "$veth_op" netns "$ns_op" type veth peer name "$veth_rb" netns "$ns_rb" 2>"$work/netns.err" ||
  skip "no veth pair: $(cat "$work/netns.err")"
ip -n "$ns_op" link set lo up && ip -n "$ns_rb" link set lo up &&
  ip -n "$ns_op" addr add "$addr_op/30" dev "$veth_op" &&
  ip -n "$ns_rb" addr add "$addr_rb/30" dev "$veth_rb" &&
  ip -n "$ns_op" link set "$veth_op" up && ip -n "$ns_rb" link set "$veth_rb" up ||
  { echo "FAILED: setting up the namespaces' addresses" >&2; exit 1; }
# Fast DDS lists the interfaces once, when a participant is made: a component started before
# its link is running (IFF_RUNNING comes up a moment after 'link set up') never announces that
# address. Wait for both ends to be running before starting anything.
link_running() { ip -n "$1" -o link show dev "$2" | grep -q '[<,]LOWER_UP[,>].* state UP'; }
for ((t = 0; t < 50; t++)); do
  link_running "$ns_op" "$veth_op" && link_running "$ns_rb" "$veth_rb" && break
  sleep 0.1
done
link_running "$ns_op" "$veth_op" && link_running "$ns_rb" "$veth_rb" ||
  { echo "FAILED: the veth pair did not come up within 5 s" >&2; exit 1; }
echo "netns: operator $ns_op $addr_op <-> robot $ns_rb $addr_rb, domain $domain"

failures=0
check() {  # check DESCRIPTION COMMAND...: counts a failure, goes on
  local what="$1"
  shift
  if "$@"; then echo "  ok: $what"; else echo "  FAILED: $what" >&2; failures=$((failures + 1)); fi
}
declare -A R=()
load() {  # load PHASE: the phase's report into R; its summary (stderr) into the output
  local k val
  R=()
  python3 "$here/report.py" "$work/$1.json" "$1" >"$work/$1.kv" ||
    { echo "FAILED: cannot read $work/$1.json" >&2; exit 1; }
  while read -r k val; do R[$k]=$val; done <"$work/$1.kv"
}
v() { echo "${R[$1]:-0}"; }  # v TOPIC:FIELD, e.g. v hand/state:status.OK
ge() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a >= b) }'; }
le() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a <= b) }'; }
in_range() { ge "$1" "$2" && le "$1" "$3"; }
now_ms() { echo $(( $(date +%s%N) / 1000000 )); }

tail_role() {  # the roles' output and the end of every component log of this run
  local f
  for f in "$work"/"$1"-*.out "$work"/"$1"-*/*.log; do
    [ -f "$f" ] && { echo "--- $f" >&2; tail -n 15 "$f" >&2; }
  done
}
dump_network() {  # what each namespace has bound, for a failure's diagnosis
  local ns
  for ns in "$ns_op" "$ns_rb"; do
    echo "--- $ns: ip -br addr; ss -ulnp" >&2
    ip -n "$ns" -br addr >&2
    ip netns exec "$ns" ss -ulnp >&2
  done
}
rb_security="" op_security=""  # the hosts' --secure bundles (the secure phase)
# The roles run every component SCHED_FIFO (--rt-priority, as a lab's rig would), where this
# machine permits it (it does as root, which this test needs anyway).
rt_priority=""
! chrt -f 10 true 2>/dev/null || rt_priority=10
start_roles() {  # start_roles TAG QOS
  ip netns exec "$ns_rb" env TELEOP_SECURITY_DIR="$rb_security" TELEOP_RT_PRIORITY="$rt_priority" "$src/deploy/robot.sh" --qos "$2" --peer "$addr_op" --domain "$domain" \
    --build-dir "$build" --log-dir "$work/$1-robot" >"$work/$1-robot.out" 2>&1 &
  robot_pid=$!
  ip netns exec "$ns_op" env TELEOP_SECURITY_DIR="$op_security" TELEOP_RT_PRIORITY="$rt_priority" "$src/deploy/operator.sh" --qos "$2" --peer "$addr_rb" --domain "$domain" \
    --build-dir "$build" --log-dir "$work/$1-operator" >"$work/$1-operator.out" 2>&1 &
  op_pid=$!
}
roles_alive() {
  kill -0 "$robot_pid" 2>/dev/null && kill -0 "$op_pid" 2>/dev/null && return 0
  echo "FAILED: a role stopped by itself" >&2
  return 1
}
stop_roles() {  # stop_roles TAG: SIGTERM both, each must exit 0 (a clean stop of every component)
  local rc_op rc_rb t0
  t0=$(now_ms)
  kill -TERM "$op_pid" "$robot_pid" 2>/dev/null
  if wait "$op_pid"; then rc_op=0; else rc_op=$?; fi
  if wait "$robot_pid"; then rc_rb=0; else rc_rb=$?; fi
  op_pid="" robot_pid=""
  echo "  $1: roles stopped in $(( $(now_ms) - t0 )) ms"
  check "$1: operator.sh exits 0 on SIGTERM (got $rc_op)" [ "$rc_op" -eq 0 ]
  check "$1: robot.sh exits 0 on SIGTERM (got $rc_rb)" [ "$rc_rb" -eq 0 ]
}
monitor() {  # monitor PHASE ROLE_TAG SECONDS [QOS]: the robot-side monitor, with the robot role's QoS file
  local t0
  t0=$(now_ms)
  ip netns exec "$ns_rb" "$build/bin/teleop-monitor" --domain "$domain" \
    --qos "${4:-$work/$2-robot/qos.xml}" --duration "$3" --report "$work/$1.json" >"$work/$1.log" 2>&1 ||
    { echo "FAILED: the $1 monitor failed:" >&2; tail -n 20 "$work/$1.log" >&2; exit 1; }
  echo "  $1 monitor: ${3} s run in $(( $(now_ms) - t0 )) ms"
}

# --- flow: unicast initial peers, no multicast (the Wi-Fi profile) -------------------------
echo "== flow (config/qos/unicast_peers.xml)"
start_roles main "$src/config/qos/unicast_peers.xml"
sleep 2.5
roles_alive || { tail_role main; exit 1; }
monitor flow main 3
load flow
check "flow: hand commands cross the link" ge "$(v hand/command:samples)" 100
check "flow: hand states carry origin stamps" ge "$(v hand/state:count)" 100
check "flow: arm states carry origin stamps" ge "$(v arm/state:count)" 100
check "flow: hand status OK" ge "$(v hand/state:status.OK)" 1
check "flow: arm status TRACKING" ge "$(v arm/state:status.TRACKING)" 1
if [ -n "$rt_priority" ]; then
  # Every component of both roles, and every one of its threads (Fast DDS's among them).
  thread_policies() { local t; for t in /proc/"$1"/task/*; do chrt -p "${t##*/}" | sed -n 's/.*policy: //p'; done; }
  all_fifo() { [ -n "$1" ] && [ -n "$(thread_policies "$1")" ] && ! thread_policies "$1" | grep -qv '^SCHED_FIFO$'; }
  for exe in teleop-hand-sim teleop-hand-server teleop-arm-server teleop-mapper teleop-glove teleop-tracker; do
    pid=$(pgrep -f "bin/$exe --domain $domain " | head -n 1 || true)
    got=$([ -z "$pid" ] && echo "no process" || thread_policies "$pid" | sort | uniq -c | tr -s ' ' | paste -sd ';')
    check "flow: --rt-priority: every thread of $exe SCHED_FIFO (got:$got)" all_fifo "$pid"
  done
else
  echo "  (SCHED_FIFO not permitted here: the roles run on the normal scheduler)"
fi

# --- down: longer than the participants' lease (5 s) -------------------------------------
echo "== down (veth $veth_op down)"
down_ms=$(now_ms)
ip -n "$ns_op" link set "$veth_op" down
sleep 0.25  # the servers' command timeout (200 ms) and a margin
monitor down main 1.5
load down
check "down: hand states still arrive on the robot host" ge "$(v hand/state:samples)" 20
# Stale from 200 ms after the last command, SAFE_POSE from 1200 ms: a monitor that took long
# to discover the robot's participants (a loaded machine) sees only the latter.
check "down: hand status STALE_COMMAND or SAFE_POSE" \
  ge "$(( $(v hand/state:status.STALE_COMMAND) + $(v hand/state:status.SAFE_POSE) ))" 20
check "down: no hand status OK" [ "$(v hand/state:status.OK)" -eq 0 ]
check "down: no hand FAULT (the hand is on the robot host)" [ "$(v hand/state:status.FAULT)" -eq 0 ]
check "down: arm status STALE_COMMAND" ge "$(v arm/state:status.STALE_COMMAND)" 20
check "down: no arm TRACKING or HOLDING" [ "$(( $(v arm/state:status.TRACKING) + $(v arm/state:status.HOLDING) ))" -eq 0 ]
check "down: no command crosses" [ "$(v hand/command:samples)" -eq 0 ]
rest_ms=$(( 6000 - ($(now_ms) - down_ms) ))
[ "$rest_ms" -le 0 ] || sleep "$(awk -v m="$rest_ms" 'BEGIN { printf "%.3f", m / 1000 }')"
roles_alive || { tail_role main; exit 1; }

# --- up: the same processes, rediscovered --------------------------------------------------
echo "== up (veth $veth_op up after $(( $(now_ms) - down_ms )) ms)"
ip -n "$ns_op" link set "$veth_op" up
sleep 2.5  # announcements every 1 s (leaseAnnouncement) rediscover the peers
monitor up main 2.5
load up
check "up: hand commands cross again" ge "$(v hand/command:samples)" 50
check "up: hand status OK again" ge "$(v hand/state:status.OK)" 50
check "up: arm status TRACKING again" ge "$(v arm/state:status.TRACKING)" 1
check "up: hand states carry new origin stamps" ge "$(v hand/state:count)" 50
roles_alive || { tail_role main; exit 1; }
check "up: no component restarted (one start line per component)" \
  [ "$(cat "$work/main-robot/commands.txt" "$work/main-operator/commands.txt" | wc -l)" -eq 6 ]
[ "$failures" -eq 0 ] || dump_network
stop_roles main

# --- delay: the paper's 1 s condition across the hosts, multicast LAN profile -------------
echo "== delay (config/qos/two_host_delay_1s.xml)"
start_roles delay "$src/config/qos/two_host_delay_1s.xml"
sleep 3  # discovery, then the first commands leave the delay line 1 s after they were made
roles_alive || { tail_role delay; exit 1; }
monitor delay delay 3
load delay
check "delay: hand states carry origin stamps" ge "$(v hand/state:count)" 100
check "delay: hand-state latency p50 $(v hand/state:p50) ms in [1000, 1100]" in_range "$(v hand/state:p50)" 1000 1100
check "delay: arm-state latency p50 $(v arm/state:p50) ms in [1000, 1100]" in_range "$(v arm/state:p50)" 1000 1100
# The servers' staleness check allows for the configured delay: while delayed commands flow the
# hand is OK. A stall of the operator host for more than the 200 ms timeout is a genuine
# STALE_COMMAND (seen on a loaded 2-core machine), hence a share, not zero; the exact rule
# is tests/integration/delay_test.cpp's.
check "delay: hand status OK ($(v hand/state:status.OK)), STALE_COMMAND ($(v hand/state:status.STALE_COMMAND)) at most a tenth" \
  [ "$(( 10 * $(v hand/state:status.STALE_COMMAND) ))" -le "$(v hand/state:samples)" ]
stop_roles delay

# --- secure: DDS Security across the hosts, as docs/security.md sets it up -----------------
echo "== secure (config/qos/lan_multicast.xml, --secure: unicast discovery to --peer)"
sec="$src/deploy/security/teleop-security.sh"
{ "$sec" generate --dir "$work/security" &&
  "$sec" bundle --dir "$work/security" --to "$work/security-operator" glove tracker mapper &&
  "$sec" bundle --dir "$work/security" --to "$work/security-robot" hand-server arm-server monitor
} >"$work/security.log" 2>&1 || { cat "$work/security.log" >&2; echo "FAILED: making the certificates" >&2; exit 1; }
check "secure: no host bundle holds the CA key" \
  [ "$(find "$work/security-operator" "$work/security-robot" -name ca.key | wc -l)" -eq 0 ]
op_security="$work/security-operator" rb_security="$work/security-robot"
start_roles secure "$src/config/qos/lan_multicast.xml"
op_security="" rb_security=""
sleep 3.5  # discovery and the authentication handshakes
roles_alive || { tail_role secure; exit 1; }
"$sec" qos --dir "$work/security-robot" --identity monitor --base "$work/secure-robot/qos.xml" \
  --peer "$addr_op" --out "$work/secure-robot/qos-monitor.xml" || exit 1
check "secure: the secured copies of the multicast profile discover by unicast to the other host" \
  [ "$(grep -l "<address>$addr_op</address>" "$work"/secure-robot/qos-*.xml | wc -l)" -eq 3 ]
monitor secure secure 6 "$work/secure-robot/qos-monitor.xml"
load secure
check "secure: the monitor ran secured" grep -q '"secured": true' "$work/secure.json"
check "secure: hand commands cross the link" ge "$(v hand/command:samples)" 100
check "secure: hand states carry origin stamps" ge "$(v hand/state:count)" 100
check "secure: arm states carry origin stamps" ge "$(v arm/state:count)" 100
check "secure: every component logged its security plugins" \
  [ "$(grep -l 'security: auth=builtin.PKI-DH, access=builtin.Access-Permissions, crypto=builtin.AES-GCM-GMAC' \
        "$work"/secure-robot/*.log "$work"/secure-operator/*.log | wc -l)" -eq 5 ]
stop_roles secure

[ "$failures" -eq 0 ] || { tail_role main; tail_role delay; tail_role secure; echo "netns: FAILED ($failures checks)" >&2; exit 1; }
echo "netns: PASSED"

#!/usr/bin/env bash
# A soak of the whole pipeline on this machine, for N minutes:
#   deploy/soak.sh [--minutes N] [--rate HZ] [--rt-priority N] [--build-dir DIR] [--out DIR] [--no-build]
# Glove and tracker at HZ (default 1000), mapper, simulated hand (at most one state per 2 ms,
# the bus load docs/can-protocol.md asks for at 1 kHz), hand server, arm server and monitor.
# Once a minute it prints what each topic delivered in that minute (samples, lost), the
# latency percentiles of the minute (the monitor's fixed-bin histograms, within 1 %) and each
# component's resident set (VmRSS). At the end, the control path's own counts (what the glove
# and tracker published, the mapper mapped, the hand server sent, the hand applied and the arm
# server received, from their exit lines: samples the monitor alone missed are not lost to
# the robot), and a verdict (deploy/soak_verdict.py): PASS when each hop of the control path
# lost no more than docs/bench.md ("What the control path may lose") allows a loaded 2-core
# machine on this scheduler, every topic had samples every minute and no component's RSS grew
# by 1 MB or more from the end of minute 2 to the end; else FAIL, naming the hop and its count
# (or what else failed). What the monitor alone missed is reported, not judged. --rt-priority N
# runs every component SCHED_FIFO at N, as deploy/operator.sh and robot.sh do (root).
# Exit 0 on PASS, 1 on FAIL (or a component died, or SCHED_FIFO is not allowed), 2 on a bad
# option, 130 on Ctrl-C (every component it started is stopped first).
# Writes BUILD_DIR/soak/<time>/: minutes.jsonl (the monitor's per-minute report), rss.tsv,
# report.json (the monitor's whole-run report), table.txt, the components' logs.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

minutes=10
rate=1000
build_dir="$TELEOP_ROOT/build"
out=""
build=1
rt_priority=""

usage() { sed -n '2,3p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case "$1" in
    --minutes) minutes="${2:-}"; shift 2 ;;
    --rate) rate="${2:-}"; shift 2 ;;
    --build-dir) build_dir="$(realpath -m "$2")"; shift 2 ;;
    --out) out="$(realpath -m "$2")"; shift 2 ;;
    --no-build) build=0; shift ;;
    --rt-priority) rt_priority="${2:-}"; shift 2 ;;
    -h|--help) sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "soak: unknown option '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
[[ "$minutes" =~ ^[0-9]+$ ]] && [ "$minutes" -ge 1 ] && [ "$minutes" -le 600 ] ||
  { echo "soak: --minutes '$minutes': expected whole minutes in [1, 600]" >&2; exit 2; }
[[ "$rate" =~ ^[0-9]+$ ]] && [ "$rate" -ge 10 ] && [ "$rate" -le 2000 ] ||
  { echo "soak: --rate '$rate': expected an integer rate in [10, 2000] Hz" >&2; exit 2; }
rt=()
scheduler=normal
if [ -n "$rt_priority" ]; then teleop_rt_sched soak "$rt_priority" || exit $?; scheduler=rt; fi
command -v python3 >/dev/null || { echo "soak: FAILED: python3 is missing (deploy/setup.sh)" >&2; exit 1; }

bin="$build_dir/bin"
components=(hand-sim hand-server arm-server mapper monitor glove tracker)
if [ "$build" = 1 ]; then
  echo "soak: building in $build_dir"
  { { [ -f "$build_dir/build.ninja" ] || cmake -S "$TELEOP_ROOT" -B "$build_dir" -G Ninja; } &&
    cmake --build "$build_dir" --target $(printf 'teleop-%s ' "${components[@]}"); } \
    >"$TELEOP_ROOT/.soak-build.log" 2>&1 ||
    { tail -n 30 "$TELEOP_ROOT/.soak-build.log" >&2; echo "soak: FAILED: build (log: $TELEOP_ROOT/.soak-build.log)" >&2; exit 1; }
fi
for c in "${components[@]}"; do
  [ -x "$bin/teleop-$c" ] || { echo "soak: FAILED: $bin/teleop-$c is missing (build first)" >&2; exit 1; }
done

[ -n "$out" ] || out="$build_dir/soak/$(date -u +%Y%m%d-%H%M%S)"
mkdir -p "$out"

# One DDS domain (and so CAN ports) for the whole run that no test or bench shares.
teleop_claim_domain soak || exit 1

declare -A pids=()
stop_all() {  # SIGTERM, then SIGKILL after 5 s, every component still running
  local name t
  for name in "${!pids[@]}"; do kill -TERM "${pids[$name]}" 2>/dev/null || true; done
  for ((t = 0; t < 50; t++)); do
    local alive=0
    for name in "${!pids[@]}"; do kill -0 "${pids[$name]}" 2>/dev/null && alive=1; done
    [ "$alive" = 0 ] && break
    sleep 0.1
  done
  for name in "${!pids[@]}"; do kill -KILL "${pids[$name]}" 2>/dev/null || true; done
}
trap 'stop_all' EXIT
trap 'echo; echo "soak: interrupted; components stopped (logs in $out)" >&2; stop_all; exit 130' INT TERM
start() {  # start NAME ARGS...: in the background, its log in out/NAME.log
  local name="$1"
  shift
  echo "$name: $*" >>"$out/commands.txt"
  "${rt[@]}" "$@" >"$out/$name.log" 2>&1 &
  pids[$name]=$!
}
rss_kb() { awk '/^VmRSS:/ {print $2}' "/proc/$1/status" 2>/dev/null || echo 0; }
check_alive() {
  local name
  for name in "${!pids[@]}"; do
    if ! kill -0 "${pids[$name]}" 2>/dev/null; then
      echo "soak: FAIL: $name died; its log ($out/$name.log):" >&2
      tail -n 20 "$out/$name.log" >&2
      exit 1
    fi
  done
}

printf 'min_state_period_ms: 2\n' >"$out/hand_sim.yaml"
c=(--domain "$domain")
echo "soak: $minutes min, glove and tracker at $rate Hz, domain $domain, ${rt[*]:-the normal scheduler}; output in $out"
echo "soak: machine load at start: $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 min) on $(nproc) cores"
start hand-sim "$bin/teleop-hand-sim" "${c[@]}" --config "$out/hand_sim.yaml"
start hand-server "$bin/teleop-hand-server" "${c[@]}"
start arm-server "$bin/teleop-arm-server" "${c[@]}"
start mapper "$bin/teleop-mapper" "${c[@]}"
start monitor "$bin/teleop-monitor" "${c[@]}" --interval 60 --interval-report "$out/minutes.jsonl" \
  --report "$out/report.json"
sleep 1  # let discovery match the servers before the operator starts
# Bounded: the operator stops by itself a minute after the soak should have ended.
start glove "$bin/teleop-glove" "${c[@]}" --rate "$rate" --duration $(( minutes * 60 + 60 )) --wait-readers 2
start tracker "$bin/teleop-tracker" "${c[@]}" --rate "$rate" --duration $(( minutes * 60 + 60 )) --wait-readers 2

printf 'minute\t%s\n' "$(IFS=$'\t'; echo "${components[*]}")" >"$out/rss.tsv"
table() {  # table MINUTE: one line of the table, from the monitor's line and rss.tsv
  python3 - "$out/minutes.jsonl" "$out/rss.tsv" "$1" <<'PY'
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
minute = int(sys.argv[3])
m = lines[minute - 1]
rss = [l.rstrip("\n").split("\t") for l in open(sys.argv[2])]
head, row = rss[0], rss[minute]
short = {"teleop/glove": "glove", "teleop/wrist": "wrist", "teleop/hand/command": "hand cmd",
         "teleop/arm/command": "arm cmd", "teleop/hand/state": "hand state",
         "teleop/arm/state": "arm state"}
if minute == 1:
    print("minute  " + "  ".join(f"{short[t['topic']]:>17}" for t in m["topics"]) +
          "   latency p50/p99 ms: hand state  arm state   RSS MB: " +
          " ".join(f"{h:>11}" for h in head[1:]))
    print("        " + "  ".join(f"{'samples/lost':>17}" for t in m["topics"]))
cells = "  ".join(f"{t['samples']:>10}/{t['lost']:<6}" for t in m["topics"])
lat = {t["topic"]: t["latency_ms"] for t in m["topics"]}
def pct(topic):
    l = lat[topic]
    return f"{l['p50']:.2f}/{l['p99']:.2f}" if l["count"] else "-"
print(f"{minute:>6}  {cells}   {'':19}{pct('teleop/hand/state'):>11}  {pct('teleop/arm/state'):>11}   " +
      f"{'':8} " + " ".join(f"{int(v) / 1024:>11.1f}" for v in row[1:]))
PY
}

# Once a minute: the monitor's line for that minute, then every component's RSS.
deadline=$(( SECONDS + minutes * 60 + 120 ))
for ((m = 1; m <= minutes; m++)); do
  while n=$(grep -c . "$out/minutes.jsonl" 2>/dev/null || true); [ "${n:-0}" -lt "$m" ]; do
    check_alive
    [ "$SECONDS" -lt "$deadline" ] || { echo "soak: FAIL: the monitor wrote no report for minute $m in time" >&2; exit 1; }
    sleep 0.5
  done
  row="$m"
  for name in "${components[@]}"; do row+=$'\t'"$(rss_kb "${pids[$name]}")"; done
  echo "$row" >>"$out/rss.tsv"
  table "$m" | tee -a "$out/table.txt"
done

# Stop the operator first, then the rest (the monitor last: its report has the whole run).
for name in glove tracker mapper arm-server hand-server hand-sim monitor; do
  kill -TERM "${pids[$name]}" 2>/dev/null || true
  for ((t = 0; t < 50; t++)); do kill -0 "${pids[$name]}" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "${pids[$name]}" 2>/dev/null; then
    kill -KILL "${pids[$name]}" 2>/dev/null || true
    echo "soak: FAIL: $name did not stop within 5 s of SIGTERM" >&2
    exit 1
  fi
  if wait "${pids[$name]}"; then rc=0; else rc=$?; fi
  unset "pids[$name]"
  [ "$rc" -eq 0 ] || { echo "soak: FAIL: $name exited with code $rc ($out/$name.log)" >&2; tail -n 20 "$out/$name.log" >&2; exit 1; }
done
trap - EXIT

# The verdict (deploy/soak_verdict.py): the control path's losses against the bound
# docs/bench.md states for this scheduler, the monitor's as its own, the RSS check.
set +e
python3 "$TELEOP_ROOT/deploy/soak_verdict.py" "$out" "$minutes" "$scheduler" | tee -a "$out/table.txt"
verdict=${PIPESTATUS[0]}
set -e
exit "$verdict"

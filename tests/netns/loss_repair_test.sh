#!/usr/bin/env bash
# Reliability on a lossy link (ctest label netns): in a network namespace of its own, an
# nftables rule drops a random share of every UDP datagram (discovery, DATA, HEARTBEAT,
# ACKNACK and repairs alike), and one command hop (teleop-bench-floor: the project's
# Participant, Writer and Reader on teleop/hand/command, the pipeline's QoS file) runs at
# 1 kHz through it. Per QoS file, two runs: the file as is (RELIABLE), then the same file
# with BEST_EFFORT everywhere, the baseline: what the link loses when nothing repairs it.
#   control   the best-effort run has sequence gaps: the rule reaches the data
#   repaired  the reliable run loses (sequence gaps, or samples missing at the end) at most a
#             tenth of what the best-effort run lost. Not none: Fast DDS 2.9 learns of a loss
#             from the heartbeat it adds when the writer's history is full, so a repair can
#             come too late for a history of 20 (docs/qos.md, "Repairs": the shipped timings
#             lost 3 of 5963 at 3 %, the earlier ones 82 of 5976, best-effort 164).
# Samples written before the reader matched are reported, not judged: under loss, discovery
# may match the writer's side a second before the reader's. Prints, per run: datagrams
# dropped, samples received late (over 2 ms: held behind a repair), the worst latency.
#
#   loss_repair_test.sh SOURCE_DIR BUILD_DIR [DROP_PERCENT [QOS_FILE...]]
# DROP_PERCENT defaults to 3; the QoS files to the shipped default.xml, what a deployment
# runs (a lab checks its own file this way; it needs a teleop/hand/command profile).
# Exit 0 passed, 1 failed, 77 skipped (not root, no nft, or the namespace cannot be made:
# ctest's SKIP_RETURN_CODE). The namespace and every process in it are removed on exit.
set -uo pipefail

readonly kSkip=77
[ $# -ge 2 ] || { echo "usage: $0 SOURCE_DIR BUILD_DIR [DROP_PERCENT [QOS_FILE...]]" >&2; exit 2; }
src="$(realpath "$1")"
build="$(realpath "$2")"
drop="${3:-3}"
files=("$src/config/qos/default.xml")
if [ $# -ge 4 ]; then files=("${@:4}"); fi
for f in "${files[@]}"; do
  [ -r "$f" ] || { echo "loss_repair_test.sh: cannot read QoS file '$f'" >&2; exit 2; }
done
[[ "$drop" =~ ^[0-9]+$ ]] && [ "$drop" -ge 1 ] && [ "$drop" -le 50 ] ||
  { echo "loss_repair_test.sh: DROP_PERCENT must be 1..50, not '$drop'" >&2; exit 2; }

source "$(dirname "$(realpath "${BASH_SOURCE[0]}")")/netns_lib.sh"
skip() { echo "SKIPPED: $*"; exit "$kSkip"; }
[ "$(id -u)" -eq 0 ] || skip "network namespaces and nftables need root"
command -v ip >/dev/null || skip "no ip (iproute2)"
command -v nft >/dev/null || skip "no nft (Debian nftables; deploy/setup.sh installs it)"
floor="$build/tests/bench/teleop-bench-floor"
[ -x "$floor" ] || { echo "FAILED: $floor is missing (build first)" >&2; exit 1; }

ns="tlr$$"
work="$build/netns/loss-$(date +%Y%m%d-%H%M%S)-$$"
mkdir -p "$work"
made=0
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  [ "$made" = 0 ] || netns_remove "$ns" loss
  echo "loss: work folder $work"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

ip netns add "$ns" 2>"$work/netns.err" || skip "ip netns add failed: $(cat "$work/netns.err")"
made=1
ip -n "$ns" link set lo up || { echo "FAILED: cannot bring lo up in $ns" >&2; exit 1; }
# Fast DDS's UDP transport sends to 127.0.0.1 and to the multicast discovery group over lo.
ip -n "$ns" route add 239.0.0.0/8 dev lo 2>/dev/null || true
ip netns exec "$ns" nft -f - <<EOF || skip "nft cannot load a rule here (nf_tables, numgen)"
table inet teleop_loss {
  chain out {
    type filter hook output priority 0; policy accept;
    meta l4proto udp numgen random mod 100 < $drop counter drop
  }
}
EOF

dropped() {  # the rule's packet counter so far
  ip netns exec "$ns" nft list table inet teleop_loss | sed -n 's/.*counter packets \([0-9]*\).*/\1/p'
}

failures=0
fail() { echo "FAILED: $*"; failures=$((failures + 1)); }

# run NAME QOS_FILE: one 1 kHz hop of 6 s; sets published, received, gaps, late, worst_ms, lost_dgrams
run() {
  local name=$1 qos=$2 before
  before=$(dropped)
  ip netns exec "$ns" "$floor" --role sub --domain 0 --qos "$qos" --rate 1000 --duration 12 \
    --out "$work/$name.csv" >"$work/$name.sub.log" 2>&1 &
  local sub=$!
  sleep 0.3
  ip netns exec "$ns" "$floor" --role pub --domain 0 --qos "$qos" --rate 1000 --duration 6 \
    --wait-readers 1 >"$work/$name.pub.log" 2>&1
  local pub_rc=$?
  # The publisher waits (at most 2 s) for its last samples to be acknowledged before it ends.
  sleep 0.5
  kill -TERM "$sub" 2>/dev/null
  wait "$sub"
  lost_dgrams=$(( $(dropped) - before ))
  published=$(sed -n 's/.*published \([0-9]*\) samples.*/\1/p' "$work/$name.pub.log")
  if [ "$pub_rc" -ne 0 ] || [ -z "$published" ]; then
    fail "$name: the publisher failed (exit $pub_rc): $(tail -2 "$work/$name.pub.log")"
    published=0 received=0 gaps=0 late=0 worst_ms=0 head=0 tail_missing=0
    return
  fi
  read -r received first last gaps late worst_ms < <(python3 - "$work/$name.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
seqs = sorted({int(r["seq"]) for r in rows})
lat = [(int(r["recv_ns"]) - int(r["stamp_ns"])) / 1e6 for r in rows]
gaps = (seqs[-1] - seqs[0] + 1 - len(seqs)) if seqs else 0
print(len(seqs), seqs[0] if seqs else -1, seqs[-1] if seqs else -1, gaps,
      sum(1 for x in lat if x > 2.0), f"{max(lat) if lat else 0:.1f}")
PY
)
  # Samples written before the reader had matched the writer are not the link's losses:
  # under loss, discovery can match the writer's side first (it then starts writing) and
  # the reader's side a second later. Everything from the first sample received on counts.
  head=$(( first < 0 ? 0 : first ))
  tail_missing=$(( last < 0 ? published : published - 1 - last ))
  echo "loss: $name: $published published, $received received from seq $head on" \
       "($head written before the reader matched), $gaps in gaps, $tail_missing missing at the end;" \
       "$lost_dgrams datagrams dropped; $late received over 2 ms late, worst $worst_ms ms"
}

for qos in "${files[@]}"; do
  name=$(basename "$qos" .xml)
  be="$work/$name.best_effort.xml"
  sed 's|<kind>RELIABLE</kind>|<kind>BEST_EFFORT</kind>|g' "$qos" >"$be"
  run "$name.best_effort" "$be"
  be_lost=$(( gaps + tail_missing ))
  [ "$published" -gt 0 ] && [ "$gaps" -gt 0 ] ||
    fail "$name.best_effort: no gap with BEST_EFFORT ($received of $published): the rule does not reach the data"

  run "$name" "$qos"
  lost=$(( gaps + tail_missing ))
  [ "$lost_dgrams" -gt 0 ] || fail "$name: the rule dropped nothing; this run cannot show repairs"
  [ "$received" -ge $(( published / 2 )) ] ||
    fail "$name: only $received of $published samples after the reader matched: too few to judge"
  if [ "$published" -gt 0 ] && [ $(( lost * 10 )) -le "$be_lost" ]; then
    echo "loss: $name: RELIABLE lost $lost, BEST_EFFORT $be_lost on the same link"
  else
    fail "$name: RELIABLE lost $lost ($gaps in gaps, $tail_missing at the end) on a $drop % lossy link, more than a tenth of BEST_EFFORT's $be_lost"
  fi
done

[ "$failures" -eq 0 ] || { echo "loss: $failures check(s) failed"; exit 1; }
echo "loss: PASSED ($drop % of UDP datagrams dropped)"

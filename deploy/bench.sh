#!/usr/bin/env bash
# The benchmarks, in one run on this machine, every figure beside its baseline measured in the
# same run (numbers on a shared machine compare only within one run):
#   deploy/bench.sh [--quick] [--duration S] [--rates "100 1000"] [--transports "shm udp"]
#                   [--hands "sah adapt"] [--startup-runs N] [--no-security] [--no-loaded]
#                   [--rt-priority N | --no-rt] [--out DIR] [--build-dir DIR] [--no-setup] [--no-build]
# - the floor: one DDS hop with the pipeline's classes, type size, QoS files and transports
#   (tests/bench/teleop-bench-floor), beside two baselines at the same rate: the smallest
#   Fast DDS pair (tests/bench/teleop-bench-rawpair: default QoS, the same type and size, the
#   same transport; best-effort, and reliable), and Cyclone DDS's ddsperf ping/pong;
# - the pipeline per stage (recorded by teleop-record; the hand server's inner stages by its
#   --stats), at each rate over shared memory and over UDP only, with CPU per component, for
#   each hand of --hands: sah (paper 1: the CyberGlove operator, the hybrid mapping, the SAH
#   hand) and adapt (paper 2: the gesture operator's 20 joint angles, the gesture mapping of
#   config/mapping/adapt_manus.yaml, SVM + progress regression + waypoint playback, the ADAPT
#   hand's 12 motors); both hands at every rate and transport, beside the same floor;
# - the 1000 ms delay line's error, beside the machine's wake-up precision (first hand);
# - under load (not with --no-loaded): one busy loop per core beside the pipeline, the delay
#   line and the pipeline at the last rate over the first transport again, beside the same
#   figures unloaded and the timer's wake-up error under the same load;
# - real-time (not with --no-rt; where SCHED_FIFO is permitted): the pipeline at the last rate
#   over the first transport, first hand, every component SCHED_FIFO (--rt-priority, default
#   20; deploy/operator.sh and robot.sh --rt-priority), unloaded and beside the busy loops,
#   each beside the same run on the normal scheduler;
# - start-up: launch to the first hand state, with the tuned and the stock discovery
#   announcements (first hand; the others: tuned), beside the floor's launch-to-first-sample;
# - training (with adapt): teleop-train --data on SIMULATED operators' labelled data sets of
#   the paper's size (teleop-dataset simulate), beside teleop-train --seed on the synthetic
#   generator's samples of the same counts (--quick: at most 100 MLP epochs in both);
# - the Dynamixel bus budget (tests/bench/teleop-bench-dynamixel): one cycle's wire time for 12
#   and 16 servos at 1, 3 and 4 Mbaud COMPUTED from the codec's bytes, plus the host time of a
#   real DynamixelHand cycle MEASURED over the SIMULATED chain on a pty; the rate each sustains;
# - the kernels: every Google Benchmark in build/tests/bench (the mappings, ...);
# - DDS Security: the demo pipeline secured beside plain (tests/bench/security_latency.sh).
# Writes build/bench/<time>/: results.json (one object per figure: name, value, unit,
# baseline, ratio), table.txt (printed), PNG latency histograms (gnuplot), the raw data.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

duration=8
rates="100 1000"
transports="shm udp"
hands="sah adapt"
startup_runs=3
max_epochs=1000
kernel_time=0.2
build_dir="$TELEOP_ROOT/build"
out=""
setup=1
build=1
security=1
loaded=1
rt_priority=20
rt=1

usage() { sed -n '4,6p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) duration=2; startup_runs=1; kernel_time=0.02; max_epochs=100; shift ;;
    --duration) duration="$2"; shift 2 ;;
    --rates) rates="$2"; shift 2 ;;
    --transports) transports="$2"; shift 2 ;;
    --hands) hands="$2"; shift 2 ;;
    --startup-runs) startup_runs="$2"; shift 2 ;;
    --no-security) security=0; shift ;;
    --no-loaded) loaded=0; shift ;;
    --rt-priority) rt_priority="$2"; rt=1; shift 2 ;;
    --no-rt) rt=0; shift ;;
    --out) out="$(realpath -m "$2")"; shift 2 ;;
    --build-dir) build_dir="$(realpath -m "$2")"; shift 2 ;;
    --no-setup) setup=0; shift ;;
    --no-build) build=0; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "bench: unknown option '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
[[ "$duration" =~ ^[0-9]+$ ]] && [ "$duration" -ge 2 ] ||
  { echo "bench: --duration '$duration': expected whole seconds >= 2" >&2; exit 2; }
for t in $transports; do
  case "$t" in shm|udp) ;; *) echo "bench: --transports: '$t' is not shm or udp" >&2; exit 2 ;; esac
done
[ -n "${hands// /}" ] || { echo "bench: --hands '$hands': expected sah, adapt or both (\"sah adapt\")" >&2; exit 2; }
seen_hands=" "
for h in $hands; do
  case "$h" in sah|adapt) ;; *) echo "bench: --hands: '$h' is not sah or adapt" >&2; exit 2 ;; esac
  [[ "$seen_hands" != *" $h "* ]] || { echo "bench: --hands: '$h' given twice" >&2; exit 2; }
  seen_hands+="$h "
done
read -r first_hand _ <<<"$hands"
teleop_is_rt_priority "$rt_priority" ||
  { echo "bench: --rt-priority '$rt_priority': expected an integer in [1, 99]" >&2; exit 2; }
if [ "$rt" = 1 ] && ! chrt -f "$rt_priority" true 2>/dev/null; then
  echo "bench: SCHED_FIFO is not permitted here (root, CAP_SYS_NICE or an rtprio limit): no real-time variant" >&2
  rt=0
fi
for r in $rates; do
  [[ "$r" =~ ^[0-9]+$ ]] && [ "$r" -ge 10 ] && [ "$r" -le 5000 ] ||
    { echo "bench: --rates: '$r' is not an integer rate in [10, 5000] Hz" >&2; exit 2; }
done

if [ "$setup" = 1 ]; then "$TELEOP_ROOT/deploy/setup.sh"; fi
if [ "$build" = 1 ]; then
  echo "bench: building in $build_dir"
  # Only what the bench runs (not the tests): a clean clone builds in minutes.
  # The bench's programs live under tests/: a folder configured without them (deploy/demo.sh
  # does that) is configured again with them.
  { { { [ -f "$build_dir/build.ninja" ] &&
        grep -q '^TELEOP_BUILD_TESTS:BOOL=ON' "$build_dir/CMakeCache.txt" 2>/dev/null; } ||
      cmake -S "$TELEOP_ROOT" -B "$build_dir" -G Ninja -DTELEOP_BUILD_TESTS=ON; } &&
    cmake --build "$build_dir" --target teleop-hand-sim teleop-hand-server teleop-arm-server \
      teleop-mapper teleop-glove teleop-tracker teleop-record teleop-monitor teleop-dataset teleop-train \
      bench; } >"$TELEOP_ROOT/.bench-build.log" 2>&1 ||
    { tail -n 30 "$TELEOP_ROOT/.bench-build.log" >&2; echo "bench: FAILED: build (log: $TELEOP_ROOT/.bench-build.log)" >&2; exit 1; }
fi
bin="$build_dir/bin"
floor="$build_dir/tests/bench/teleop-bench-floor"
rawpair="$build_dir/tests/bench/teleop-bench-rawpair"
for exe in "$bin/teleop-hand-sim" "$bin/teleop-hand-server" "$bin/teleop-arm-server" "$bin/teleop-mapper" \
           "$bin/teleop-glove" "$bin/teleop-tracker" "$bin/teleop-record" "$bin/teleop-dataset" \
           "$bin/teleop-train" "$floor" "$rawpair"; do
  [ -x "$exe" ] || { echo "bench: FAILED: $exe is missing (build first: cmake --build build --target all bench)" >&2; exit 1; }
done
command -v python3 >/dev/null || { echo "bench: FAILED: python3 is missing (deploy/setup.sh)" >&2; exit 1; }

[ -n "$out" ] || out="$build_dir/bench/$(date -u +%Y%m%d-%H%M%S)"
mkdir -p "$out"
qos_dir="$TELEOP_ROOT/config/qos"

# One DDS domain (and so CAN ports) for the whole run that no test or bench shares.
teleop_claim_domain bench || exit 1

declare -A pids=()
stop_all() { for name in "${!pids[@]}"; do kill -TERM "${pids[$name]}" 2>/dev/null || true; done; }
hogs=()  # the busy loops of the loaded variant
stop_hogs() { [ ${#hogs[@]} -eq 0 ] || { kill "${hogs[@]}" 2>/dev/null; wait "${hogs[@]}" 2>/dev/null; hogs=(); } || true; }
trap 'stop_all; stop_hogs; rm -rf /dev/shm/teleop-bench-$$-*' EXIT
start() {  # start DIR NAME ARGS...: in the background, its log in DIR/NAME.log
  local dir="$1" name="$2"
  shift 2
  echo "$name: $*" >>"$dir/commands.txt"
  "$@" >"$dir/$name.log" 2>&1 &
  pids[$name]=$!
}
finish() {  # finish DIR NAME: SIGTERM, wait (at most 5 s), fail loudly on a non-zero exit
  local dir="$1" name="$2" pid="${pids[$2]}" t rc
  kill -TERM "$pid" 2>/dev/null || true
  for ((t = 0; t < 50; t++)); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  kill -KILL "$pid" 2>/dev/null || true
  if wait "$pid"; then rc=0; else rc=$?; fi
  unset "pids[$name]"
  if [ "$rc" -ne 0 ]; then
    echo "bench: FAILED: $name exited with code $rc; its log ($dir/$name.log):" >&2
    tail -n 20 "$dir/$name.log" >&2
    exit 1
  fi
}
await() {  # await DIR NAME SECONDS: wait for NAME to exit on its own, fail if it does not
  local dir="$1" name="$2" limit="$3" t
  for ((t = 0; t < limit * 10; t++)); do kill -0 "${pids[$name]}" 2>/dev/null || break; sleep 0.1; done
  finish "$dir" "$name"
}
cpu_sample() {  # cpu_sample FILE: "name pid utime+stime(ticks) realtime_ns" per running process
  local file="$1" name ticks
  for name in "${!pids[@]}"; do
    ticks=$(sed 's/^.*) //' "/proc/${pids[$name]}/stat" 2>/dev/null | awk '{ print $12 + $13 }') || continue
    [ -n "$ticks" ] && echo "$name ${pids[$name]} $ticks $(date +%s%N)" >>"$file"
  done
}
cpu_window() {  # cpu_window DIR SECONDS: samples CPU over the steady part of a run of SECONDS
  local dir="$1" secs="$2"
  sleep 1
  cpu_sample "$dir/cpu_start.txt"
  sleep "$(( secs - 2 > 0 ? secs - 2 : 1 ))"
  cpu_sample "$dir/cpu_end.txt"
}
qos_of() { echo "$qos_dir/${1}_only.xml"; }

cat >"$out/machine.txt" <<EOF
date: $(date -u +%Y-%m-%dT%H:%M:%SZ)
host: $(hostname)
cpu: $(lscpu | sed -n 's/^Model name: *//p' | head -n 1), $(nproc) CPUs
kernel: $(uname -r)
load before: $(cut -d' ' -f1-3 /proc/loadavg)
fastdds: $(dpkg-query -W -f='${Version}' libfastrtps-dev 2>/dev/null || echo unknown)
cyclonedds: $(dpkg-query -W -f='${Version}' cyclonedds-tools 2>/dev/null || echo none)
clk_tck: $(getconf CLK_TCK)
duration: $duration s per run; rates: $rates Hz; transports: $transports; hands: $hands; domain: $domain
EOF
echo "bench: domain $domain, $duration s per run, rates $rates Hz, transports $transports, hands $hands; output in $out"

# --- The floor: one hop of the pipeline's own DDS, the raw Fast DDS pair, and ddsperf ------
hop() {  # hop DIR EXE RATE OPTIONS...: one publisher/subscriber pair of EXE, DIR/latency.csv
  local dir="$1" exe="$2" rate="$3"
  shift 3
  mkdir -p "$dir"
  start "$dir" sub "$exe" --role sub --domain "$domain" "$@" --rate "$rate" \
    --duration $(( duration + 12 )) --out "$dir/latency.csv"
  sleep 0.2
  start "$dir" pub "$exe" --role pub --domain "$domain" "$@" --rate "$rate" \
    --duration "$duration" --wait-readers 1
  sleep 0.5  # discovery (the publisher waits for its reader, at most 10 s)
  cpu_window "$dir" "$duration"
  await "$dir" pub $(( duration + 12 ))
  sleep 0.3
  finish "$dir" sub
}
for t in $transports; do
  for r in $rates; do
    echo "bench: floor, $t, $r Hz"
    hop "$out/floor-$t-$r" "$floor" "$r" --qos "$(qos_of "$t")"
    # The floor's baseline: Fast DDS's default QoS on the same transport (data-sharing off,
    # as in the pipeline's *_only.xml), best-effort (the goal's) and reliable.
    echo "bench: raw Fast DDS pair, best-effort, $t, $r Hz"
    hop "$out/rawpair-best_effort-$t-$r" "$rawpair" "$r" --transport "$t"
    echo "bench: raw Fast DDS pair, reliable, $t, $r Hz"
    hop "$out/rawpair-reliable-$t-$r" "$rawpair" "$r" --transport "$t" --reliable
  done
done
if command -v ddsperf >/dev/null; then
  for r in $rates; do
    dir="$out/ddsperf-$r"
    mkdir -p "$dir"
    echo "bench: ddsperf ping/pong, $r Hz"
    start "$dir" pong ddsperf -i "$domain" -D $(( duration + 3 )) pong
    sleep 0.3
    start "$dir" ping ddsperf -i "$domain" -D "$duration" ping "${r}Hz" size 256
    await "$dir" ping $(( duration + 5 ))
    await "$dir" pong 5
  done
else
  echo "bench: ddsperf is missing (Debian cyclonedds-tools; deploy/setup.sh): no outside peer" >&2
fi

# --- The pipeline, per stage ---------------------------------------------------------------
hand_options() {  # hand_options HAND: the options of each component for one hand (as deploy/demo.sh)
  # sah: paper 1 (the CyberGlove operator, the mapper's default hybrid mapping); adapt: paper 2
  # (the gesture operator's 20 joint angles, the gesture mapping and models of adapt_manus.yaml,
  # the ADAPT hand's 12 motors).
  hand_opts=(--hand "$1"); mapper_opts=(); glove_opts=()
  if [ "$1" = adapt ]; then
    mapper_opts=(--mapping gesture --config "$TELEOP_ROOT/config/mapping/adapt_manus.yaml")
    glove_opts=(--operator gesture)
  fi
}
sched=()  # the pipeline's components run under it: empty, or chrt -f N (the real-time variant)
pipeline() {  # pipeline DIR QOS RATE SECONDS TAIL HAND: the hand and arm pipelines, recorded; TAIL s for the last commands
  local dir="$1" qos="$2" rate="$3" secs="$4" c=(--domain "$domain" --qos "$2")
  hand_options "$6"
  mkdir -p "$dir"
  echo "$6" >"$dir/hand"
  # The recorder syncs its files every second: on tmpfs, so the disk stays out of the figures.
  local session="$dir/session"
  [ ! -w /dev/shm ] || session="/dev/shm/teleop-bench-$$-$(basename "$dir")"
  start "$dir" hand-sim "${sched[@]}" "$bin/teleop-hand-sim" "${c[@]}" "${hand_opts[@]}"; sleep 0.1
  start "$dir" hand-server "${sched[@]}" "$bin/teleop-hand-server" "${c[@]}" "${hand_opts[@]}" --stats "$dir/hand_server_stats.json"; sleep 0.1
  start "$dir" arm-server "${sched[@]}" "$bin/teleop-arm-server" "${c[@]}"; sleep 0.1
  start "$dir" mapper "${sched[@]}" "$bin/teleop-mapper" "${c[@]}" "${mapper_opts[@]}"; sleep 0.1
  start "$dir" record "${sched[@]}" "$bin/teleop-record" "${c[@]}" --out "$session"
  sleep 1  # let discovery match the servers before the operator starts
  start "$dir" glove "${sched[@]}" "$bin/teleop-glove" "${c[@]}" "${glove_opts[@]}" --rate "$rate" --duration "$secs" --wait-readers 2
  start "$dir" tracker "${sched[@]}" "$bin/teleop-tracker" "${c[@]}" --rate "$rate" --duration "$secs" --wait-readers 2
  cpu_window "$dir" "$secs"
  await "$dir" glove $(( secs + 12 ))
  await "$dir" tracker 5
  sleep "$5"  # the last commands reach the hand and the arm
  local name
  for name in mapper arm-server hand-server hand-sim record; do finish "$dir" "$name"; done
  [ "$session" = "$dir/session" ] || mv "$session" "$dir/session"
}
for t in $transports; do
  for r in $rates; do
    for h in $hands; do
      echo "bench: pipeline, $h hand, $t, $r Hz"
      pipeline "$out/pipeline-$h-$t-$r" "$(qos_of "$t")" "$r" "$duration" 0.5 "$h"
    done
  done
done

# --- The delay line: 1000 ms on the commands, beside the wake-up precision -----------------
# The delay line is the hand server's, whichever the hand: run with the first of --hands.
echo "bench: delay line, 1000 ms, 100 Hz, $first_hand hand"
pipeline "$out/delay" "$qos_dir/delay_1s.xml" 100 "$duration" 1.5 "$first_hand"
mkdir -p "$out/timer"
start "$out/timer" timer "$floor" --role timer --rate 100 --duration "$duration" --out "$out/timer/wakeups.csv"
await "$out/timer" timer $(( duration + 5 ))

# --- Under load: one CPU-bound process per core beside the pipeline --------------------------
# What a lab machine compiling or simulating beside the rig does to it: the delay line (with
# the timer's wake-up error under the same load) and the pipeline at the last of --rates over
# the first of --transports, first hand, while nproc busy loops run at the pipeline's priority.
if [ "$loaded" = 1 ]; then
  loaded_t="${transports%% *}"; loaded_r="${rates##* }"
  # TELEOP_BENCH_HOG_NICE: the busy loops' niceness (default 0, the pipeline's), or "idle"
  # (SCHED_IDLE: only what no other process wants). The bench's own test sets idle: it checks
  # the report's flow, not the figures, and must not take the cores of the tests, or of the
  # idle-priority build, beside it.
  hog=(nice -n "${TELEOP_BENCH_HOG_NICE:-0}")
  [ "${TELEOP_BENCH_HOG_NICE:-0}" != idle ] || hog=(chrt --idle 0)
  for ((i = 0; i < $(nproc); i++)); do "${hog[@]}" bash -c 'while :; do :; done' & hogs+=($!); done
  echo "bench: under load ($(nproc) busy loops): delay line 100 Hz; pipeline $first_hand hand, $loaded_t, $loaded_r Hz"
  pipeline "$out/loaded-delay" "$qos_dir/delay_1s.xml" 100 "$duration" 1.5 "$first_hand"
  mkdir -p "$out/loaded-timer"
  start "$out/loaded-timer" timer "$floor" --role timer --rate 100 --duration "$duration" --out "$out/loaded-timer/wakeups.csv"
  await "$out/loaded-timer" timer $(( duration + 5 ))
  pipeline "$out/loaded-pipeline" "$(qos_of "$loaded_t")" "$loaded_r" "$duration" 0.5 "$first_hand"
  echo "$loaded_t $loaded_r" >"$out/loaded-pipeline/corner"
  if [ "$rt" = 1 ]; then
    echo "bench: under load, every component SCHED_FIFO $rt_priority: pipeline $first_hand hand, $loaded_t, $loaded_r Hz"
    sched=(chrt -f "$rt_priority")
    pipeline "$out/loaded-rt-pipeline" "$(qos_of "$loaded_t")" "$loaded_r" "$duration" 0.5 "$first_hand"
    sched=()
    echo "$loaded_t $loaded_r $rt_priority" >"$out/loaded-rt-pipeline/corner"
  fi
  stop_hogs
fi

# --- Real-time: every component of the pipeline SCHED_FIFO --------------------------------
# The components' Fast DDS threads inherit the policy. Beside the same corner on the normal
# scheduler, run above (and, under load, beside the loaded run).
if [ "$rt" = 1 ]; then
  rt_t="${transports%% *}"; rt_r="${rates##* }"
  echo "bench: every component SCHED_FIFO $rt_priority: pipeline $first_hand hand, $rt_t, $rt_r Hz"
  sched=(chrt -f "$rt_priority")
  pipeline "$out/rt-pipeline" "$(qos_of "$rt_t")" "$rt_r" "$duration" 0.5 "$first_hand"
  sched=()
  echo "$rt_t $rt_r $rt_priority" >"$out/rt-pipeline/corner"
fi

# --- Start-up: launch -> first hand state, tuned and stock discovery announcements ---------
# "stock": default.xml without its initialAnnouncements (Fast DDS's own: 5 at 100 ms). The
# announcements do not depend on the hand: the stock variant runs with the first hand only.
sed '/<initialAnnouncements>/,/<\/initialAnnouncements>/d' "$qos_dir/default.xml" >"$out/default_stock_announcements.xml"
startup_cases=()
for h in $hands; do
  startup_cases+=("$h:tuned")
  [ "$h" != "$first_hand" ] || startup_cases+=("$h:stock")
done
for ((i = 1; i <= startup_runs; i++)); do
  for case_ in "${startup_cases[@]}"; do
    h="${case_%%:*}" variant="${case_#*:}"
    hand_options "$h"
    dir="$out/startup-$h-$variant-$i"
    mkdir -p "$dir"
    qos="$qos_dir/default.xml"
    [ "$variant" = tuned ] || qos="$out/default_stock_announcements.xml"
    echo "bench: start-up, $h hand, $variant announcements, run $i"
    c=(--domain "$domain" --qos "$qos")
    date +%s%N >"$dir/launch_ns"
    start "$dir" hand-sim "$bin/teleop-hand-sim" "${c[@]}" "${hand_opts[@]}"
    start "$dir" hand-server "$bin/teleop-hand-server" "${c[@]}" "${hand_opts[@]}" --stats "$dir/hand_server_stats.json"
    start "$dir" mapper "$bin/teleop-mapper" "${c[@]}" "${mapper_opts[@]}"
    start "$dir" glove "$bin/teleop-glove" "${c[@]}" "${glove_opts[@]}" --rate 100 --duration 4 --wait-readers 1
    await "$dir" glove 16
    for name in mapper hand-server hand-sim; do finish "$dir" "$name"; done
  done
  dir="$out/startup-floor-$i"
  mkdir -p "$dir"
  echo "bench: start-up, floor, run $i"
  date +%s%N >"$dir/launch_ns"
  start "$dir" sub "$floor" --role sub --domain "$domain" --qos "$qos_dir/default.xml" --duration 5 --out "$dir/latency.csv"
  start "$dir" pub "$floor" --role pub --domain "$domain" --qos "$qos_dir/default.xml" --rate 100 --duration 3 --wait-readers 1
  await "$dir" pub 15
  finish "$dir" sub
done

# --- Training: paper 2's models from labelled data sets of the paper's size --------------------
# Three SIMULATED operators' data sets (teleop-dataset simulate: per gesture 15 classifier
# motions of 800 samples in all and 10 holds at each of 6 levels, 250 direct pairs), then
# teleop-train --data: on one (the paper's size; both models) and on all three (the gesture
# model only: the direct model's MLP epochs cost in proportion to the pairs). Baseline: the
# same teleop-train on the synthetic generator's samples of the same counts (--seed 42).
# --quick: at most 100 MLP epochs instead of 1000, in both.
timed() {  # timed DIR NAME ARGS...: runs ARGS in the foreground, DIR/NAME.log, DIR/wall_ns
  local dir="$1" name="$2" t0 t1
  shift 2
  mkdir -p "$dir"
  echo "$name: $*" >>"$dir/commands.txt"
  t0=$(date +%s%N)
  "$@" >"$dir/$name.log" 2>&1 ||
    { echo "bench: FAILED: $name (its log: $dir/$name.log)" >&2; tail -n 20 "$dir/$name.log" >&2; exit 1; }
  t1=$(date +%s%N)
  echo $(( t1 - t0 )) >"$dir/wall_ns"
}
if [[ " $hands " == *" adapt "* ]]; then
  echo "bench: training, 3 SIMULATED operators' data sets of the paper's size, at most $max_epochs MLP epochs"
  tdir="$out/training"
  mkdir -p "$tdir"
  data="$tdir/data"  # 4.5 MB each: on tmpfs, removed at the end (dataset.yaml kept)
  [ ! -w /dev/shm ] || data="/dev/shm/teleop-bench-$$-data"
  sets=()
  for s in 1 2 3; do
    timed "$tdir/simulate-$s" teleop-dataset "$bin/teleop-dataset" simulate --out "$data/sim$s" --operator-seed "$s"
    sets+=("$data/sim$s")
  done
  "$bin/teleop-dataset" inspect "${sets[@]}" >"$tdir/inspect.txt" 2>&1 ||
    { echo "bench: FAILED: teleop-dataset inspect (its output: $tdir/inspect.txt)" >&2; exit 1; }
  cfg=(--config "$TELEOP_ROOT/config/mapping/adapt_manus.yaml" --max-epochs "$max_epochs")
  timed "$tdir/data-1op" teleop-train "$bin/teleop-train" "${cfg[@]}" --data "${sets[0]}" --out-dir "$tdir/data-1op/models"
  timed "$tdir/synthetic-1op" teleop-train "$bin/teleop-train" "${cfg[@]}" --seed 42 --out-dir "$tdir/synthetic-1op/models"
  timed "$tdir/data-3op" teleop-train "$bin/teleop-train" "${cfg[@]}" --models gesture --data "${sets[@]}" \
    --out-dir "$tdir/data-3op/models"
  timed "$tdir/synthetic-3op" teleop-train "$bin/teleop-train" "${cfg[@]}" --models gesture --seed 42 \
    --classifier-repetitions 45 --classifier-samples 2400 --progress-repetitions 30 --out-dir "$tdir/synthetic-3op/models"
  for s in 1 2 3; do cp "$data/sim$s/dataset.yaml" "$tdir/simulate-$s/dataset.yaml"; done
  rm -rf "$data"
fi

# --- The camera wrist tracker (docs/camera-tracker.md): tracking error, per-frame cost ------
camera_bench="$build_dir/tests/bench/teleop-bench-camera"
if [ -x "$camera_bench" ]; then
  mkdir -p "$out/camera"
  echo "bench: camera tracker, teleop-bench-camera on a SIMULATED video"
  "$camera_bench" --out "$out/camera/camera.json" >"$out/camera/output.txt" 2>&1 ||
    { cat "$out/camera/output.txt" >&2; echo "bench: FAILED: teleop-bench-camera (log: $out/camera/output.txt)" >&2; exit 1; }
fi

# --- The Dynamixel bus budget (docs/dynamixel.md): wire time COMPUTED, host time MEASURED ----
dxl_bench="$build_dir/tests/bench/teleop-bench-dynamixel"
if [ -x "$dxl_bench" ]; then
  mkdir -p "$out/dynamixel"
  echo "bench: Dynamixel bus budget, teleop-bench-dynamixel on the SIMULATED chain (pty)"
  "$dxl_bench" --cycles "$((duration * 250))" --out "$out/dynamixel/dynamixel.json" >"$out/dynamixel/output.txt" 2>&1 ||
    { cat "$out/dynamixel/output.txt" >&2; echo "bench: FAILED: teleop-bench-dynamixel (log: $out/dynamixel/output.txt)" >&2; exit 1; }
fi

# --- The hand backends (docs/bench.md, "Hand backends"): each against its SIMULATED hardware --
# teleop-hand-server on the CAN hand over UDP, the Dynamixel chain on a pty and the ros2_control
# stand-in, at 100 Hz and the backend's highest rate: operator sample -> the hardware, command
# -> teleop/hand/state, p50 and p99 (printed here, in hand_backends/output.txt and .json).
hb_bench="$build_dir/tests/bench/teleop-bench-hand-backends"
if [ -x "$hb_bench" ]; then
  mkdir -p "$out/hand_backends"
  echo "bench: hand backends, teleop-bench-hand-backends against the SIMULATED CAN hand, Dynamixel chain and ros2_control node"
  hb_duration="$duration"; [ "$duration" -ge 3 ] || hb_duration=1  # --quick: 1 s a backend and rate
  "$hb_bench" --duration "$hb_duration" --domain "$domain" --bin-dir "$bin" \
    --out "$out/hand_backends/hand_backends.json" >"$out/hand_backends/output.txt" 2>"$out/hand_backends/log.txt" ||
    { tail -n 30 "$out/hand_backends/log.txt" >&2; echo "bench: FAILED: teleop-bench-hand-backends (log: $out/hand_backends/log.txt)" >&2; exit 1; }
  cat "$out/hand_backends/output.txt"
fi

# --- Kernels: every Google Benchmark of tests/bench ------------------------------------------
mkdir -p "$out/kernels"
for exe in "$build_dir"/tests/bench/teleop-bench-*; do
  [ -x "$exe" ] && [ "$exe" != "$floor" ] && [ "$exe" != "$rawpair" ] && [ "$exe" != "$camera_bench" ] &&
    [ "$exe" != "$dxl_bench" ] || continue
  name="$(basename "$exe")"
  "$exe" --help 2>&1 | grep -q -- '--benchmark_format' || { echo "bench: $name is not a Google Benchmark; skipped"; continue; }
  echo "bench: kernels, $name"
  # JSON to a file: some print their own lines (and reporters) on stdout.
  "$exe" --benchmark_out="$out/kernels/$name.json" --benchmark_out_format=json \
    --benchmark_min_time="$kernel_time" >"$out/kernels/$name.log" 2>&1 ||
    { echo "bench: FAILED: $name (log: $out/kernels/$name.log)" >&2; exit 1; }
done

# --- DDS Security: secured beside plain, its own benchmark ----------------------------------
failed=0
if [ "$security" = 1 ] && [ -f "$TELEOP_ROOT/tests/bench/security_latency.sh" ]; then
  mkdir -p "$out/security"
  echo "bench: DDS Security, the demo pipeline plain and secured"
  bash "$TELEOP_ROOT/tests/bench/security_latency.sh" --build-dir "$build_dir" --duration "$duration" \
    --rounds 1 --domain "$domain" >"$out/security/output.txt" 2>&1 ||
    { echo "bench: FAILED: the security benchmark (its output: $out/security/output.txt)" >&2; failed=1; }
fi
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)" >>"$out/machine.txt"
trap - EXIT

python3 "$TELEOP_ROOT/tests/bench/bench_report.py" "$out" || failed=1
# The Dynamixel bus budget after the report's table, and into table.txt with it.
if [ -f "$out/dynamixel/output.txt" ]; then
  echo
  cat "$out/dynamixel/output.txt"
  { echo; cat "$out/dynamixel/output.txt"; } >>"$out/table.txt"
fi
# --- The headset's latency (docs/xr.md, "Latency"): XR frame -> teleop/glove -> hand state --
# teleop-xr fed by a SIMULATED page (a Python WebSocket client sending the page's binary frames,
# a moving right hand at 90 Hz, its XR frame times on a clock of its own) into paper 1's
# pipeline (teleop-xr --glove cyberglove_raw22, teleop-mapper's default, teleop-hand-server,
# teleop-hand-sim); teleop-monitor prints the latency from the frames' times, mapped to the
# wall clock by teleop-xr, to the teleop/glove stamp and to the hand state received (p50 / p99).
# Printed, never asserted; no browser: the browser's own delay to send is not in it.
xr_bench() {
  local dir="$out/xr" secs=$(( duration + 2 )) port="" t
  mkdir -p "$dir"
  if [ ! -x "$bin/teleop-xr" ] && [ "$build" = 1 ]; then
    cmake --build "$build_dir" --target teleop-xr >>"$TELEOP_ROOT/.bench-build.log" 2>&1 || true
  fi
  if [ ! -x "$bin/teleop-xr" ]; then
    echo "headset latency: skipped: $bin/teleop-xr is not built (cmake --build build --target teleop-xr)" >"$dir/summary.txt"
    { echo; cat "$dir/summary.txt"; } | tee -a "$out/table.txt"
    return 0
  fi
  cat >"$dir/sim_page.py" <<'PAGE'
import base64, math, os, socket, struct, sys, time
port, seconds, rate = int(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3])
s = socket.create_connection(("127.0.0.1", port), timeout=5)
key = base64.b64encode(os.urandom(16)).decode()
s.sendall((f"GET /stream HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
           f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n").encode())
reply = b""
while b"\r\n\r\n" not in reply:
    chunk = s.recv(4096)
    if not chunk:
        sys.exit("the stream closed during the handshake")
    reply += chunk
if b" 101 " not in reply.split(b"\r\n", 1)[0]:
    sys.exit("refused: " + reply.split(b"\r\n", 1)[0].decode(errors="replace"))
pending = reply.split(b"\r\n\r\n", 1)[1]
s.setblocking(False)

def send(opcode, payload):
    mask = os.urandom(4)
    n = len(payload)
    head = bytes([0x80 | opcode])
    head += bytes([0x80 | n]) if n < 126 else bytes([0x80 | 126]) + struct.pack(">H", n)
    body = bytes(b ^ mask[i % 4] for i, b in enumerate(payload))
    s.setblocking(True)
    s.sendall(head + mask + body)
    s.setblocking(False)

def answer_pings():
    global pending
    try:
        while True:
            chunk = s.recv(4096)
            if not chunk:
                sys.exit("teleop-xr closed the stream")
            pending += chunk
    except BlockingIOError:
        pass
    while len(pending) >= 2:
        op, n, at = pending[0] & 0x0F, pending[1] & 0x7F, 2
        if n == 126:
            if len(pending) < 4:
                return
            n, at = struct.unpack(">H", pending[2:4])[0], 4
        if len(pending) < at + n:
            return
        payload, pending = pending[at:at + n], pending[at + n:]
        if op == 0x9:
            send(0xA, payload)

def hand(t):
    # A right hand, palm down, fingers forward (-z), in local-floor (m); the fingers flex a
    # little and slowly (0.3 Hz), so that the samples change.
    w = (0.15, 1.1, -0.3)
    flex = 0.25 + 0.2 * math.sin(2 * math.pi * 0.3 * t)
    joints = [w]
    # thumb: metacarpal, proximal, distal, tip
    for k, (dx, dz) in enumerate([(-0.025, -0.025), (-0.045, -0.055), (-0.06, -0.08), (-0.07, -0.1)]):
        joints.append((w[0] + dx, w[1] - 0.01 * k, w[2] + dz))
    for f, x in enumerate([-0.025, -0.005, 0.015, 0.033]):
        base = (w[0] + x * 0.6, w[1], w[2] - 0.02)  # metacarpal
        knuckle = (w[0] + x, w[1], w[2] - 0.09)     # proximal
        joints += [base, knuckle]
        p, a = knuckle, 0.0
        for length in (0.045 - 0.005 * (f == 3), 0.028, 0.022):  # to intermediate, distal, tip
            a += flex
            p = (p[0], p[1] - length * math.sin(a), p[2] - length * math.cos(a))
            joints.append(p)
    return joints

t0 = time.monotonic()
page_clock = 123456.0  # the page's performance.now() has an origin of its own
counter = 0
period = 1.0 / rate
next_at = t0
while time.monotonic() - t0 < seconds:
    now = time.monotonic()
    xr_ms = page_clock + (now - t0) * 1000.0
    frame = bytearray(b"TXR1" + bytes([1, 2, 0, 25]) + struct.pack("<IId", counter, 0, xr_ms))
    for p in hand(now - t0):
        frame += struct.pack("<8d", p[0], p[1], p[2], 0.0, 0.0, 0.0, 1.0, 0.008)
    send(0x2, bytes(frame))
    counter += 1
    answer_pings()
    next_at += period
    time.sleep(max(0.0, next_at - time.monotonic()))
send(0x8, struct.pack(">H", 1000))
print(f"SIMULATED page: {counter} frames at {rate:g} Hz for {seconds:g} s")
PAGE
  # After the report: stdout from here is table.txt's end, so progress goes to stderr.
  echo "bench: headset latency, teleop-xr fed by a SIMULATED page at 90 Hz for $secs s" >&2
  local c=(--domain "$domain")
  start "$dir" xr_hand_sim "$bin/teleop-hand-sim" "${c[@]}"
  start "$dir" xr_hand_server "$bin/teleop-hand-server" "${c[@]}"
  start "$dir" xr_mapper "$bin/teleop-mapper" "${c[@]}"
  start "$dir" xr "$bin/teleop-xr" "${c[@]}" --port 0 --glove cyberglove_raw22
  for ((t = 0; t < 100; t++)); do
    # (The log may not exist yet: its process is just starting.)
    port=$(sed -n 's|.*headset page on http://127.0.0.1:\([0-9]*\)/.*|\1|p' "$dir/xr.log" 2>/dev/null | head -n 1 || true)
    [ -n "$port" ] && break
    sleep 0.1
  done
  if [ -z "$port" ]; then
    echo "bench: FAILED: teleop-xr printed no address (its log: $dir/xr.log)" >&2
    failed=1
  else
    start "$dir" xr_monitor "$bin/teleop-monitor" "${c[@]}" --duration $(( secs + 3 )) --report "$dir/report.json"
    sleep 2  # discovery: the page's first frames then reach the mapper and the monitor
    python3 "$dir/sim_page.py" "$port" "$secs" 90 >"$dir/page.log" 2>&1 ||
      { echo "bench: FAILED: the SIMULATED page (its log: $dir/page.log)" >&2; failed=1; }
    for ((t = 0; t < 100; t++)); do kill -0 "${pids[xr_monitor]}" 2>/dev/null || break; sleep 0.1; done
  fi
  # Each stopped as finish() does, without its exit: a failure here fails the bench at its end.
  for name in xr_monitor xr xr_mapper xr_hand_server xr_hand_sim; do
    local pid="${pids[$name]:-}" rc
    [ -n "$pid" ] || continue
    kill -TERM "$pid" 2>/dev/null || true
    for ((t = 0; t < 50; t++)); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
    if wait "$pid"; then rc=0; else rc=$?; fi
    unset "pids[$name]"
    [ "$rc" -eq 0 ] || { echo "bench: FAILED: $name exited with code $rc (its log: $dir/$name.log)" >&2; failed=1; }
  done
  {
    echo "headset latency (SIMULATED page at 90 Hz, docs/xr.md):"
    grep -h "latency from the headset's XR frames" "$dir/xr_monitor.log" 2>/dev/null ||
      echo "  no headset line in the monitor's summary (its log: $dir/xr_monitor.log)"
    sed -n 's/^.*\(latency XR frame -> .*\)$/teleop-xr: \1/p' "$dir/xr.log"
  } >"$dir/summary.txt"
  { echo; cat "$dir/summary.txt"; } | tee -a "$out/table.txt"
}
trap 'stop_all' EXIT
xr_bench
trap - EXIT
exit "$failed"

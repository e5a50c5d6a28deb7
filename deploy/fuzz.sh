#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz/ in build-fuzz/ (clang++-14, AddressSanitizer +
# UndefinedBehaviorSanitizer, only the libraries they need) and runs each for a bounded time,
# starting from its seed corpus tests/fuzz/corpus/<target>/.
#   deploy/fuzz.sh [--seconds N] [--seed N] [--build-dir DIR] [--build-only] [TARGET...]
#     --seconds N    run each target N seconds (default 25)
#     --seed N       libFuzzer's -seed (default 0: a random one); deploy/test.sh fixes it so that
#                    a CI run is repeatable
#     --build-dir DIR  a tree configured with -DTELEOP_FUZZ=ON already (deploy/test.sh passes
#                    build-asan/, whose sanitized tests and fuzz targets share one build)
#     --build-only   build, do not run
#     TARGET...      only these targets (default: every *_fuzz target)
# Fails (exit 1) naming each target that found an input breaking it and the path of that
# input under build-fuzz/fuzz/artifacts/, with the command that replays it; the log of each
# run is in build-fuzz/fuzz/logs/. New inputs a run finds are kept in build-fuzz/fuzz/corpus/
# (never in the source tree). A crash input, once fixed, goes into tests/fuzz/corpus/<target>/
# as a regression seed.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

seconds=25
seed=0
build_only=0
build="$TELEOP_ROOT/build-fuzz"
own_build=1
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --build-dir) build="$(realpath -m "${2:?--build-dir needs a folder}")"; own_build=0; shift 2 ;;
    --build-only) build_only=1; shift ;;
    -h|--help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
case "$seconds" in ''|*[!0-9]*) echo "fuzz.sh: --seconds needs a whole number, got '$seconds'" >&2; exit 2 ;; esac
case "$seed" in ''|*[!0-9]*) echo "fuzz.sh: --seed needs a whole number, got '$seed'" >&2; exit 2 ;; esac

"$TELEOP_ROOT/deploy/setup.sh"
command -v clang++-14 >/dev/null || { echo "fuzz.sh: clang++-14 not found (deploy/setup.sh installs clang-14)" >&2; exit 1; }

launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
start=$(date +%s)
if [ "$own_build" = 0 ]; then
  grep -q '^TELEOP_FUZZ:BOOL=ON' "$build/CMakeCache.txt" 2>/dev/null ||
    { echo "fuzz.sh: --build-dir $build: not a tree configured with -DTELEOP_FUZZ=ON" >&2; exit 2; }
elif [ ! -f "$build/build.ninja" ]; then
  # -O1 -g1 (line tables): the usual sanitizer build. No tests, no components: only the fuzz targets' libraries.
  cmake -S "$TELEOP_ROOT" -B "$build" -G Ninja -DTELEOP_FUZZ=ON -DTELEOP_BUILD_TESTS=OFF \
    -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" "${launcher[@]}"
fi
echo "=== build: $build (target fuzz) ==="
cmake --build "$build" --target fuzz
echo "fuzz.sh: build took $(( $(date +%s) - start )) s"
[ "$build_only" = 1 ] && exit 0

if [ ${#targets[@]} -eq 0 ]; then
  for f in "$build"/fuzz/*_fuzz; do targets+=("$(basename "$f")"); done
fi
mkdir -p "$build/fuzz/logs"
# Sanitizer reports name the source line; a report ends the run (libFuzzer keeps the input).
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:symbolize=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

# run_one TARGET: runs it for $seconds; exit status 0 when it found nothing.
run_one() {
  local t="$1"
  local exe="$build/fuzz/$t" seeds="$TELEOP_ROOT/tests/fuzz/corpus/$t"
  local work="$build/fuzz/corpus/$t" artifacts="$build/fuzz/artifacts/$t"
  [ -x "$exe" ] || { echo "fuzz.sh: no target $t in $build/fuzz" >&2; return 1; }
  mkdir -p "$work" "$artifacts" "$seeds"
  # -rss_limit_mb/-malloc_limit_mb: a 2 GB allocation is a finding (a file that makes a reader
  # allocate that much is a denial of service); -timeout: one input taking 10 s is a hang.
  (cd "$work" && "$exe" -seed="$seed" -max_total_time="$seconds" -rss_limit_mb=2048 -malloc_limit_mb=2048 \
     -timeout=10 -print_final_stats=1 -artifact_prefix="$artifacts/" "$work" "$seeds") \
    >"$build/fuzz/logs/$t.log" 2>&1
}

failed=()
pids=()
names=()
jobs=$(nproc)
run_start=$(date +%s)
for t in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do sleep 0.5; done
  echo "=== $t: ${seconds} s ==="
  run_one "$t" &
  pids+=($!)
  names+=("$t")
done
for i in "${!pids[@]}"; do
  t="${names[$i]}"
  if wait "${pids[$i]}"; then
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$build/fuzz/logs/$t.log" | grep -o '[0-9]*$' || true)
    echo "fuzz.sh: $t: nothing found (${execs:-?} inputs)"
  else
    failed+=("$t")
    input=$(ls -t "$build/fuzz/artifacts/$t"/* 2>/dev/null | head -1 || true)
    echo "fuzz.sh: FAILED: $t: ${input:-no input saved}" >&2
    grep -m1 -E 'ERROR: |fuzz invariant broken|fuzz: unexpected|runtime error' "$build/fuzz/logs/$t.log" >&2 || tail -20 "$build/fuzz/logs/$t.log" >&2
    [ -n "$input" ] && echo "  replay: $build/fuzz/$t $input   (log: $build/fuzz/logs/$t.log)" >&2
  fi
done
echo "fuzz.sh: ${#targets[@]} targets, ${seconds} s each, $(nproc) at a time: $(( $(date +%s) - run_start )) s"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: FAILED: ${failed[*]}" >&2
  exit 1
fi

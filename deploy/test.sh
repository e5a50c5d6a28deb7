#!/usr/bin/env bash
# Installs what is missing, builds, and runs the tests: every test but the unit tests in a
# normal build with warnings as errors (g++), then the sanitizer pass: the unit tests under
# AddressSanitizer + UndefinedBehaviorSanitizer (clang++-14, warnings as errors too), in a
# tree built beside the normal tests at idle priority, whose libFuzzer targets then run 5 s
# each from their seed corpus with a fixed seed (deploy/fuzz.sh). This is what CI runs
# (.ci/run); README, "CI time", says how long it takes from a clean clone on 2 cores.
#   deploy/test.sh [--no-sanitize | --full] [ctest args...]
#     --no-sanitize   the normal build and its tests only, the unit tests among them
#     --full          the sanitizer pass over every test (integration, VM and two-host tests
#                     too: every component built instrumented), then deploy/tsan.sh's
#                     ThreadSanitizer pass over the threaded unit and integration tests;
#                     about an hour on 2 cores
# Prints how long each phase took, and the total, at the end.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

sanitize=1
full=0
case "${1:-}" in
  --no-sanitize) sanitize=0; shift ;;
  --full) full=1; shift ;;
  -h|--help) sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
esac

t0=$(date +%s)
phases=()
phase_start=$t0
phase_done() {  # NAME: records how long the phase that just ended took
  local now
  now=$(date +%s)
  phases+=("$(printf '%-28s %4d s' "$1" $((now - phase_start)))")
  phase_start=$now
}
print_phases() {
  echo "=== time per phase ==="
  printf '  %s\n' "${phases[@]}"
  printf '  %-28s %4d s\n' total $(($(date +%s) - t0))
}
trap print_phases EXIT

"$TELEOP_ROOT/deploy/setup.sh"
jobs=$(nproc)
# A compiler cache, when one is installed, kept inside the build folder (so a second run of
# this script rebuilds in seconds, and nothing outside the clone changes what a run costs).
# (deploy/setup.sh does not install one: CI builds from a clean clone, where it saves nothing.)
export CCACHE_DIR="${CCACHE_DIR:-$TELEOP_ROOT/build/.ccache}"
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
phase_done setup

# The unit tests are built and run once: in the sanitizer tree, under AddressSanitizer +
# UndefinedBehaviorSanitizer, which checks more than a plain run (a fifth of the normal
# tree's compile time was theirs). With --no-sanitize the normal tree builds and runs them.
unit_tests=ON
if [ "$sanitize" = 1 ]; then unit_tests=OFF; fi
echo "=== build: $TELEOP_ROOT/build (warnings are errors; unit tests: $unit_tests) ==="
# -g0: the tests need no debug info, and it is a third of the compile time (-O2 stays: the
# tests' processes run as a user's do).
teleop_build "$TELEOP_ROOT/build" -DTELEOP_WERROR=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -DNDEBUG" -DTELEOP_BUILD_TESTS=ON -DTELEOP_UNIT_TESTS="$unit_tests" "${launcher[@]}"
phase_done build

asan_targets=()
if [ "$sanitize" = 1 ]; then
  # -O1 with assertions on (no NDEBUG): the usual sanitizer build; at -O0 the Eigen-heavy
  # kinematics and MLP-training tests ran tens of times slower for no extra checking.
  # -g1 (line tables): the sanitizers' reports name file and line; full -g nearly doubled
  # the compile time of this build. clang++-14: the hand server's main.cpp took 47 s of CPU
  # with g++'s UBSan, 23 s with clang's (the same checks); and libFuzzer needs clang.
  cmake -S "$TELEOP_ROOT" -B "$TELEOP_ROOT/build-asan" -G Ninja \
    -DTELEOP_WERROR=ON -DTELEOP_SANITIZE=ON -DTELEOP_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++-14 \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" "${launcher[@]}" \
    >"$TELEOP_ROOT/build-asan.configure.log" ||
    { cat "$TELEOP_ROOT/build-asan.configure.log" >&2; exit 1; }
  if [ "$full" = 1 ]; then
    sanitized_tests=("$@")  # everything
  else
    # The unit tests and the fuzz targets (and the libraries under them): the components and
    # the process-level tests are the normal build's, or --full's.
    asan_targets=(--target unit_tests fuzz)
    sanitized_tests=(-L unit "$@")
  fi
fi

asan_pid=""
asan_log="$TELEOP_ROOT/build-asan.build.log"
if [ "$sanitize" = 1 ]; then
  # The sanitizer build runs beside the tests at SCHED_IDLE: it gets a core only while no test
  # process wants one (a waking test preempts it at once, where a nice 19 build only yields
  # most of its share; beside one at nice 19 the suite's timing checks failed now and then).
  # The tests sleep most of their time (waiting for discovery, deadlines, the processes they
  # drive: about a fifth of their wall time on CPU in a measured run, the bench test aside,
  # which keeps a core busy), so the build takes the idle cycles.
  idle=(chrt --idle 0)
  "${idle[@]}" true 2>/dev/null || idle=(nice -n 19)
  echo "=== build beside the tests (${idle[*]}): $TELEOP_ROOT/build-asan (clang++-14: AddressSanitizer + UndefinedBehaviorSanitizer; ${asan_targets[*]:-everything}); log: $asan_log ==="
  setsid -w "${idle[@]}" cmake --build "$TELEOP_ROOT/build-asan" "${asan_targets[@]}" >"$asan_log" 2>&1 &
  asan_pid=$!
  # A failing test ends this script: the build beside it ends with it.
  trap 'kill -- -"$asan_pid" 2>/dev/null || true; print_phases' EXIT
fi

echo "=== tests ==="
# One test a core. Two a core (ctest -j4 here) took the suite from 332 s to 181 s on a quiet
# machine, but in CI the timing checks of tests that share a core with a busy neighbour (the
# vcan VM, the bench's loaded variant, the secured demo's handshakes) failed: a robot's
# timing tests must pass on a machine as busy as CI's, so CI pays the minutes.
# TELEOP_TEST_JOBS sets another count (a quiet machine: 2 * nproc).
test_jobs="${TELEOP_TEST_JOBS:-$jobs}"
(cd "$TELEOP_ROOT/build" && ctest --output-on-failure -j "$test_jobs" "$@")
phase_done tests

if [ "$sanitize" = 1 ]; then
  echo "=== build: $TELEOP_ROOT/build-asan: waiting for what is left of it ==="
  if ! wait "$asan_pid"; then
    tail -n 40 "$asan_log" >&2
    echo "test.sh: FAILED: the sanitizer build (log: $asan_log)" >&2
    exit 1
  fi
  trap print_phases EXIT
  tail -n 1 "$asan_log"
  phase_done "build (sanitizers), rest"
  echo "=== tests under sanitizers ==="
  # new_delete_type_mismatch=0: Debian's libfastrtps 2.9.1 itself deletes an RTPSWriter
  # through a base of another size (RTPSWriter::~RTPSWriter, on every delete_datawriter);
  # that is Fast DDS's, not ours, and ASan has no per-library suppression for this check.
  # tests/lsan.supp: leaks inside OpenSSL, which only Fast DDS's security plugins call.
  (cd "$TELEOP_ROOT/build-asan" &&
    ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:new_delete_type_mismatch=0" \
    LSAN_OPTIONS="suppressions=$TELEOP_ROOT/tests/lsan.supp:print_suppressions=0" \
    UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
      ctest --output-on-failure -j "$jobs" "${sanitized_tests[@]}")
  phase_done "tests (sanitizers)"
  # 5 s a target: every seed (the regression inputs included) and a short search from them;
  # longer searches are deploy/fuzz.sh's (README, "Fuzzing").
  echo "=== fuzzing: deploy/fuzz.sh --build-dir build-asan --seconds 5 --seed 1 ==="
  "$TELEOP_ROOT/deploy/fuzz.sh" --build-dir "$TELEOP_ROOT/build-asan" --seconds 5 --seed 1
  phase_done "fuzzing (5 s a target)"
  if [ "$full" = 1 ]; then
    echo "=== ThreadSanitizer: deploy/tsan.sh ==="
    "$TELEOP_ROOT/deploy/tsan.sh"
    phase_done "ThreadSanitizer"
  fi
fi

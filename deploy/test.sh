#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test: once in a normal build with
# warnings as errors (g++), then again with AddressSanitizer and UndefinedBehaviorSanitizer
# (clang++-14, whose sanitizer build costs half of g++'s), in which tree the libFuzzer targets
# then run 10 s each from their seed corpus with a fixed seed (deploy/fuzz.sh). Then
# ThreadSanitizer over the threaded unit tests (deploy/tsan.sh --unit-only; deploy/tsan.sh
# alone also runs the servers' integration tests under TSan, a build as long as the whole
# project's).
#   deploy/test.sh [--no-sanitize] [ctest args...]
#     --no-sanitize   the normal build and its tests only
# Prints how long each phase took, and the total, at the end.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

sanitize=1
if [ "${1:-}" = "--no-sanitize" ]; then sanitize=0; shift; fi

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
export CCACHE_DIR="${CCACHE_DIR:-$TELEOP_ROOT/build/.ccache}"
phase_done setup

echo "=== build: $TELEOP_ROOT/build (warnings are errors) ==="
# -g0: the tests need no debug info, and it is a third of the compile time (-O2 stays: the
# tests' processes run as a user's do).
teleop_build "$TELEOP_ROOT/build" -DTELEOP_WERROR=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -DNDEBUG"
phase_done build
echo "=== tests ==="
(cd "$TELEOP_ROOT/build" && ctest --output-on-failure -j "$jobs" "$@")
phase_done tests

if [ "$sanitize" = 1 ]; then
  echo "=== build: $TELEOP_ROOT/build-asan (clang++-14: AddressSanitizer + UndefinedBehaviorSanitizer, fuzz targets) ==="
  # -O1 with assertions on (no NDEBUG): the usual sanitizer build; at -O0 the Eigen-heavy
  # kinematics and MLP-training tests ran tens of times slower for no extra checking.
  # -g1 (line tables): the sanitizers' reports name file and line; full -g nearly doubled
  # the compile time of this build. clang++-14: the hand server's main.cpp took 47 s of CPU
  # with g++'s UBSan, 23 s with clang's (the same checks); and libFuzzer needs clang.
  teleop_build "$TELEOP_ROOT/build-asan" -DTELEOP_WERROR=ON -DTELEOP_SANITIZE=ON -DTELEOP_FUZZ=ON \
    -DCMAKE_CXX_COMPILER=clang++-14 \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1"
  phase_done "build (sanitizers)"
  echo "=== tests under sanitizers ==="
  # new_delete_type_mismatch=0: Debian's libfastrtps 2.9.1 itself deletes an RTPSWriter
  # through a base of another size (RTPSWriter::~RTPSWriter, on every delete_datawriter);
  # that is Fast DDS's, not ours, and ASan has no per-library suppression for this check.
  # tests/lsan.supp: leaks inside OpenSSL, which only Fast DDS's security plugins call.
  (cd "$TELEOP_ROOT/build-asan" &&
    ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:new_delete_type_mismatch=0" \
    LSAN_OPTIONS="suppressions=$TELEOP_ROOT/tests/lsan.supp:print_suppressions=0" \
    UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
      ctest --output-on-failure -j "$jobs" "$@")
  phase_done "tests (sanitizers)"
  echo "=== fuzzing: deploy/fuzz.sh --build-dir build-asan --seconds 10 --seed 1 ==="
  "$TELEOP_ROOT/deploy/fuzz.sh" --build-dir "$TELEOP_ROOT/build-asan" --seconds 10 --seed 1
  phase_done "fuzzing (10 s a target)"
  echo "=== ThreadSanitizer: deploy/tsan.sh --unit-only ==="
  "$TELEOP_ROOT/deploy/tsan.sh" --unit-only
  phase_done "ThreadSanitizer (unit)"
fi

#!/usr/bin/env bash
# ThreadSanitizer pass over the tests that run threads: the delay line and the DDS listeners
# (unit_dds_delay), the session writer (unit_session_session), the logger, the shutdown flag,
# the UDP CAN bus, the web view's server (its ticker and HTTP threads), and the servers' integration tests (pipeline, hand faults, arm, delay,
# ownership, hand restart) and the terminal tools' (waypoints, the lab workflow with
# teleop-collect), whose child processes (every component) are instrumented too.
#   deploy/tsan.sh [--build-only] [--unit-only] [ctest args...]
#     --unit-only   only the unit tests (deploy/test.sh's quick pass; the integration tests
#                   pull in every component, a build as long as the whole project's)
# Builds build-tsan/ (-fsanitize=thread, g++), only these tests and the executables they start,
# and runs them with halt_on_error=1 and tests/tsan.supp. Every process writes its reports to
# build-tsan/tsan/report.<pid>; the script fails (exit 1) when a test fails or any report was
# written, and prints the reports.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

build_only=0
unit_only=0
while [ $# -gt 0 ]; do
  case "$1" in
    --build-only) build_only=1; shift ;;
    --unit-only) unit_only=1; shift ;;
    -h|--help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) break ;;
  esac
done

"$TELEOP_ROOT/deploy/setup.sh"
build="$TELEOP_ROOT/build-tsan"
unit_tests=(unit_dds_delay unit_session_session unit_core_log unit_core_shutdown
            unit_can_udp_loopback_bus unit_webview_web_server)
integration_tests=(integration_pipeline integration_hand_faults integration_arm integration_delay
                   integration_ownership integration_hand_restart integration_waypoints
                   integration_lab_workflow)
[ "$unit_only" = 0 ] || integration_tests=()
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi

start=$(date +%s)
if [ ! -f "$build/build.ninja" ]; then
  # -O1 -g1: TSan's usual build (line tables name file and line) (at -O0 the integration tests' 1 kHz loops fall far behind).
  cmake -S "$TELEOP_ROOT" -B "$build" -G Ninja -DTELEOP_TSAN=ON \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" "${launcher[@]}"
fi
echo "=== build: $build (ThreadSanitizer; ${unit_tests[*]} ${integration_tests[*]}) ==="
# The integration tests depend on every component they may start (tests/integration).
cmake --build "$build" --target "${unit_tests[@]}" "${integration_tests[@]}"
echo "tsan.sh: build took $(( $(date +%s) - start )) s"
[ "$build_only" = 1 ] && exit 0

reports="$build/tsan"
rm -rf "$reports"
mkdir -p "$reports"
# halt_on_error=1: the first race ends the process (its exit code then fails the test).
# second_deadlock_stack=1: both stacks of a lock-order inversion. tests/tsan.supp: frames inside
# Fast DDS / foonathan / libstdc++ internals only, each with its reason.
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:history_size=4:suppressions=$TELEOP_ROOT/tests/tsan.supp:log_path=$reports/report"
all_tests=("${unit_tests[@]}" "${integration_tests[@]}")
pattern="^($(IFS='|'; echo "${all_tests[*]}"))\\."
run_start=$(date +%s)
status=0
# -E SharedMemory: the pipeline test's shared-memory variants. Fast DDS's shared-memory
# transport synchronises processes through mmap'ed segments and interprocess mutexes that
# TSan cannot see (it reported a race between the segment's mmap and its mutex's timed lock,
# every frame Fast DDS's); the default transport, UDPv4, is what these tests run otherwise.
(cd "$build" && ctest --output-on-failure -j "$(nproc)" -R "$pattern" -E SharedMemory "$@") || status=$?
echo "tsan.sh: tests took $(( $(date +%s) - run_start )) s"

shopt -s nullglob
found=("$reports"/report.*)
if [ ${#found[@]} -gt 0 ]; then
  echo "tsan.sh: FAILED: ${#found[@]} process(es) reported (ThreadSanitizer):" >&2
  for f in "${found[@]}"; do echo "--- $f" >&2; cat "$f" >&2; done
  exit 1
fi
if [ "$status" -ne 0 ]; then
  echo "tsan.sh: FAILED: a test failed without a ThreadSanitizer report (see above)" >&2
  exit 1
fi
echo "tsan.sh: no data race, no lock-order inversion reported"

#!/usr/bin/env bash
# The main job: the whole pipeline on this machine, bounded in time, then a summary.
#   deploy/demo.sh [--duration S] [--qos FILE] [--mapping joint|fuzzy|hybrid|gesture|direct]
#                  [--hand sah|adapt|FILE] [--arm fr3|tx90] [--domain N]
#                  [--calibration FILE|USER] [--record DIR] [--build-dir DIR] [--report FILE]
#                  [--no-setup] [--no-build] [--secure [--security-dir DIR]]
#                  [--glove-args "ARGS"] [--tracker-args "ARGS"] [--http PORT]
#                  [--hand-hardware can|dynamixel|ros2_control] [--hand-device PATH]
#                  [--arm-hardware simulated|ros2_control] [--xr]
# Installs what is missing (Debian packages), builds, starts the simulated hand and arm,
# the servers, the mapper and the synthetic operator (glove + tracker), stops them all
# cleanly, fails loudly if any died, and prints what flowed and how late. The hand (server
# and SIMULATED hand, docs/hands.md) follows the mapping: paper 1's drive an SAH, paper 2's
# (gesture, direct) an ADAPT; --hand says otherwise.
# --glove-args / --tracker-args: more options for teleop-glove / teleop-tracker, e.g. a real
# device instead of the synthetic operator: --glove-args "--device /dev/ttyUSB0" (a CyberGlove,
# docs/cyberglove.md), --glove-args "--port 9870" (glove datagrams, docs/glove-udp.md),
# --tracker-args "--deadman evdev:/dev/input/by-id/...:KEY_B" (a foot pedal, docs/deadman.md),
# --tracker-args "--config config/components/camera_tracker.yaml --video FILE" (docs/camera-tracker.md).
# --http PORT: the monitor serves a live, read-only web view of the run on
# http://127.0.0.1:PORT/ while the demo runs, the arm drawn as --arm's model (docs/webview.md).
# Plots beside the report (gnuplot; skipped, saying why, without it): latency_histogram.png
# (the report's latency histograms) and joint_traces.png (the monitor's --trace: the hand's
# joints commanded vs measured), with their data (latency_histogram.dat, trace.csv).
# --secure: DDS Security on every participant (certificates made in BUILD_DIR/security, or
# --security-dir, if absent; docs/security.md); the summary says whether the run was secured.
# --xr: the operator is an EMULATED Quest 3 instead of the glove and the tracker: teleop-xr,
# its page in headless Chromium with Meta's WebXR emulation runtime (npm iwer), played by
# tests/xr/xr_page_driver.py from tests/xr/demo_scenario.json at about 40 frames a second of
# --duration (bounded by --duration + 120 s); paper 1's mappings on its VIRTUAL CyberGlove,
# paper 2's on its 20 angles (docs/xr.md; a real headset: docs/xr.md, "A Quest 3 over USB").
# --hand-hardware can|dynamixel|ros2_control, --arm-hardware simulated|ros2_control: the
# backend (docs/hardware.md), each against a SIMULATED stand-in the demo starts: the CAN hand
# (teleop-hand-sim; the default for sah and adapt), a Dynamixel chain on a pseudo-terminal
# (teleop-dynamixel-sim; the default for config/hands/adapt_dynamixel.yaml, and alone it means
# that hand and paper 2's gesture mapping; --hand-device PATH: the link it is served on,
# default in the run's folder), a ros2_control node (teleop-ros2-control-sim: a forward
# position controller over the hand profile's or the arm's joints); the arm's simulated joints
# by default. A backend that does not fit the hand is refused.
# Refused at once, exit 2, one line, nothing started: a bad value (--duration outside
# (0, 3600] s, --domain outside [0, 232], a missing value, an unknown option), and a mapping
# that does not fit the hand or the glove (paper 1's mappings make the SAH's 13 joints from a
# CyberGlove's raw counts, paper 2's the ADAPT's 12 motors from 20 joint angles).
# A failed run's first and last lines name the component and its reason, read from that
# component's log ("demo: FAILED: mapper: ...: not a raw CyberGlove (20 values) ...").
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

duration=12
qos=""
mapping="hybrid"
hand=""
arm="fr3"
glove_config="$TELEOP_ROOT/config/components/glove_demo.yaml"
domain=0
build_dir="$TELEOP_ROOT/build"
report=""
calibration=""
record=""
setup=1
build=1

secure=0
security_dir=""
glove_args=()
tracker_args=()
http=""
mapping_given=0
hand_hardware=""
arm_hardware="simulated"
hand_device=""
xr=0
usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; }
refuse() { echo "demo: $*" >&2; exit 2; }  # a bad option: one line, exit 2, nothing started
while [ $# -gt 0 ]; do
  case "$1" in
    --duration|--qos|--mapping|--hand|--arm|--glove-config|--domain|--build-dir|--report|\
    --calibration|--record|--security-dir|--glove-args|--http|--tracker-args|\
    --hand-hardware|--arm-hardware|--hand-device)
      [ $# -ge 2 ] || refuse "option $1 needs a value (deploy/demo.sh --help)" ;;
  esac
  case "$1" in
    --duration) duration="$2"; shift 2 ;;
    --qos) [ -f "$2" ] || refuse "--qos '$2': no such file"
           qos="$(realpath "$2")"; shift 2 ;;
    --mapping) mapping="$2"; mapping_given=1; shift 2 ;;
    --hand) hand="$2"; shift 2 ;;
    --arm) arm="$2"; shift 2 ;;
    --glove-config) [ -f "$2" ] || refuse "--glove-config '$2': no such file"
                    glove_config="$(realpath "$2")"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --build-dir) build_dir="$(realpath -m "$2")"; shift 2 ;;
    --report) report="$(realpath -m "$2")"; shift 2 ;;
    --calibration) calibration="$2"; shift 2 ;;
    --record) record="$(realpath -m "$2")"; shift 2 ;;
    --no-setup) setup=0; shift ;;
    --no-build) build=0; shift ;;
    --secure) secure=1; shift ;;
    --xr) xr=1; shift ;;
    --security-dir) security_dir="$(realpath -m "$2")"; shift 2 ;;
    --glove-args) read -r -a glove_args <<<"$2"; shift 2 ;;
    --http) http="$2"; shift 2 ;;
    --tracker-args) read -r -a tracker_args <<<"$2"; shift 2 ;;
    --hand-hardware) hand_hardware="$2"; shift 2 ;;
    --arm-hardware) arm_hardware="$2"; shift 2 ;;
    --hand-device) hand_device="$(realpath -m "$2")"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "demo: unknown option '$1'" >&2; usage >&2; exit 2 ;;
  esac
done

# Every value is checked before anything is installed, built or started.
[[ "$duration" =~ ^[0-9]+([.][0-9]+)?$ ]] && [ "$(awk -v d="$duration" 'BEGIN { print (d > 0 && d <= 3600) }')" = 1 ] ||
  refuse "--duration '$duration': expected seconds in (0, 3600], e.g. 12"
[[ "$domain" =~ ^[0-9]+$ ]] && [ "$domain" -le 232 ] || refuse "--domain '$domain': expected an integer in [0, 232]"
[ -z "$http" ] || { [[ "$http" =~ ^[0-9]+$ ]] && [ "$http" -ge 1 ] && [ "$http" -le 65535 ]; } ||
  refuse "--http '$http': expected a TCP port in [1, 65535]"
case "$mapping" in
  joint|fuzzy|hybrid|gesture|direct) ;;
  *) refuse "--mapping '$mapping': expected joint, fuzzy, hybrid (paper 1), gesture or direct (paper 2)" ;;
esac
[ -f "$TELEOP_ROOT/config/arm/$arm.yaml" ] || refuse "--arm '$arm': expected fr3 or tx90 (config/arm/*.yaml)"
# The hand follows the mapping: paper 2's mappings command an ADAPT's 12 motors. With
# --hand-hardware dynamixel it is the ADAPT-style servo hand, and the mapping paper 2's gesture
# mapping unless given: no Dynamixel hand in config/hands/ takes paper 1's 13 SAH joints.
if [ -z "$hand" ] && [ "$hand_hardware" = dynamixel ]; then
  [ "$mapping_given" = 1 ] || mapping=gesture
  case "$mapping" in
    gesture|direct) hand="$TELEOP_ROOT/config/hands/adapt_dynamixel.yaml" ;;
    *) refuse "--hand-hardware dynamixel and --mapping $mapping do not fit: no Dynamixel hand in config/hands/ takes paper 1's 13 SAH joints (leap.yaml has 16); pass --mapping gesture or direct (the ADAPT-style config/hands/adapt_dynamixel.yaml), or --hand-hardware can or ros2_control" ;;
  esac
fi
if [ -z "$hand" ]; then
  case "$mapping" in gesture|direct) hand=adapt ;; *) hand=sah ;; esac
fi
case "$hand" in
  sah|adapt) hand_file="$TELEOP_ROOT/config/hands/$hand.yaml" ;;  # the built-in profiles' values
  *) [ -f "$hand" ] || refuse "--hand '$hand': expected sah, adapt or a hand profile file (config/hands/*.yaml)"
     hand="$(realpath "$hand")"; hand_file="$hand" ;;
esac
# The mapping and the hand must fit: the commands the mapping makes (joint count, units,
# modes) are the ones the hand's profile takes, or the hand server refuses every one.
read -r hand_name hand_joints hand_units hand_modes hand_backend < <(teleop_demo_profile "$hand_file")
read -r map_joints map_units map_modes < <(teleop_demo_mapping_takes "$mapping")
fits=1
[ "$hand_joints" = "$map_joints" ] && [ "$hand_units" = "$map_units" ] || fits=0
for m in ${map_modes//|/ }; do [[ "|$hand_modes|" == *"|$m|"* ]] || fits=0; done
# A profile written otherwise than one key a line (block lists, say) is not judged here: the
# hand server reads it, and a failed run's headline names what it refused.
if [ "$hand_joints" = 0 ] || [ "$hand_units" = - ] || [ "$hand_modes" = - ]; then
  fits=1
  echo "demo: $hand_file: its joints, units or modes are not one key a line; the hand server checks it" >&2
fi
if [ "$fits" = 0 ]; then
  case "$mapping" in
    joint|fuzzy|hybrid) instead="--hand sah (or --mapping gesture or direct for a 12-motor ADAPT hand)" ;;
    *) instead="--hand adapt or --hand config/hands/adapt_dynamixel.yaml (or --mapping hybrid for the SAH)" ;;
  esac
  unit_words() { [ "$1" = motor ] && echo "motor units (0..1)" || echo "$1"; }
  refuse "--mapping $mapping and --hand $hand do not fit: the $mapping mapping makes $map_joints values in $(unit_words "$map_units") (modes $map_modes), and hand '$hand_name' takes $hand_joints in $(unit_words "$hand_units") (modes $hand_modes; docs/hands.md); pass $instead"
fi
# The hand's and the arm's hardware (docs/hardware.md), each a SIMULATED stand-in started
# here: can (teleop-hand-sim), dynamixel (teleop-dynamixel-sim on a pseudo-terminal),
# ros2_control (teleop-ros2-control-sim); the arm's simulated joints or ros2_control.
: "${hand_hardware:=$hand_backend}"
case "$hand_hardware" in
  can|dynamixel|ros2_control) ;;
  *) refuse "--hand-hardware '$hand_hardware': expected can, dynamixel or ros2_control (docs/hardware.md)" ;;
esac
case "$hand_hardware:$hand_backend" in
  can:can|dynamixel:dynamixel|ros2_control:*) ;;
  can:*) refuse "--hand-hardware can and hand '$hand_name' do not fit: its profile's hardware: section is $hand_backend, and the CAN protocol is this project's own, which such a hand does not speak; pass --hand-hardware $hand_backend or ros2_control" ;;
  dynamixel:*) refuse "--hand-hardware dynamixel and hand '$hand_name' do not fit: its profile has no hardware: dynamixel: section (servo ids and ticks, docs/dynamixel.md); pass --mapping gesture --hand config/hands/adapt_dynamixel.yaml, or --hand-hardware can or ros2_control" ;;
esac
case "$arm_hardware" in
  simulated|ros2_control) ;;
  *) refuse "--arm-hardware '$arm_hardware': expected simulated or ros2_control (docs/hardware.md)" ;;
esac
if [ -n "$hand_device" ]; then
  [ "$hand_hardware" = dynamixel ] || refuse "--hand-device is the SIMULATED Dynamixel chain's link: it needs --hand-hardware dynamixel"
  [ ! -e "$hand_device" ] && [ ! -L "$hand_device" ] ||
    refuse "--hand-device '$hand_device' exists: the demo serves its SIMULATED chain on a new link there (a real hand is driven by teleop-hand-server --device, docs/dynamixel.md)"
  [ -d "$(dirname "$hand_device")" ] || refuse "--hand-device '$hand_device': no folder $(dirname "$hand_device") for the SIMULATED chain's link"
fi
# --xr: the emulated headset instead of the glove and the tracker (teleop-xr, its page in
# headless Chromium with npm iwer, played by tests/xr/xr_page_driver.py; docs/xr.md).
if [ "$xr" = 1 ]; then
  [ ${#glove_args[@]} -eq 0 ] && [ ${#tracker_args[@]} -eq 0 ] ||
    refuse "--xr and --glove-args/--tracker-args do not go together: teleop-xr replaces teleop-glove and teleop-tracker"
  [ "$secure" = 0 ] || refuse "--xr and --secure do not go together: teleop-xr has no identity of its own in deploy/security/ yet"
fi
# The glove and the mapping must fit: paper 1's mappings take a CyberGlove's raw counts
# (the synthetic cyberglove operator, --device), paper 2's the 20 joint angles (the gesture
# operator); glove datagrams carry their model in each datagram (docs/glove-udp.md).
glove_kind=""
for ((i = 0; i < ${#glove_args[@]}; i++)); do
  case "${glove_args[$i]}" in
    --device) glove_kind="a CyberGlove (--device), raw counts" ;;
    --operator) case "${glove_args[$((i + 1))]:-}" in
                  gesture) glove_kind="the gesture operator (--operator gesture), 20 joint angles" ;;
                  cyberglove) glove_kind="the cyberglove operator (--operator cyberglove), raw counts" ;;
                esac ;;
  esac
done
case "$mapping:$glove_kind" in
  joint:*angles*|fuzzy:*angles*|hybrid:*angles*)
    refuse "--glove-args: $glove_kind do not fit --mapping $mapping, which takes a CyberGlove's raw counts; pass --mapping gesture or direct (paper 2, 20 joint angles), or drop --operator gesture" ;;
  gesture:*counts*|direct:*counts*)
    refuse "--glove-args: $glove_kind do not fit --mapping $mapping, which takes 20 joint angles (paper 2); pass --mapping hybrid, joint or fuzzy (paper 1), or a glove of 20 angles (--port, glove datagrams of model 1)" ;;
esac
extra_exes=()  # the SIMULATED stand-ins of the hardware chosen
[ "$hand_hardware" != dynamixel ] || extra_exes+=(teleop-dynamixel-sim)
[ "$hand_hardware" != ros2_control ] && [ "$arm_hardware" != ros2_control ] || extra_exes+=(teleop-ros2-control-sim)
[ "$xr" = 0 ] || extra_exes+=(teleop-xr)
xr_driver="$TELEOP_ROOT/tests/xr/xr_page_driver.py"
if [ "$xr" = 1 ]; then
  # What the emulated headset needs, checked before anything is built or started.
  missing=()
  command -v chromium >/dev/null || [ -x /usr/bin/chromium ] || missing+=("chromium (Debian chromium)")
  command -v chromedriver >/dev/null || [ -x /usr/bin/chromedriver ] || missing+=("chromedriver (Debian chromium-driver)")
  /usr/bin/python3 -c 'import selenium' 2>/dev/null || missing+=("python3-selenium (Debian)")
  [ -f "$TELEOP_ROOT/tests/xr/node_modules/iwer/package.json" ] || missing+=("npm iwer in tests/xr/node_modules (npm ci in tests/xr)")
  if [ ${#missing[@]} -gt 0 ]; then
    echo "demo: FAILED: --xr needs headless Chromium and Meta's WebXR emulation runtime; missing: $(IFS=';'; echo "${missing[*]}"); deploy/setup.sh (as root) installs them all" >&2
    exit 1
  fi
fi
if [ "$setup" = 1 ]; then "$TELEOP_ROOT/deploy/setup.sh" --runtime; fi
if [ "$build" = 1 ]; then
  echo "demo: building in $build_dir"
  # Only what the demo runs (not the tests nor the benchmarks): a clean clone builds in a
  # few minutes; deploy/test.sh builds everything.
  demo_targets=(teleop-monitor teleop-hand-sim teleop-hand-server teleop-arm-server teleop-mapper
                teleop-glove teleop-tracker teleop-record "${extra_exes[@]}")
  # The flags of deploy/test.sh's tree (-O2, no debug info: a third of the compile time), so
  # that the two scripts share build/ without rebuilding each other's objects. Without the
  # tests: their packages (GoogleTest, ...) are not in setup.sh --runtime's list, and a fresh
  # machine has only that one; deploy/test.sh configures the same folder again with them.
  { { [ -f "$build_dir/build.ninja" ] ||
      cmake -S "$TELEOP_ROOT" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -DNDEBUG" -DTELEOP_BUILD_TESTS=OFF; } &&
    cmake --build "$build_dir" --target "${demo_targets[@]}"; } >"$TELEOP_ROOT/.demo-build.log" 2>&1 ||
    { tail -n 30 "$TELEOP_ROOT/.demo-build.log" >&2; echo "demo: FAILED: build (log: $TELEOP_ROOT/.demo-build.log)" >&2; exit 1; }
fi
for exe in teleop-monitor teleop-hand-sim teleop-hand-server teleop-arm-server teleop-mapper teleop-glove teleop-tracker "${extra_exes[@]}"; do
  [ -x "$build_dir/bin/$exe" ] || { echo "demo: FAILED: $build_dir/bin/$exe is missing (build first)" >&2; exit 1; }
done

bin="$build_dir/bin"
run_dir="$build_dir/demo/$(date +%Y%m%d-%H%M%S)"
mkdir -p "$build_dir/demo"
# Two demos started in the same second (ctest -j2 runs two) get folders of their own: mkdir
# without -p fails if the folder exists.
mkdir "$run_dir" 2>/dev/null || { run_dir="$run_dir-$$"; mkdir "$run_dir"; }
[ -n "$report" ] || report="$run_dir/report.json"
common=(--domain "$domain")
[ -n "$qos" ] && [ "$secure" = 0 ] && common+=(--qos "$qos")
declare -A qos_of=()  # secured: component -> the QoS file with its identity
if [ "$secure" = 1 ]; then
  [ -n "$security_dir" ] || security_dir="$build_dir/security"
  if [ ! -f "$security_dir/governance.p7s" ]; then
    "$TELEOP_ROOT/deploy/security/teleop-security.sh" generate --dir "$security_dir" >"$run_dir/security.log" 2>&1 ||
      { cat "$run_dir/security.log" >&2; echo "demo: FAILED: making certificates in $security_dir" >&2; exit 1; }
  fi
  for id in monitor hand-server arm-server mapper glove tracker; do
    python3 "$TELEOP_ROOT/deploy/security/secure_qos.py" --dir "$security_dir" --identity "$id" \
      --base "${qos:-$TELEOP_ROOT/config/qos/default.xml}" --out "$run_dir/qos-$id.xml" --local ||
      { echo "demo: FAILED: securing the QoS of $id" >&2; exit 1; }
    qos_of[$id]="$run_dir/qos-$id.xml"
  done
  qos_of[record]="${qos_of[monitor]}"  # the recorder observes like the monitor: same identity
fi
# Paper 2 (gesture, direct): the gesture operator's 20 joint angles, the ADAPT models and
# the ADAPT hand (its 12 motor commands; an SAH hand server would refuse them and hold).
glove_extra=(); mapper_extra=(); flow=(--require-flow)
case "$mapping" in
  gesture|direct) glove_extra=(--operator gesture)
                  mapper_extra=(--config "$TELEOP_ROOT/config/mapping/adapt_manus.yaml") ;;
esac

declare -A pids=()
start() {  # start NAME ARGS...: a component in the background, its log in run_dir
  local name="$1"
  shift
  if [ -n "${qos_of[$name]:-}" ]; then set -- "$1" --qos "${qos_of[$name]}" "${@:2}"; fi
  # The emulated headset in a process group of its own: stopping it stops the Chromium and
  # chromedriver its page driver started, which a signal to the driver alone would leave.
  if [ "$name" = headset ]; then setsid "$@" >"$run_dir/$name.log" 2>&1 &
  else "$@" >"$run_dir/$name.log" 2>&1 &
  fi
  pids[$name]=$!
  # Participants created at the same instant sometimes take seconds to discover each other
  # (seen with Fast DDS 2.9 here); a short stagger avoids it.
  sleep 0.1
}
stop_all() {
  for name in "${!pids[@]}"; do
    [ "$name" != headset ] || kill -TERM -- "-${pids[$name]}" 2>/dev/null || true
    kill -TERM "${pids[$name]}" 2>/dev/null || true
  done
}
trap 'stop_all' EXIT
# A failure's headline names the component and its reason, read from that component's log
# (teleop_demo_cause): first, then the log's tail, and again as the last line.
check_alive() {
  for name in "${!pids[@]}"; do
    if ! kill -0 "${pids[$name]}" 2>/dev/null; then
      wait "${pids[$name]}" && rc=0 || rc=$?
      cause="$(teleop_demo_cause "$run_dir" "$name" "$rc")"
      echo "demo: FAILED: $cause" >&2
      echo "demo: $name exited early with code $rc; its log ($run_dir/$name.log):" >&2
      tail -n 20 "$run_dir/$name.log" >&2
      echo "demo: FAILED: $cause (logs: $run_dir)" >&2
      exit 1
    fi
  done
}

hw=""  # said only when not the default (the CAN hand, the simulated arm joints)
[ "$hand_hardware" = can ] || hw+=", hand hardware $hand_hardware (SIMULATED)"
[ "$arm_hardware" = simulated ] || hw+=", arm hardware $arm_hardware (SIMULATED)"
echo "demo: domain $domain, ${duration} s, mapping $mapping, hand $hand, arm $arm$hw, QoS ${qos:-built-in default.xml}$([ "$secure" = 0 ] || echo ", secured with $security_dir"); logs in $run_dir"
monitor_http=()
[ -n "$http" ] && monitor_http=(--http "$http" --arm-model "$TELEOP_ROOT/config/arm/$arm.yaml")
plot_dir="$(dirname "$report")"
mkdir -p "$plot_dir"
trace="$plot_dir/trace.csv"
start monitor "$bin/teleop-monitor" "${common[@]}" --report "$report" --trace "$trace" "${flow[@]}" "${monitor_http[@]}"
[ -z "$http" ] || echo "demo: live view on http://127.0.0.1:$http/ while it runs (read-only; docs/webview.md)"
# wait_log NAME TEXT: until NAME's log holds TEXT (at most 20 s), failing the demo if NAME dies.
wait_log() {
  local end=$(( $(date +%s) + 20 ))
  until grep -q "$2" "$run_dir/$1.log" 2>/dev/null; do
    check_alive
    [ "$(date +%s)" -lt "$end" ] || { echo "demo: FAILED: $1: no '$2' in its log within 20 s ($run_dir/$1.log)" >&2; exit 1; }
    sleep 0.1
  done
}
hand_args=(--hand "$hand")
case "$hand_hardware" in
  can)
    start hand-sim "$bin/teleop-hand-sim" "${common[@]}" --hand "$hand" ;;
  dynamixel)
    # The profile as it is, with the reply timeout of a pty on a loaded machine: the
    # SIMULATED chain is a thread of another process (a real servo answers in microseconds).
    sed -e 's/^\([[:space:]]*reply_timeout_ms:\).*/\1 100/' -e 's/^\([[:space:]]*fault_after_cycles:\).*/\1 20/' \
      "$hand_file" >"$run_dir/hand.yaml"
    [ -n "$hand_device" ] || hand_device="$run_dir/dynamixel-tty"
    start dynamixel-sim "$bin/teleop-dynamixel-sim" --hand "$run_dir/hand.yaml" --link "$hand_device"
    wait_log dynamixel-sim SIMULATED
    hand_args=(--hand "$run_dir/hand.yaml" --device "$hand_device") ;;
  ros2_control)
    # The profile with a ros2_control section: a forward position controller over its joints
    # (by the profile's names), on this domain, its state on /hand/joint_states (the arm's
    # node has /joint_states).
    { teleop_demo_without_hardware "$hand_file"
      printf 'hardware:\n  backend: ros2_control\n  ros2_control:\n'
      printf '    controller: forward_position\n    controller_name: hand_position_controller\n'
      printf '    joint_states_topic: /hand/joint_states\n    domain: %s\n' "$domain"
      printf '    stale_ms: 500\n    start_timeout_s: 20\n'; } >"$run_dir/hand.yaml"
    hand_speed=$(teleop_demo_list "$hand_file" max_speed | tr , '\n' | sort -g | tail -n 1)
    start ros2-control-hand "$bin/teleop-ros2-control-sim" --domain "$domain" \
      --joints "$(teleop_demo_list "$hand_file" joints)" --initial "$(teleop_demo_list "$hand_file" safe_pose)" \
      --controller forward_position --controller-name hand_position_controller \
      --joint-states-topic /hand/joint_states --rate 200 --lag-ms 20 --max-speed "$hand_speed"
    hand_args=(--hand "$run_dir/hand.yaml") ;;
esac
start hand-server "$bin/teleop-hand-server" "${common[@]}" "${hand_args[@]}"
arm_args=(--config "$TELEOP_ROOT/config/arm/$arm.yaml")
if [ "$arm_hardware" = ros2_control ]; then
  # A forward position controller over the arm model's joints (named ARM_jointN), started at
  # the model's home pose.
  arm_home=$(teleop_demo_list "$TELEOP_ROOT/config/arm/$arm.yaml" home_rad)
  arm_joints=$(n=$(echo "$arm_home" | tr , '\n' | wc -l); for ((i = 1; i <= n; i++)); do printf '%s%s_joint%d' "$([ "$i" = 1 ] || echo ,)" "$arm" "$i"; done)
  printf 'hardware:\n  backend: ros2_control\n  ros2_control:\n    controller: forward_position\n    controller_name: forward_position_controller\n    domain: %s\n    stale_ms: 500\n    start_timeout_s: 20\n    joints: [%s]\n' \
    "$domain" "${arm_joints//,/, }" >"$run_dir/arm_hardware.yaml"
  start ros2-control-arm "$bin/teleop-ros2-control-sim" --domain "$domain" --joints "$arm_joints" \
    --initial "$arm_home" --controller forward_position --rate 200 --lag-ms 20 --max-speed 3
  arm_args+=(--hardware "$run_dir/arm_hardware.yaml")
fi
start arm-server "$bin/teleop-arm-server" "${common[@]}" "${arm_args[@]}"
mapper_args=(--mapping "$mapping" "${mapper_extra[@]}")
[ -n "$calibration" ] && mapper_args+=(--calibration "$calibration")
start mapper "$bin/teleop-mapper" "${common[@]}" "${mapper_args[@]}"
[ -n "$record" ] && start record "$bin/teleop-record" "${common[@]}" --out "$record"
sleep 1  # let discovery match the servers before the operator starts
check_alive
# The operator starts once the mapper and the monitor hear it (at most 10 s): discovery of a
# new participant sometimes takes seconds here, and a bounded demo should not lose them.
readers=2  # the mapper and the monitor, and the recorder when there is one
[ -n "$record" ] && readers=3
if [ "$xr" = 0 ]; then
  operator=(glove tracker)
  start glove "$bin/teleop-glove" "${common[@]}" --config "$glove_config" "${glove_extra[@]}" --duration "$duration" --wait-readers "$readers" "${glove_args[@]}"
  start tracker "$bin/teleop-tracker" "${common[@]}" --duration "$duration" --wait-readers "$readers" "${tracker_args[@]}"
  operator_deadline=30
else
  # teleop-xr on a free loopback port (no pairing token on loopback), paper 1's mappings on
  # its VIRTUAL CyberGlove's 22 channels; then the EMULATED Quest 3 plays the scenario
  # (tests/xr/demo_scenario.json) at about 40 frames a second of --duration. Chromium's start
  # leaves the mapper and the monitor the time to discover teleop-xr.
  operator=(headset)
  xr_glove=()
  case "$mapping" in joint|fuzzy|hybrid) xr_glove=(--glove cyberglove_raw22) ;; esac
  start xr "$bin/teleop-xr" "${common[@]}" --port 0 "${xr_glove[@]}"
  wait_log xr 'headset page on '
  page_url=$(grep -o 'headset page on http://[^ ]*' "$run_dir/xr.log" | head -n 1 | sed 's/^headset page on //')
  python3 "$TELEOP_ROOT/deploy/demo_xr_scenario.py" "$TELEOP_ROOT/tests/xr/demo_scenario.json" "$page_url" \
    "$(awk -v d="$duration" 'BEGIN { printf "%d", d * 40 }')" "$run_dir/headset-scenario.json"
  echo "demo: the EMULATED headset opens $page_url in headless Chromium (a real Quest 3: docs/xr.md)"
  start headset /usr/bin/python3 "$xr_driver" "$run_dir/headset-scenario.json"
  operator_deadline=120  # Chromium's start and its software-drawn frames on a loaded machine
fi

# Run until the operator is done; a component that dies fails the demo at once.
deadline=$(( $(date +%s) + ${duration%.*} + operator_deadline ))
operator_running() { local n; for n in "${operator[@]}"; do kill -0 "${pids[$n]}" 2>/dev/null && return 0; done; return 1; }
while operator_running; do
  for name in "${!pids[@]}"; do
    case " ${operator[*]} " in *" $name "*) continue ;; esac
    kill -0 "${pids[$name]}" 2>/dev/null || check_alive
  done
  [ "$(date +%s)" -lt "$deadline" ] ||
    { echo "demo: FAILED: ${operator[*]}: the operator did not finish within ${duration} s + $operator_deadline s (logs: $run_dir)" >&2; exit 1; }
  sleep 0.2
done
# Let the last commands reach the hand and the arm: 0.5 s, plus any delay the QoS injects.
injected_ms=0
if [ -n "$qos" ]; then
  injected_ms=$(grep -oE '<name>teleop\.delay\.(ms|jitter_ms)</name>[[:space:]]*<value>[0-9.]+' "$qos" |
    grep -oE '[0-9.]+$' | sort -g | tail -n 2 | paste -sd+ | bc 2>/dev/null || echo 0)
fi
sleep "$(echo "0.5 + ${injected_ms:-0} / 1000" | bc -l)"

failed=0
cause=""
for name in headset xr glove tracker mapper arm-server hand-server hand-sim dynamixel-sim ros2-control-hand ros2-control-arm monitor record; do
  [ -n "${pids[$name]:-}" ] || continue
  kill -TERM "${pids[$name]}" 2>/dev/null || true
  if wait "${pids[$name]}"; then rc=0; else rc=$?; fi
  unset "pids[$name]"
  if [ "$rc" -ne 0 ]; then
    # The first failure in pipeline order is the headline; the monitor's "no flow" (exit 3)
    # is traced to the component whose topic did not flow.
    [ -n "$cause" ] || { cause="$(teleop_demo_cause "$run_dir" "$name" "$rc")"; echo "demo: FAILED: $cause" >&2; }
    echo "demo: $name exited with code $rc; its log ($run_dir/$name.log):" >&2
    tail -n 20 "$run_dir/$name.log" >&2
    failed=1
  fi
done
trap - EXIT

cat "$run_dir/monitor.log" | grep -v '^\[monitor\] info'
echo "calibration: $(grep -o 'calibration: .*' "$run_dir/mapper.log" | head -n 1 | sed 's/^calibration: //')"
# Where the operator's input came from (a synthetic operator, a recording or a device), and
# what each source published and dropped.
if [ "$xr" = 0 ]; then
  echo "glove: $(grep -o 'publishing teleop/glove from .*' "$run_dir/glove.log" | head -n 1 | sed 's/^publishing teleop\/glove from //; s/ (QoS: .*//; s/ for [0-9.]* s$//')"
  echo "glove: $(grep -o 'published [0-9]* samples.*' "$run_dir/glove.log" | tail -n 1)"
  echo "tracker: $(grep -o 'published [0-9]* samples.*' "$run_dir/tracker.log" | tail -n 1)"
  grep -o 'dead-man switch .*' "$run_dir/tracker.log" | tail -n 1 | sed 's/^/tracker: /' || true
else
  echo "headset: EMULATED Quest 3 (npm iwer $(grep -o '"version": *"[^"]*"' "$TELEOP_ROOT/tests/xr/node_modules/iwer/package.json" | grep -o '[0-9][^"]*') in headless Chromium): $(grep -c '"step"' "$run_dir/headset.log" || true) of $(grep -o '"name"' "$run_dir/headset-scenario.json" | wc -l) scripted steps played (tests/xr/demo_scenario.json)"
  echo "xr: $(grep -o 'publishing teleop/glove (.*' "$run_dir/xr.log" | head -n 1 | sed 's/^publishing //; s/ (QoS: .*//')"
  echo "xr: $(grep -o 'frames: .*' "$run_dir/xr.log" | tail -n 1)"
  grep -o 'latency XR frame -> .*' "$run_dir/xr.log" | tail -n 1 | sed 's/^/xr: /' || true
fi
[ -n "$record" ] && echo "session: $record ($(grep -c . "$record/glove.csv" 2>/dev/null || echo 0) lines of glove samples; check: $bin/teleop-record --inspect $record)"
case "$hand_hardware" in
  can)
    echo "hand bus: $(grep -o 'driving the CAN hand over [^;]*' "$run_dir/hand-server.log" | sed 's/driving the CAN hand over //' | head -n 1)"
    # The hand profile the server drives, and what the hand announced (docs/hands.md).
    echo "hand: $(grep -o "hand profile '[^;]*" "$run_dir/hand-server.log" | sed 's/^hand profile //' | head -n 1); $(grep -o 'which announces [^;]*' "$run_dir/hand-server.log" | sed 's/^which/the hand/' | head -n 1 | grep . || echo 'no hand heartbeat heard') (SIMULATED hand, $(grep -o 'lag [^ ]* ms' "$run_dir/hand-sim.log" | head -n 1))" ;;
  dynamixel)
    echo "hand bus: $(grep -o 'driving Dynamixel chain on [^;]*' "$run_dir/hand-server.log" | sed 's/^driving //' | head -n 1) (SIMULATED: teleop-dynamixel-sim)"
    echo "hand: $(grep -o "hand profile '[^;]*" "$run_dir/hand-server.log" | sed 's/^hand profile //' | head -n 1)"
    # What a driver must never do, as the SIMULATED chain counted it.
    echo "dynamixel chain (SIMULATED): $(grep -o 'received [0-9]* packets.*' "$run_dir/dynamixel-sim.log" | tail -n 1)" ;;
  ros2_control)
    echo "hand bus: $(grep -o 'driving [^;]*' "$run_dir/hand-server.log" | sed 's/^driving //' | head -n 1) (SIMULATED: $(grep -o 'SIMULATED: .*' "$run_dir/ros2-control-hand.log" | tail -n 1 | sed 's/^SIMULATED: //'))"
    echo "hand: $(grep -o "hand profile '[^;]*" "$run_dir/hand-server.log" | sed 's/^hand profile //' | head -n 1)" ;;
esac
mismatch=$(grep -o 'hand profile mismatch: .*' "$run_dir/hand-server.log" | head -n 1 || true)
[ -z "$mismatch" ] || echo "HAND PROFILE MISMATCH: $mismatch"
echo "hand server: $(grep -o 'sent .*' "$run_dir/hand-server.log" | tail -n 1)"
echo "arm server ($arm): $(grep -o 'received .*' "$run_dir/arm-server.log" | tail -n 1)"
[ "$arm_hardware" = simulated ] ||
  echo "arm hardware: $(grep -o 'arm hardware: .*: starting' "$run_dir/arm-server.log" | head -n 1 | sed 's/^arm hardware: //; s/: starting$//') (SIMULATED: $(grep -o 'SIMULATED: .*' "$run_dir/ros2-control-arm.log" | tail -n 1 | sed 's/^SIMULATED: //'))"
for server in hand-server arm-server; do
  # Exclusive ownership of the command topics (docs/qos.md): whom the server obeyed, and
  # whether any other command writer was matched (and so ignored) or took over.
  log="$run_dir/$server.log"
  followed=$(grep -oE 'following writer [^ ]+ \(source [^)]*\)' "$log" | head -n 1 || true)
  others=$(grep -c 'command: [0-9]* writers matched' "$log" || true)
  handovers=$(grep -c 'command: hand-over #' "$log" || true)
  if [ "${others:-0}" -eq 0 ] && [ "${handovers:-0}" -eq 0 ]; then
    echo "$server: ${followed:-no command writer followed}; no other command writer seen"
  else
    echo "$server: ${followed:-followed a writer}; OTHER COMMAND WRITERS SEEN: $others log lines, $handovers hand-overs (see $log)"
  fi
done
for server in hand-server arm-server; do
  # The delay a QoS profile injected, as the server's delay line measured it.
  grep -o 'injected delay on .*' "$run_dir/$server.log" | sed "s/^/$server: /" || true
done
echo "report: $report"
# The plots, from the monitor's report and trace; an extra: never the run's verdict.
if [ -s "$report" ] && [ -s "$trace" ]; then
  python3 "$TELEOP_ROOT/deploy/demo_plots.py" "$report" "$trace" "$plot_dir" 2>&1 ||
    echo "plots: skipped: drawing them failed (see above)"
else
  echo "plots: skipped: no report or no trace from the monitor"
fi
echo "logs:   $run_dir"
if [ "$failed" -ne 0 ]; then echo "demo: FAILED: $cause" >&2; exit 1; fi
echo "demo: OK"

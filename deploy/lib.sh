# Shared by the deploy scripts. Source it; it defines TELEOP_ROOT and helpers.
TELEOP_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

# teleop_build DIR [cmake args...]: configures DIR (the first time, or again when cmake args
# are given, so that a folder made by another script gets this one's options) and builds it.
teleop_build() {
  local dir="$1"
  shift
  if [ ! -f "$dir/build.ninja" ] || [ $# -gt 0 ]; then
    cmake -S "$TELEOP_ROOT" -B "$dir" -G Ninja "$@"
  fi
  cmake --build "$dir"
}

# teleop_claim_domain TAG: sets `domain` to a DDS domain (and so CAN ports) that no test,
# bench or soak running on this machine shares, held like the tests hold theirs (flock on
# /tmp/teleop-dds-test-domains/N.lock, kept open in fd `lock_fd` until the script exits).
teleop_claim_domain() {
  local tag="$1" n d
  mkdir -p /tmp/teleop-dds-test-domains
  domain=""
  for ((n = 0; n < 100; n++)); do
    d=$(( 1 + ($$ + n) % 100 ))
    exec {lock_fd}>"/tmp/teleop-dds-test-domains/$d.lock"
    if flock -n "$lock_fd"; then domain="$d"; return 0; fi
    exec {lock_fd}>&-
  done
  echo "$tag: FAILED: no free DDS domain in 1..100" >&2
  return 1
}

# --- Host roles (deploy/operator.sh, deploy/robot.sh) -------------------------------------
# teleop_role ROLE [options...]: runs the components of one host role, ROLE operator
# (glove, tracker, mapper) or robot (hand-sim, hand-server, arm-server), until SIGINT or
# SIGTERM or --duration; fails loudly (exit 1, with the log tail) if a component dies;
# stops all cleanly. The options are those of teleop_role_usage; environment variables
# (TELEOP_QOS, TELEOP_DOMAIN, ..., what systemd's EnvironmentFile sets) give the defaults.
teleop_role_usage() {
  local role="$1"
  cat <<USAGE
deploy/$role.sh [options]: the $role workstation's components, until Ctrl-C (or --duration).
  --qos FILE              Fast DDS profiles (default config/qos/lan_multicast.xml)     [TELEOP_QOS]
  --domain N              DDS domain (default 0)                                        [TELEOP_DOMAIN]
  --peer ADDR             the other host's IPv4 address, fills @TELEOP_PEER@ in the
                          QoS file (config/qos/unicast_peers.xml)                       [TELEOP_PEER]
  --discovery-server ADDR[:PORT]
                          the discovery server, fills @TELEOP_DISCOVERY_ADDR@/_PORT@
                          (config/qos/discovery_server.xml; port default 11811)         [TELEOP_DISCOVERY_SERVER]
  --run-discovery-server  also run 'fastdds discovery -i 0 -l ADDR -p PORT' here        [TELEOP_RUN_DISCOVERY_SERVER=1]
  --duration S            stop after S seconds (default 0: until SIGINT/SIGTERM)        [TELEOP_DURATION]
  --secure DIR            DDS Security: authenticate, check permissions, encrypt, with
                          this host's identities in DIR (deploy/security/, docs/security.md) [TELEOP_SECURITY_DIR]
  --build-dir DIR         where bin/teleop-* are (default build/)                       [TELEOP_BUILD_DIR]
  --config-dir DIR        component YAML files (default config/components/)             [TELEOP_CONFIG_DIR]
  --log-dir DIR           logs and the QoS file used (default BUILD_DIR/deploy/$role-TIME/) [TELEOP_LOG_DIR]
  --rt-priority N         run every component SCHED_FIFO at priority N (1..99; needs root,
                          CAP_SYS_NICE or an rtprio limit; docs/deploy.md, "Real-time
                          priority"); default: the normal scheduler                 [TELEOP_RT_PRIORITY]
USAGE
  if [ "$role" = operator ]; then
    cat <<USAGE
  --mapping NAME          hand mapping: paper 1's joint, fuzzy, hybrid (default hybrid;
                          the synthetic CyberGlove operator) or paper 2's gesture, direct
                          (the synthetic gesture operator; the robot runs --hand adapt) [TELEOP_MAPPING]
  --mapping-config FILE   mapping YAML (default config/mapping/sah_cyberglove.yaml, for
                          gesture and direct config/mapping/adapt_manus.yaml)           [TELEOP_MAPPING_CONFIG]
USAGE
  fi
  if [ "$role" = robot ]; then
    cat <<USAGE
  --real-hand             do not start teleop-hand-sim: a real hand is on the bus that
                          CONFIG_DIR/hand_server.yaml names (can.interface/can.device)   [TELEOP_REAL_HAND=1]
  --arm-config FILE       the arm server's arm (default config/arm/fr3.yaml; tx90.yaml)  [TELEOP_ARM_CONFIG]
  --hand NAME|FILE        the hand profile of the hand server and the simulated hand:
                          sah (default), adapt (paper 2's mappings), or a profile file
                          (config/hands/*.yaml, docs/hands.md)                          [TELEOP_HAND]
USAGE
  fi
  echo "Exit: 0 after a clean stop, 1 if a component died or failed to stop, 2 on a bad option."
}

# teleop_fill_qos TEMPLATE OUT PEER DS_ADDR DS_PORT TAG: copies TEMPLATE to OUT, filling the
# placeholders; fails (naming the option) if one is left without a value.
teleop_fill_qos() {
  local template="$1" out="$2" peer="$3" ds_addr="$4" ds_port="$5" tag="$6"
  if grep -q '@TELEOP_PEER@' "$template"; then
    [ -n "$peer" ] || { echo "$tag: FAILED: $template needs the other host's address: --peer ADDR" >&2; return 2; }
  fi
  if grep -q '@TELEOP_DISCOVERY_ADDR@\|@TELEOP_DISCOVERY_PORT@' "$template"; then
    [ -n "$ds_addr" ] || { echo "$tag: FAILED: $template needs the discovery server: --discovery-server ADDR[:PORT]" >&2; return 2; }
  fi
  sed -e "s/@TELEOP_PEER@/$peer/g" -e "s/@TELEOP_DISCOVERY_ADDR@/$ds_addr/g" \
      -e "s/@TELEOP_DISCOVERY_PORT@/$ds_port/g" "$template" >"$out"
  if grep -q '@TELEOP_[A-Z_]*@' "$out"; then
    echo "$tag: FAILED: $template has a placeholder this script does not know: $(grep -o '@TELEOP_[A-Z_]*@' "$out" | head -n 1)" >&2
    return 2
  fi
}

teleop_is_ipv4() {
  [[ "$1" =~ ^([0-9]{1,3})\.([0-9]{1,3})\.([0-9]{1,3})\.([0-9]{1,3})$ ]] || return 1
  local i
  for i in 1 2 3 4; do [ "${BASH_REMATCH[$i]}" -le 255 ] || return 1; done
}

teleop_is_rt_priority() {  # a SCHED_FIFO priority: an integer in [1, 99]
  [[ "$1" =~ ^[0-9]+$ ]] && [ "$1" -ge 1 ] && [ "$1" -le 99 ]
}

# teleop_rt_sched TAG N: sets the array `rt` to (chrt -f N), the prefix that starts a component
# SCHED_FIFO at N, once N is a priority and this user may use SCHED_FIFO. Returns 2 on a bad N
# and 1 where SCHED_FIFO is not allowed, each with one line naming why.
teleop_rt_sched() {
  local tag="$1" p="$2"
  teleop_is_rt_priority "$p" ||
    { echo "$tag: FAILED: --rt-priority '$p': expected an integer in [1, 99]" >&2; return 2; }
  command -v chrt >/dev/null ||
    { echo "$tag: FAILED: --rt-priority needs chrt (Debian util-linux)" >&2; return 1; }
  chrt -f "$p" true 2>/dev/null ||
    { echo "$tag: FAILED: --rt-priority $p: this user may not use SCHED_FIFO (run as root, give CAP_SYS_NICE, or raise the rtprio limit: LimitRTPRIO= in the systemd unit, /etc/security/limits.conf for a login)" >&2; return 1; }
  rt=(chrt -f "$p")
}

teleop_role() {
  local role="$1"
  shift
  local tag="$role"
  local qos="${TELEOP_QOS:-$TELEOP_ROOT/config/qos/lan_multicast.xml}"
  local domain="${TELEOP_DOMAIN:-0}"
  local peer="${TELEOP_PEER:-}"
  local ds="${TELEOP_DISCOVERY_SERVER:-}"
  local run_ds="${TELEOP_RUN_DISCOVERY_SERVER:-0}"
  local duration="${TELEOP_DURATION:-0}"
  local build_dir="${TELEOP_BUILD_DIR:-$TELEOP_ROOT/build}"
  local config_dir="${TELEOP_CONFIG_DIR:-$TELEOP_ROOT/config/components}"
  local log_dir="${TELEOP_LOG_DIR:-}"
  local mapping="${TELEOP_MAPPING:-hybrid}"
  local real_hand="${TELEOP_REAL_HAND:-0}"
  local mapping_config="${TELEOP_MAPPING_CONFIG:-}"
  local secure="${TELEOP_SECURITY_DIR:-}"
  local arm_config="${TELEOP_ARM_CONFIG:-$TELEOP_ROOT/config/arm/fr3.yaml}"
  local hand="${TELEOP_HAND:-sah}"
  local rt_priority="${TELEOP_RT_PRIORITY:-}"
  while [ $# -gt 0 ]; do
    case "$1" in
      --qos|--domain|--peer|--discovery-server|--duration|--build-dir|--config-dir|--log-dir|--mapping|--mapping-config|--secure|--arm-config|--hand|--rt-priority)
        [ $# -ge 2 ] || { echo "$tag: option $1 needs a value" >&2; return 2; } ;;
    esac
    case "$1" in
      --qos) qos="$2"; shift 2 ;;
      --domain) domain="$2"; shift 2 ;;
      --peer) peer="$2"; shift 2 ;;
      --discovery-server) ds="$2"; shift 2 ;;
      --run-discovery-server) run_ds=1; shift ;;
      --duration) duration="$2"; shift 2 ;;
      --secure) secure="$2"; shift 2 ;;
      --build-dir) build_dir="$2"; shift 2 ;;
      --config-dir) config_dir="$2"; shift 2 ;;
      --log-dir) log_dir="$2"; shift 2 ;;
      --rt-priority) rt_priority="$2"; shift 2 ;;
      --mapping) [ "$role" = operator ] || { echo "$tag: --mapping is an operator option" >&2; return 2; }
                 mapping="$2"; shift 2 ;;
      --mapping-config) [ "$role" = operator ] || { echo "$tag: --mapping-config is an operator option" >&2; return 2; }
                 mapping_config="$2"; shift 2 ;;
      --arm-config) [ "$role" = robot ] || { echo "$tag: --arm-config is a robot option" >&2; return 2; }
                 arm_config="$2"; shift 2 ;;
      --hand) [ "$role" = robot ] || { echo "$tag: --hand is a robot option" >&2; return 2; }
                 hand="$2"; shift 2 ;;
      --real-hand) [ "$role" = robot ] || { echo "$tag: --real-hand is a robot option" >&2; return 2; }
                 real_hand=1; shift ;;
      -h|--help) teleop_role_usage "$role"; return 0 ;;
      *) echo "$tag: unknown option '$1'" >&2; teleop_role_usage "$role" >&2; return 2 ;;
    esac
  done

  # Check everything before starting anything.
  [[ "$domain" =~ ^[0-9]+$ ]] && [ "$domain" -le 232 ] ||
    { echo "$tag: FAILED: --domain '$domain': expected an integer in [0, 232]" >&2; return 2; }
  [[ "$duration" =~ ^[0-9]+([.][0-9]+)?$ ]] ||
    { echo "$tag: FAILED: --duration '$duration': expected seconds >= 0" >&2; return 2; }
  [ -f "$qos" ] || { echo "$tag: FAILED: --qos '$qos': no such file" >&2; return 2; }
  if [ -n "$peer" ] && ! teleop_is_ipv4 "$peer"; then
    echo "$tag: FAILED: --peer '$peer': expected an IPv4 address (Fast DDS initial peers take addresses, not names)" >&2
    return 2
  fi
  # SCHED_FIFO for every component (their Fast DDS threads inherit it): checked here, so
  # that a role never starts half real-time.
  local -a rt=()
  if [ -n "$rt_priority" ]; then teleop_rt_sched "$tag" "$rt_priority" || return $?; fi
  local ds_addr="" ds_port=11811
  if [ -n "$ds" ]; then
    ds_addr="${ds%%:*}"
    [ "$ds_addr" = "$ds" ] || ds_port="${ds#*:}"
    teleop_is_ipv4 "$ds_addr" && [[ "$ds_port" =~ ^[0-9]+$ ]] && [ "$ds_port" -ge 1 ] && [ "$ds_port" -le 65535 ] ||
      { echo "$tag: FAILED: --discovery-server '$ds': expected IPV4[:PORT]" >&2; return 2; }
  fi
  if [ "$run_ds" = 1 ] && [ -z "$ds_addr" ]; then
    echo "$tag: FAILED: --run-discovery-server needs --discovery-server ADDR[:PORT] (the address it listens on)" >&2
    return 2
  fi
  case "$hand" in
    sah|adapt) ;;
    *) [ -f "$hand" ] || { echo "$tag: FAILED: --hand '$hand': expected sah, adapt or a hand profile file (config/hands/*.yaml)" >&2; return 2; }
       hand="$(realpath "$hand")" ;;
  esac
  local -a glove_extra=()
  case "$mapping" in
    joint|fuzzy|hybrid) : "${mapping_config:=$TELEOP_ROOT/config/mapping/sah_cyberglove.yaml}" ;;
    gesture|direct) : "${mapping_config:=$TELEOP_ROOT/config/mapping/adapt_manus.yaml}"
                    glove_extra=(--operator gesture) ;;
    *) echo "$tag: FAILED: --mapping '$mapping': expected joint, fuzzy, hybrid, gesture or direct" >&2; return 2 ;;
  esac
  build_dir="$(realpath -m "$build_dir")"
  config_dir="$(realpath -m "$config_dir")"
  mapping_config="$(realpath -m "$mapping_config")"
  arm_config="$(realpath -m "$arm_config")"
  [ "$(awk -v d="$duration" 'BEGIN { print (d > 0) }')" = 1 ] || duration=0
  local bin="$build_dir/bin" exe
  local -a exes
  case "$role" in
    operator) exes=(teleop-mapper teleop-glove teleop-tracker) ;;
    robot) exes=(teleop-hand-sim teleop-hand-server teleop-arm-server) ;;
    *) echo "teleop_role: unknown role '$role'" >&2; return 2 ;;
  esac
  for exe in "${exes[@]}"; do
    [ -x "$bin/$exe" ] || { echo "$tag: FAILED: $bin/$exe is missing (build first: cmake -S . -B build -G Ninja && ninja -C build)" >&2; return 1; }
  done
  local ds_cmd=()
  if [ "$run_ds" = 1 ]; then
    # The server itself, not the python 'fastdds discovery' wrapper: SIGTERM to the wrapper
    # leaves the server running.
    if command -v fast-discovery-server >/dev/null; then ds_cmd=(fast-discovery-server)
    elif command -v fastdds >/dev/null; then ds_cmd=(fastdds discovery)
    else echo "$tag: FAILED: no fastdds discovery server (Debian package fastdds-tools; deploy/setup.sh)" >&2; return 1; fi
    ds_cmd+=(-i 0 -l "$ds_addr" -p "$ds_port")
  fi
  [ -n "$log_dir" ] || log_dir="$build_dir/deploy/$role-$(date +%Y%m%d-%H%M%S)"
  mkdir -p "$log_dir"
  log_dir="$(realpath "$log_dir")"
  local qos_used="$log_dir/qos.xml"
  teleop_fill_qos "$qos" "$qos_used" "$peer" "$ds_addr" "$ds_port" "$tag" || return $?

  # Secured: each component gets the QoS file with its own identity's security properties.
  local -A qos_of=([mapper]="$qos_used" [glove]="$qos_used" [tracker]="$qos_used"
                   [hand-sim]="$qos_used" [hand-server]="$qos_used" [arm-server]="$qos_used")
  if [ -n "$secure" ]; then
    local id ids
    [ "$role" = operator ] && ids="mapper glove tracker" || ids="hand-server arm-server"
    for id in $ids; do
      # Two hosts: a base that discovers by multicast is secured with unicast discovery to
      # --peer, which it then needs (deploy/security/secure_qos.py; docs/security.md).
      python3 "$TELEOP_ROOT/deploy/security/secure_qos.py" --dir "$secure" --identity "$id" \
        --base "$qos_used" --out "$log_dir/qos-$id.xml" --need-peer ${peer:+--peer "$peer"} ||
        { echo "$tag: FAILED: --secure $secure" >&2; return 2; }
      qos_of[$id]="$log_dir/qos-$id.xml"
    done
  fi
  local -a names=() pids=()
  _teleop_start() {  # NAME COMMAND...: in the background, its log in log_dir
    local name="$1"
    shift
    # The discovery server keeps the normal scheduler: it is not on the samples' path.
    [ "$name" = discovery-server ] || set -- "${rt[@]}" "$@"
    echo "$name: $*" >>"$log_dir/commands.txt"
    "$@" >"$log_dir/$name.log" 2>&1 &
    names+=("$name")
    pids+=($!)
  }
  _teleop_stop_all() {  # stops in reverse start order; 1 if any did not exit 0
    local i rc failed=0 t sig
    for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
      sig=TERM
      # The discovery server shuts down cleanly on SIGINT only (SIGTERM kills it: 143).
      [ "${names[$i]}" != discovery-server ] || sig=INT
      kill -"$sig" "${pids[$i]}" 2>/dev/null || true
      for ((t = 0; t < 50; t++)); do kill -0 "${pids[$i]}" 2>/dev/null || break; sleep 0.1; done
      if kill -0 "${pids[$i]}" 2>/dev/null; then
        echo "$tag: FAILED: ${names[$i]} did not stop within 5 s of SIG$sig; killing it" >&2
        kill -KILL "${pids[$i]}" 2>/dev/null || true
      fi
      if wait "${pids[$i]}" 2>/dev/null; then rc=0; else rc=$?; fi
      if [ "$rc" -ne 0 ]; then
        echo "$tag: FAILED: ${names[$i]} exited with code $rc; its log ($log_dir/${names[$i]}.log):" >&2
        tail -n 20 "$log_dir/${names[$i]}.log" >&2
        failed=1
      fi
    done
    pids=()
    return "$failed"
  }

  local stop_requested=0
  trap 'stop_requested=1' INT TERM
  trap '_teleop_stop_all >/dev/null 2>&1 || true' EXIT
  echo "$tag: domain $domain, QoS $qos -> $qos_used${peer:+, peer $peer}${ds:+, discovery server $ds_addr:$ds_port}${secure:+, secured with $secure}${rt_priority:+, SCHED_FIFO $rt_priority}; logs in $log_dir"
  if [ "${#ds_cmd[@]}" -gt 0 ]; then
    _teleop_start discovery-server "${ds_cmd[@]}"
    sleep 0.5
  fi
  case "$role" in
    operator)
      _teleop_start mapper "$bin/teleop-mapper" --domain "$domain" --qos "${qos_of[mapper]}" --config "$mapping_config" --mapping "$mapping"
      _teleop_start glove "$bin/teleop-glove" --domain "$domain" --qos "${qos_of[glove]}" --config "$config_dir/glove.yaml" "${glove_extra[@]}"
      _teleop_start tracker "$bin/teleop-tracker" --domain "$domain" --qos "${qos_of[tracker]}" --config "$config_dir/tracker.yaml"
      ;;
    robot)
      # The hand first: the hand server reports FAULT until it hears the hand's heartbeat.
      if [ "$real_hand" != 1 ]; then
        _teleop_start hand-sim "$bin/teleop-hand-sim" --domain "$domain" --qos "${qos_of[hand-sim]}" --config "$config_dir/hand_sim.yaml" --hand "$hand"
      fi
      _teleop_start hand-server "$bin/teleop-hand-server" --domain "$domain" --qos "${qos_of[hand-server]}" --config "$config_dir/hand_server.yaml" --hand "$hand"
      _teleop_start arm-server "$bin/teleop-arm-server" --domain "$domain" --qos "${qos_of[arm-server]}" --config "$arm_config"
      ;;
  esac
  local i list=""
  for i in "${!names[@]}"; do list+=" ${names[$i]} (pid ${pids[$i]})"; done
  echo "$tag: running$list"
  [ "$duration" = 0 ] || echo "$tag: stopping after $duration s"

  # Supervise: a component that exits while the role runs fails the role at once.
  local start_ns end_ns=0 died=""
  start_ns=$(date +%s%N)
  [ "$duration" = 0 ] || end_ns=$(( start_ns + $(awk -v d="$duration" 'BEGIN { printf "%d", d * 1000 }') * 1000000 ))  # mawk's %d stops at 2^31
  while [ "$stop_requested" = 0 ]; do
    for i in "${!pids[@]}"; do
      kill -0 "${pids[$i]}" 2>/dev/null || { died="$i"; break; }
    done
    if [ -n "$died" ]; then
      sleep 0.3  # a Ctrl-C reaches the components too: let our own trap run first
      [ "$stop_requested" = 0 ] || { died=""; break; }
      local rc
      if wait "${pids[$died]}"; then rc=0; else rc=$?; fi
      echo "$tag: FAILED: ${names[$died]} exited while the $role ran, with code $rc; its log ($log_dir/${names[$died]}.log):" >&2
      tail -n 20 "$log_dir/${names[$died]}.log" >&2
      unset "pids[$died]" "names[$died]"
      pids=("${pids[@]}")
      names=("${names[@]}")
      _teleop_stop_all || true
      trap - INT TERM EXIT
      echo "$tag: FAILED; logs in $log_dir" >&2
      return 1
    fi
    if [ "$end_ns" -gt 0 ] && [ "$(date +%s%N)" -ge "$end_ns" ]; then break; fi
    sleep 0.2
  done
  echo "$tag: stopping"
  local failed=0
  _teleop_stop_all || failed=1
  trap - INT TERM EXIT
  if [ "$failed" -ne 0 ]; then echo "$tag: FAILED; logs in $log_dir" >&2; return 1; fi
  echo "$tag: stopped cleanly; logs in $log_dir"
}

# --- deploy/demo.sh ------------------------------------------------------------------------
# teleop_demo_profile FILE: one line "NAME COUNT UNITS MODES BACKEND" of a hand profile file
# (docs/hands.md): its name, joint count, units, modes joined by '|' and its hardware
# backend (can when it has no hardware: section); "-" (or a count of 0) for what it did not find. Reads the profile's plain layout (one key a
# line, a list in [ ] possibly over lines); the hand server reads it properly at start.
teleop_demo_profile() {
  awk '
    { sub(/#.*/, "") }
    collecting { list = list " " $0; if ($0 ~ /\]/) collecting = 0; next }
    /^[a-z_]+:/ {
      key = $1; sub(/:$/, "", key); val = $0; sub(/^[a-z_]+:[ \t]*/, "", val); sub(/[ \t]+$/, "", val)
      section = key
      if (key == "joints") { list = val; collecting = (val ~ /\[/ && val !~ /\]/) }
      else top[key] = val
      next
    }
    section == "hardware" && /^[ \t]+backend:/ { b = $0; sub(/^[ \t]+backend:[ \t]*/, "", b); backend = b }
    END {
      gsub(/[\[\] \t]/, "", list); n = list == "" ? 0 : split(list, j, ",")
      m = top["modes"]; gsub(/[\[\] \t]/, "", m); gsub(/,/, "|", m)
      gsub(/[ \t]/, "", backend)
      # "-" for a value not found, so that the fields stay in place
      printf "%s %d %s %s %s\n", top["name"] == "" ? "-" : top["name"], n, top["units"] == "" ? "-" : top["units"],
             m == "" ? "-" : m, backend == "" ? "can" : backend
    }' "$1"
}

# teleop_demo_mapping_takes MAPPING: "COUNT UNITS MODES" of the hand commands MAPPING makes
# (paper 1's: the SAH's 13 joints in rad; paper 2's: the ADAPT's 12 motors).
teleop_demo_mapping_takes() {
  case "$1" in
    joint) echo "13 rad joint" ;;
    fuzzy|hybrid) echo "13 rad joint|pose" ;;
    gesture) echo "12 motor gesture" ;;
    direct) echo "12 motor direct" ;;
  esac
}

# teleop_demo_cause RUN_DIR NAME RC: one line "COMPONENT: REASON" naming why the demo failed,
# from the logs in RUN_DIR, when NAME exited with code RC. The monitor's exit 3 (a topic that
# did not flow) is traced to the component that publishes the topic, and its reason read from
# that component's log: the first error, else the last refusal (samples or commands it
# rejected), else the first warning.
teleop_demo_cause() {
  local dir="$1" name="$2" rc="$3" topic="" who line="" totals=""
  local -a chain=("$name")
  if [ "$name" = monitor ] && [ "$rc" = 3 ]; then
    topic=$(grep -o 'no samples with latency on [^ ]*' "$dir/monitor.log" | head -n 1 | sed 's/.* on //')
    case "$topic" in  # the topic's publisher, then what feeds it
      teleop/glove) chain=(glove xr headset) ;;
      teleop/wrist) chain=(tracker xr headset) ;;
      teleop/hand/command) chain=(mapper glove xr headset) ;;
      teleop/arm/command) chain=(mapper tracker xr headset) ;;
      teleop/hand/state) chain=(hand-server hand-sim dynamixel-sim ros2-control-hand mapper) ;;
      teleop/arm/state) chain=(arm-server ros2-control-arm mapper) ;;
    esac
  fi
  for who in "${chain[@]}"; do
    local log="$dir/$who.log"
    [ -f "$log" ] || continue
    if [ "$who" = headset ]; then  # the page driver: one JSON object a line, a Python traceback's last line
      line=$(grep -o '"\(failed\|not_run\)": "[^"]*"' "$log" | tail -n 1 | sed 's/^"[a-z_]*": "//; s/"$//' || true)
      [ -n "$line" ] || [ "$rc" = 0 ] || line=$(grep . "$log" | tail -n 1 || true)
      [ -n "$line" ] && break
      continue
    fi
    line=$(grep -m 1 '\] error: ' "$log" | sed 's/^\[[^]]*\] error: //' || true)
    [ -n "$line" ] || line=$(grep -E '\] warning: .*(rejected|refused)' "$log" | tail -n 1 | sed 's/^\[[^]]*\] warning: //' || true)
    [ -n "$line" ] || line=$(grep -m 1 '\] warning: ' "$log" | sed 's/^\[[^]]*\] warning: //' || true)
    [ -n "$line" ] && break
  done
  if [ -z "$line" ]; then
    who="${chain[0]}"
    if [ "$rc" -gt 128 ] 2>/dev/null; then line="killed by signal $((rc - 128)) (SIG$(kill -l $((rc - 128)) 2>/dev/null || echo '?')); its log names no error"
    else line="exited with code $rc; its log names no error"; fi
  fi
  # The component's own totals, when it says how much it refused.
  case "$who" in
    mapper) totals=$(grep -o 'mapped [0-9]* glove samples.*rejected [0-9]* glove and [0-9]* wrist samples' "$dir/$who.log" | tail -n 1 |
                     sed -E 's/^mapped ([0-9]+) glove samples.* and ([0-9]+) wrist samples; rejected ([0-9]+) glove and ([0-9]+) wrist samples/mapped \1 glove and \2 wrist samples, rejected \3 glove and \4 wrist samples/' || true) ;;
    hand-server) totals=$(grep -oE 'sent [0-9]+ commands \([0-9]+ rejected' "$dir/$who.log" | tail -n 1 | sed 's/ (/, /' || true) ;;
    arm-server) totals=$(grep -oE 'received [0-9]+ commands \([0-9]+ refused\)' "$dir/$who.log" | tail -n 1 | tr -d '()' || true) ;;
  esac
  echo "$who: ${totals:+$totals; }$line${topic:+ (so nothing with latency on $topic)}"
}

# teleop_demo_list FILE KEY: the values of the list KEY ("KEY: [a, b, ...]", possibly over
# lines, at any indentation) in a YAML file of the project's plain layout, comma separated.
teleop_demo_list() {
  awk -v k="$2" '
    { sub(/#.*/, "") }
    collecting { list = list " " $0; if ($0 ~ /\]/) { collecting = 0; done = 1 } ; next }
    !done && $0 ~ "^[ \t]*" k ":[ \t]*\\[" {
      list = $0; sub("^[ \t]*" k ":[ \t]*", "", list)
      if (list ~ /\]/) done = 1; else collecting = 1
    }
    END { gsub(/[\[\] \t]/, "", list); print list }' "$1"
}

# teleop_demo_without_hardware FILE: FILE without its hardware: section (to stdout).
teleop_demo_without_hardware() {
  awk '/^hardware:/ { skip = 1; next } skip && /^[a-z_]+:/ { skip = 0 } !skip' "$1"
}

#!/usr/bin/env bash
# Runs clang-tidy (Debian 12's clang-tidy-14) on the product code with the checks .clang-tidy
# names, warnings as errors: every translation unit under common/ and components/ in the build
# tree's compile_commands.json (not tests, not the code fastddsgen generates into the build
# tree), and the findings in their headers under common/ and components/.
#   deploy/tidy.sh [--build-dir DIR] [--jobs N] [--since REF] [FILE...]
#     --build-dir DIR  the tree whose compile_commands.json is read (default build/, the normal
#                      tree; configured like deploy/test.sh's when it does not exist); only its
#                      generated headers are built, not the tree
#     --jobs N         clang-tidy processes at once (default: the number of cores)
#     --since REF      only the sources changed since git REF (committed or not), and the
#                      sources that include a header changed since then
#     FILE...          only these sources
# Prints each finding once as FILE:LINE: CHECK, then the wall and CPU time taken; exit 1 when
# there is any finding, 2 on bad usage. The log of each file is in DIR/tidy/.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

build="$TELEOP_ROOT/build"
jobs="$(nproc)"
since=""
only=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build="$(realpath -m "${2:?--build-dir needs a folder}")"; shift 2 ;;
    --jobs) jobs="${2:?--jobs needs a number}"; shift 2 ;;
    --since) since="${2:?--since needs a git ref}"; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "tidy.sh: unknown option $1" >&2; exit 2 ;;
    *) only+=("$(realpath -m "$1")"); shift ;;
  esac
done
case "$jobs" in ''|*[!0-9]*|0) echo "tidy.sh: --jobs needs a whole number >= 1, got '$jobs'" >&2; exit 2 ;; esac

tidy="$(command -v clang-tidy-14 || true)"
if [ -z "$tidy" ]; then
  echo "tidy.sh: clang-tidy-14 missing; run deploy/setup.sh (Debian package clang-tidy-14)" >&2
  exit 2
fi

if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$TELEOP_ROOT" -B "$build" -G Ninja -DTELEOP_WERROR=ON >/dev/null
fi
# The sources include the headers fastddsgen generates into the tree: build those only.
mapfile -t generated < <(ninja -C "$build" -t targets all |
  awk -F: -v b="$build/" '$1 ~ /\.(h|hpp)$/ && index($1, b) == 1 {print $1}')
if [ ${#generated[@]} -gt 0 ]; then
  ninja -C "$build" "${generated[@]}" >/dev/null
fi

# The product's translation units, from the compile database.
mapfile -t sources < <(python3 - "$build/compile_commands.json" "$TELEOP_ROOT" <<'PY'
import json, os, sys
db, root = sys.argv[1], sys.argv[2]
seen = set()
for entry in json.load(open(db)):
    path = os.path.normpath(os.path.join(entry["directory"], entry["file"]))
    rel = os.path.relpath(path, root)
    if rel.split(os.sep)[0] in ("common", "components") and path not in seen:
        seen.add(path)
        print(path)
PY
)

if [ ${#only[@]} -gt 0 ]; then
  keep=()
  for f in "${only[@]}"; do
    if printf '%s\n' "${sources[@]}" | grep -qxF "$f"; then keep+=("$f")
    else echo "tidy.sh: $f is no product source of $build/compile_commands.json" >&2; exit 2; fi
  done
  sources=("${keep[@]}")
fi

if [ -n "$since" ]; then
  git -C "$TELEOP_ROOT" rev-parse --verify -q "$since^{commit}" >/dev/null ||
    { echo "tidy.sh: --since: '$since' is no git commit" >&2; exit 2; }
  mapfile -t changed < <({ git -C "$TELEOP_ROOT" diff --name-only "$since" -- common components
                           git -C "$TELEOP_ROOT" ls-files --others --exclude-standard -- common components; } |
                         sort -u)
  keep=()
  headers=()
  for f in "${changed[@]}"; do
    case "$f" in *.hpp|*.h) headers+=("$(basename "$f")") ;; esac
  done
  for s in "${sources[@]}"; do
    rel="${s#"$TELEOP_ROOT"/}"
    if printf '%s\n' "${changed[@]}" | grep -qxF "$rel"; then keep+=("$s"); continue; fi
    for h in "${headers[@]}"; do
      # A source that includes a changed header (directly, by its name): checked again.
      if grep -q "#include [<\"].*/$h[>\"]" "$s"; then keep+=("$s"); break; fi
    done
  done
  sources=("${keep[@]}")
fi

logs="$build/tidy"
rm -rf "$logs"
mkdir -p "$logs"
echo "tidy.sh: clang-tidy-14 on ${#sources[@]} product sources, $jobs at once"
if [ ${#sources[@]} -eq 0 ]; then echo "tidy.sh: nothing to check"; exit 0; fi

start=$(date +%s.%N)
times_before=$(awk '{print $14 + $15 + $16 + $17}' /proc/$$/stat)
export tidy build logs TELEOP_ROOT
status=0
# Headers are reported only under common/ and components/; -Wno-unknown-warning-option: the
# compile database holds GCC's flags.
printf '%s\0' "${sources[@]}" | xargs -0 -n 1 -P "$jobs" bash -c '
  f="$1"
  log="$logs/$(echo "${f#"$TELEOP_ROOT"/}" | tr / _).log"
  "$tidy" -p "$build" --quiet --warnings-as-errors="*" \
    --header-filter="^$TELEOP_ROOT/(common|components)/" \
    --extra-arg=-Wno-unknown-warning-option "$f" >"$log" 2>&1 || { echo "$f" >>"$logs/failed"; }
' _ || status=$?
end=$(date +%s.%N)
# CPU time of the clang-tidy processes: this shell's children, in clock ticks.
ticks=$(awk '{print $14 + $15 + $16 + $17}' /proc/$$/stat)
hz=$(getconf CLK_TCK)

findings=$(cat "$logs"/*.log | grep -E '^/.*:[0-9]+:[0-9]+: (warning|error): .*\[[a-z0-9.,-]+\]$' |
  sed -E "s|^$TELEOP_ROOT/||; s|^([^:]+:[0-9]+):[0-9]+: (warning\|error): .*\[([^]]+)\]$|\1: \3|; s|,-warnings-as-errors$||" |
  sort -u || true)
if [ -n "$findings" ]; then
  echo "$findings"
fi
n=$(printf '%s' "$findings" | grep -c . || true)
printf 'tidy.sh: %d findings in %d sources; %.0f s wall, %.0f s CPU (%s jobs)\n' "$n" "${#sources[@]}" \
  "$(echo "$end - $start" | bc)" "$(echo "($ticks - $times_before) / $hz" | bc -l)" "$jobs"
if [ -f "$logs/failed" ] && [ "$n" -eq 0 ]; then
  echo "tidy.sh: clang-tidy failed without a finding on:" >&2
  sed 's/^/  /' "$logs/failed" >&2
  echo "  (the logs: $logs/)" >&2
  exit 1
fi
[ "$n" -eq 0 ] && [ "$status" -eq 0 ]

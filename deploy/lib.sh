# Shared by the deploy scripts. Source it; it defines TELEOP_ROOT and helpers.
TELEOP_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

# teleop_build DIR [cmake args...]: configures (first time) and builds DIR.
teleop_build() {
  local dir="$1"
  shift
  if [ ! -f "$dir/build.ninja" ]; then
    cmake -S "$TELEOP_ROOT" -B "$dir" -G Ninja "$@"
  fi
  cmake --build "$dir"
}

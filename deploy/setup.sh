#!/usr/bin/env bash
# Installs what teleop-dds needs to build and run, from Debian 12 packages. Idempotent:
# installs only what is missing. Run as root (or with sudo).
#   deploy/setup.sh            everything: build, tests, benchmarks, the two-host and VM tests
#   deploy/setup.sh --runtime  only what building and running the pipeline needs (deploy/demo.sh)
set -euo pipefail

RUNTIME=(
  g++ cmake ninja-build pkg-config mold     # toolchain (mold: the fast linker CMake picks up)
  libfastrtps-dev fastddsgen fastdds-tools  # Fast DDS 2.9 and its IDL generator
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libsvm-dev                                # paper 2: SVM training (reference predictor)
  libfcl-dev                                # teleop::hand_geometry: collision checks of the hand models (FCL)
  libevdev-dev                              # teleop-tracker --deadman: the kernel's key names
  libopencv-core-dev libopencv-imgproc-dev libopencv-videoio-dev  # teleop-tracker --source camera: the band, V4L2 and video files
  libboost-dev                              # teleop-monitor --http: the web view's server (Boost.Beast, header-only; docs/webview.md)
  libjs-chart.js libjs-three                # teleop-monitor --http: the web view's charts and its arm in 3-D (three.js)
  procps bc python3 openssl                 # the deploy scripts; DDS Security certificates
  gnuplot-nox                               # deploy/demo.sh: its plots beside report.json (skipped without)
)
PACKAGES=(
  g++ cmake ninja-build pkg-config mold     # toolchain (mold: the fast linker CMake picks up)
  libfastrtps-dev fastddsgen fastdds-tools  # Fast DDS 2.9 and its IDL generator
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev  # tests and benchmarks
  libsvm-dev gnuplot-nox                    # paper 2: SVM training (reference predictor), teleop-eval plot
  libfcl-dev                                # teleop::hand_geometry: collision checks of the hand models (FCL)
  libevdev-dev                              # teleop-tracker --deadman: the kernel's key names
  libopencv-core-dev libopencv-imgproc-dev libopencv-videoio-dev  # teleop-tracker --source camera: the band, V4L2 and video files
  libboost-dev                              # teleop-monitor --http: the web view's server (Boost.Beast, header-only; docs/webview.md)
  libjs-chart.js libjs-three                # teleop-monitor --http: the web view's charts and its arm in 3-D (three.js)
  chromium chromium-driver python3-selenium  # tests/browser: the web view in headless Chromium
  procps bc python3 iproute2                # used by the scripts and the two-host test
  nftables                                  # tests/netns: a lossy link (random drops) for the repair test
  cyclonedds-tools gnuplot-nox              # deploy/bench.sh: ddsperf (the outside DDS peer), PNG plots
  openssl                                   # DDS Security certificates (deploy/security/)
  cyclonedds-dev                            # tests/ros2: a Cyclone DDS reader of the ROS 2 mode (docs/ros2.md)
  clang-14 libclang-rt-14-dev llvm-14       # deploy/fuzz.sh: libFuzzer and the sanitizer runtimes, llvm-symbolizer
  clang-tidy-14                             # deploy/tidy.sh: the checks .clang-tidy names, on the product code
  qemu-system-x86 busybox-static cpio xz-utils zstd can-utils gcc  # vcan tests in a VM (tests/vcan)
)

case "${1:-}" in
  --runtime) PACKAGES=("${RUNTIME[@]}") ;;
  "") ;;
  -h|--help) sed -n '2,5p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  *) echo "setup: unknown option '$1' (expected --runtime or nothing)" >&2; exit 2 ;;
esac

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
elif [ "$(id -u)" -ne 0 ]; then
  echo "setup: missing packages: ${missing[*]}; run as root or: sudo apt-get install ${missing[*]}" >&2
  exit 1
else
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# tests/mcap: the MCAP project's own reader (@mcap/core) and Foxglove's IDL decoder, npm
# packages pinned by tests/mcap/package-lock.json, for the test that reads teleop-record's
# MCAP files (docs/foxglove.md). Debian's nodejs and npm only when no node or npm is on PATH.
if [ "${1:-}" != "--runtime" ]; then
  if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
    if [ "$(id -u)" -ne 0 ]; then
      echo "setup: node or npm missing; run as root or: sudo apt-get install nodejs npm" >&2
      exit 1
    fi
    echo "setup: installing nodejs npm"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -q
    apt-get install -y -q --no-install-recommends nodejs npm
  fi
  mcap_dir="$(cd "$(dirname "$0")/../tests/mcap" && pwd)"
  if [ ! -f "$mcap_dir/node_modules/.package-lock.json" ] ||
     [ "$mcap_dir/package-lock.json" -nt "$mcap_dir/node_modules/.package-lock.json" ]; then
    echo "setup: npm ci in tests/mcap"
    (cd "$mcap_dir" && npm ci --no-audit --no-fund) ||
      echo "setup: npm ci failed in tests/mcap: the MCAP reader test will be SKIPPED" >&2
  fi
  # tests/xr: Meta's WebXR emulation runtime (iwer), pinned by tests/xr/package-lock.json, for
  # the test that drives teleop-xr's page in headless Chromium as an emulated Quest 3 (docs/xr.md).
  xr_dir="$(cd "$(dirname "$0")/../tests/xr" && pwd)"
  if [ ! -f "$xr_dir/node_modules/.package-lock.json" ] ||
     [ "$xr_dir/package-lock.json" -nt "$xr_dir/node_modules/.package-lock.json" ]; then
    echo "setup: npm ci in tests/xr"
    (cd "$xr_dir" && npm ci --no-audit --no-fund) ||
      echo "setup: npm ci failed in tests/xr: the headset browser tests will be SKIPPED" >&2
  fi
fi

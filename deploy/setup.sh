#!/usr/bin/env bash
# Installs what teleop-dds needs to build and run, from Debian 12 packages. Idempotent:
# installs only what is missing. Run as root (or with sudo).
set -euo pipefail

PACKAGES=(
  g++ cmake ninja-build pkg-config          # toolchain
  libfastrtps-dev fastddsgen fastdds-tools  # Fast DDS 2.9 and its IDL generator
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev  # tests and benchmarks
  libsvm-dev gnuplot-nox                    # paper 2: SVM training (reference predictor), teleop-eval plot
  procps bc python3 iproute2                # used by the scripts and the two-host test
  cyclonedds-tools gnuplot-nox              # deploy/bench.sh: ddsperf (the outside DDS peer), PNG plots
  openssl                                   # DDS Security certificates (deploy/security/)
  clang-14 libclang-rt-14-dev llvm-14       # deploy/fuzz.sh: libFuzzer and the sanitizer runtimes, llvm-symbolizer
  qemu-system-x86 busybox-static cpio xz-utils zstd can-utils gcc  # vcan tests in a VM (tests/vcan)
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "setup: missing packages: ${missing[*]}; run as root or: sudo apt-get install ${missing[*]}" >&2
  exit 1
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"

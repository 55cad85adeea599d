#!/usr/bin/env bash
# Installs every Debian package korevo needs to build and test, on Debian 12.
# Idempotent: packages already present are left alone. Runs as root or via sudo.
set -euo pipefail

packages=(
  # host build
  build-essential cmake ninja-build pkg-config
  # cross build for the KoreBot (XScale PXA255, ARMv5TE, soft float) and its emulator
  g++-arm-linux-gnueabi binutils-arm-linux-gnueabi qemu-user
  # fuzzing: clang 14 with libFuzzer and the sanitizer runtimes
  clang-14 libclang-rt-14-dev
  # tests and benchmarks (file: the deployment test checks the binary is static)
  googletest libgtest-dev libgmock-dev libbenchmark-dev file
  # independent oracles for the image primitives, and image files
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  # the one configuration library (header-only, shared by desktop and robot)
  libtomlplusplus-dev
  # command lines
  libcli11-dev
  # desktop geometry (the simulated world)
  libeigen3-dev libosmesa6-dev libopencv-videoio-dev nlohmann-json3-dev gnuplot-nox openmpi-bin libopenmpi-dev libv4l-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

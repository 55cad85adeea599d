#!/usr/bin/env bash
# Installs every Debian package korevo needs to build and test, on Debian 12.
# Idempotent: packages already present are left alone. Runs as root or via sudo.
#
# usage: scripts/install-deps.sh          everything the test command needs
#        scripts/install-deps.sh --host   only the host build of `korevo` (scripts/evolve.sh):
#                                         no cross toolchain, emulator, clang or armel libraries
set -euo pipefail

host_only=false
[ "${1:-}" = "--host" ] && host_only=true

# The host build: the desktop command, its libraries, and what its
# configure step looks for (GoogleTest and Google Benchmark are found even
# when only `korevo` is built).
packages=(
  build-essential cmake ninja-build pkg-config
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  # drawing (top views) and the kernels' independent oracles; image files (PNG) and animations (GIF)
  libopencv-core-dev libopencv-imgproc-dev libpng-dev libgif-dev
  # the one configuration library (header-only, shared by desktop and robot)
  libtomlplusplus-dev
  # command lines
  libcli11-dev
  # desktop geometry (the simulated world)
  libeigen3-dev libosmesa6-dev nlohmann-json3-dev gnuplot-nox openmpi-bin libopenmpi-dev libv4l-dev
  # HIL message authentication (the host's side; the robot's is below)
  libsodium-dev
)
if ! $host_only; then
  packages+=(
    # cross build for the KoreBot (XScale PXA255, ARMv5TE, soft float) and its emulator
    g++-arm-linux-gnueabi binutils-arm-linux-gnueabi qemu-user
    # fuzzing: clang 14 with libFuzzer and the sanitizer runtimes
    clang-14 libclang-rt-14-dev
    # the style check (.clang-format, scripts/format.sh)
    clang-format
    # the deployment test checks the binary is static
    file
  )
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive

# The robot program links libsodium statically: Debian's armel package is
# downloaded and unpacked under $armel_root, not installed, so no armel
# runtime (whose libc6 would have to match the host's to the revision) is
# needed. CMake finds it there (KOREVO_ARMEL_ROOT).
armel_root=/opt/korevo/armel
armel_packages=(libsodium-dev)
if ! $host_only && [ ! -f "$armel_root/usr/lib/arm-linux-gnueabi/libsodium.a" ]; then
  echo "install-deps: unpacking ${armel_packages[*]} (armel) into $armel_root"
  if ! dpkg --print-foreign-architectures | grep -qx armel; then
    $SUDO dpkg --add-architecture armel
  fi
  $SUDO apt-get update -qq
  download=$(mktemp -d)
  chmod 777 "$download"  # apt's sandbox user writes the download
  (cd "$download" && apt-get download -qq "${armel_packages[@]/%/:armel}")
  $SUDO mkdir -p "$armel_root"
  for deb in "$download"/*.deb; do $SUDO dpkg-deb -x "$deb" "$armel_root"; done
  rm -rf "$download"
fi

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

echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

#!/usr/bin/env bash
# The project's test command (README, CI): installs what is missing, then
# builds and tests every preset: the XScale cross build (tests under
# qemu-arm -cpu pxa255), the host build (with the host-versus-ARM comparisons),
# the sanitizer build, and the loader's fuzz target for a bounded time.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)

bash scripts/install-deps.sh

# Each step's wall time is printed, so that the budget (15 minutes on two
# cores) can be kept by looking where it goes.
start=$SECONDS
run_preset() {
  local preset=$1 t0=$SECONDS
  echo "=== $preset: configure and build"
  cmake --preset "$preset"
  cmake --build --preset "$preset" -j "$jobs"
  local t1=$SECONDS
  echo "=== $preset: test"
  ctest --preset "$preset" -j "$jobs"
  echo "=== $preset: built in $((t1 - t0)) s, tested in $((SECONDS - t1)) s"
}

# The XScale build comes first: the host tests compare their results with it.
run_preset xscale
run_preset host
run_preset host-asan
run_preset fuzz
echo "=== all presets built and tested in $((SECONDS - start)) s"

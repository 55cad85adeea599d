#!/usr/bin/env bash
# The project's test command (README, CI): installs what is missing, then
# builds and tests every preset: the XScale cross build (tests under
# qemu-arm -cpu pxa255), the host build (with the host-versus-ARM comparisons),
# the sanitizer build, and the fuzz targets for a bounded time.
#
# A preset's tests run while the next preset builds: a build's configure and
# link steps and a test run's last long tests each leave a core idle, and
# the two together keep both busy. Each test run's output is printed when it
# ends; the command fails if any build or test run does.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)

bash scripts/install-deps.sh

# Each step's wall time is printed, so that the budget (15 minutes on two
# cores) can be kept by looking where it goes.
start=$SECONDS
build_preset() {
  local preset=$1 t0=$SECONDS
  echo "=== $preset: configure and build"
  cmake --preset "$preset"
  cmake --build --preset "$preset" -j "$jobs"
  echo "=== $preset: built in $((SECONDS - t0)) s"
}

# ctest in the background, its output and its own time into the build folder.
test_pid='' test_preset=''
start_tests() {
  local preset=$1
  shift
  test_preset=$preset
  echo "=== $preset: testing beside what follows"
  (
    t0=$SECONDS rc=0
    ctest --preset "$preset" "$@" > "build/$preset/test-all.log" 2>&1 &
    ctest_pid=$!
    trap 'kill "$ctest_pid" 2> /dev/null; exit 143' TERM
    wait "$ctest_pid" || rc=$?
    echo "$((SECONDS - t0))" > "build/$preset/test-all.seconds"
    exit "$rc"
  ) &
  test_pid=$!
}
finish_tests() {
  [ -n "$test_pid" ] || return 0
  local rc=0
  wait "$test_pid" || rc=$?
  echo "=== $test_preset: test output"
  cat "build/$test_preset/test-all.log"
  echo "=== $test_preset: tested in $(cat "build/$test_preset/test-all.seconds") s"
  test_pid=''
  [ "$rc" -eq 0 ] || { echo "=== $test_preset: tests failed"; exit "$rc"; }
}
# A failed build leaves no test run behind.
trap '[ -z "$test_pid" ] || kill "$test_pid" 2> /dev/null || true' EXIT

# The XScale build comes first: the host tests compare their results with it.
build_preset xscale
start_tests xscale -j "$jobs"
build_preset host
finish_tests
start_tests host -j "$jobs"
build_preset host-asan
finish_tests
start_tests host-asan -j "$jobs"
build_preset fuzz
finish_tests
# Each fuzz target runs for a fixed time (KOREVO_FUZZ_SECONDS): all at once,
# they share the cores for that time instead of queueing for them.
start_tests fuzz -j "$(ctest --preset fuzz -N | sed -n 's/^Total Tests: //p')"
finish_tests
echo "=== all presets built and tested in $((SECONDS - start)) s"

#!/usr/bin/env bash
# Builds the speed baseline (the commit `baseline` below: the tree before
# the speed work and the world files) beside this tree, runs the benchmarks
# both binaries share on the same pinned workload (the search world and the
# reference controller as the baseline had them, bench/workload/), one
# binary after the other in one run, and prints the medians and their ratios
# (also into docs/benchmarks/baseline.txt, for docs/benchmarks.md). The
# planar camera's pinned frames are timed against one more tree: the one its
# goal was set on (`camera_goal`).
# usage: scripts/bench-baseline.sh [REPETITIONS]   (default 5, at least 2)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
baseline=fed8a27     # the speed baseline
camera_goal=691b86d  # the tree the planar camera's goal (half its frame time) was set on
reps=${1:-5}
[ "$reps" -ge 2 ] || reps=2  # medians need at least two repetitions
jobs=$(nproc 2>/dev/null || echo 2)

# build_reference COMMIT NAME FILE...: a measuring copy of COMMIT's tree in
# build/NAME-src (a worktree) with FILEs added to its korevo-bench (they are
# written against the interfaces that tree shares with this one), built in
# build/NAME.
build_reference() {
  local commit=$1 name=$2 file
  shift 2
  git cat-file -e "$commit^{commit}" 2>/dev/null || { echo "bench-baseline: commit $commit is not in this clone"; exit 1; }
  local tree=$root/build/$name-src
  [ -d "$tree" ] || git worktree add --detach "$tree" "$commit" > /dev/null
  for file in "$@"; do
    cp "$root/$file" "$tree/bench/"
    file=$(basename "$file")
    grep -q "$file" "$tree/bench/CMakeLists.txt" ||
      sed -i "s/bench_simulation.cpp/bench_simulation.cpp $file/" "$tree/bench/CMakeLists.txt"
  done
  cmake -S "$tree" -B "$root/build/$name" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O3 -g -DNDEBUG" > /dev/null
  cmake --build "$root/build/$name" --target korevo-bench -j "$jobs" > /dev/null
}
build_reference "$baseline" baseline bench/baseline/bench_late_programs.cpp bench/bench_camera_pinned.cpp
build_reference "$camera_goal" camera-goal bench/bench_camera_pinned.cpp
cmake --preset host > /dev/null
cmake --build --preset host --target korevo-bench -j "$jobs" > /dev/null

# The benchmarks of the pinned workload that exist in both binaries.
# The camera's in a run of its own: Google Benchmark's CSV wants the same
# counters in every row, and it has none.
filter='run20s/reference|run20s/oracle-physics-only|scenario/setup|run20s/late-programs'
out=$root/build/bench-baseline
mkdir -p "$out"
# The CPUs of a virtual machine need not run at one speed (compare
# `taskset -c 0` and `taskset -c 1` on one benchmark), and a process keeps
# the speed of the CPU it runs on: every benchmark runs on the last CPU, so
# that both trees meet the same one.
cpu=$(($(nproc) - 1))
run_bench() {  # BINARY FILTER CSV
  taskset -c "$cpu" "$root/build/$1/bench/korevo-bench" --benchmark_filter="$2" --benchmark_repetitions="$reps" \
    --benchmark_report_aggregates_only=true --benchmark_format=csv > "$out/$3.csv" 2> /dev/null
}
run_bench baseline "$filter" baseline
run_bench host "$filter" host
# The camera in five processes of each binary, taken in turn, and the
# median of their medians: a process's frame time varied most between
# processes (by up to 45%, before the pinning above).
for binary in baseline camera-goal host; do : > "$out/camera-$binary.csv"; done
for _ in 1 2 3 4 5; do
  for binary in baseline camera-goal host; do
    run_bench "$binary" camera/planar-pinned camera-once
    cat "$out/camera-once.csv" >> "$out/camera-$binary.csv"
  done
done
# The pinned camera's median of medians in two CSV files, as a row of the
# table below, only for the same frames (the digest in its label).
same_frames_ratio() {
  awk -F, '
    function median(a, k,   i, j, t) {
      for (i = 2; i <= k; i++) for (j = i; j > 1 && a[j - 1] > a[j]; j--) { t = a[j]; a[j] = a[j - 1]; a[j - 1] = t }
      return k % 2 ? a[(k + 1) / 2] : (a[k / 2] + a[k / 2 + 1]) / 2
    }
    $1 ~ /planar-pinned_median/ && FNR == NR { b[++nb] = $3; bl = $8; unit = $5 }
    $1 ~ /planar-pinned_median/ && FNR != NR { n[++nn] = $3; nl = $8 }
    END { if (!(nb > 0 && nn > 0)) { print "camera/planar-pinned, not measured"; exit }
          if (bl != nl) { print "camera/planar-pinned, not the same frames: " bl " against " nl; exit }
          mb = median(b, nb); mn = median(n, nn)
          printf "camera/planar-pinned, %.0f %s, %.0f %s, %.2fx\n", mb, unit, mn, unit, mb / mn }
  ' "$1" "$2"
}
{
  echo "benchmark, baseline median, new median, speed-up (median real time; this machine, one run)"
  awk -F, '
    FNR == 1 { next }
    $1 ~ /_median"?$/ { name = $1; gsub(/"/, "", name); sub(/_median$/, "", name)
                         if (FNR == NR) { b[name] = $3; bf[name] = $11 } else { n[name] = $3; nf[name] = $11 }
                         unit[name] = $5 }
    END { for (k in b) if (k in n) {
            same = (bf[k] == nf[k]) ? "" : "  (frames a run differ: " bf[k] " against " nf[k] ": not the same workload)"
            printf "%s, %.3f %s, %.3f %s, %.2fx%s\n", k, b[k], unit[k], n[k], unit[k], b[k] / n[k], same } }
  ' "$out/baseline.csv" "$out/host.csv" | sort
  same_frames_ratio "$out/camera-baseline.csv" "$out/camera-host.csv"
  # The late generation: the late programs with this tree's defaults (the
  # levers on, late-programs/1) against the baseline (no levers, late-programs/0).
  awk -F, '
    $1 ~ /late-programs\/0_median/ && FNR == NR { b = $3 }
    $1 ~ /late-programs\/1_median/ && FNR != NR { n = $3 }
    END { if (b > 0 && n > 0) printf "late generation: %.2fx faster than the baseline\n", b / n
          else print "late generation: not measured (a late-programs benchmark is missing)" }
  ' "$out/baseline.csv" "$out/host.csv"
  # The camera's frame against the tree its goal was set on (goal: 2x).
  same_frames_ratio "$out/camera-camera-goal.csv" "$out/camera-host.csv" |
    sed 's/^camera\/planar-pinned, \([^,]*\), \([^,]*\), \(.*x\)$/planar camera: \3 faster a frame than where its goal was set (\1 against \2)/'
} | tee docs/benchmarks/baseline.txt  # for docs/benchmarks.md (scripts/benchmarks-page.sh)

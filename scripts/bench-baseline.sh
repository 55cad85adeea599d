#!/usr/bin/env bash
# Builds the speed baseline (the commit `baseline` below: the tree before
# the speed work and the world files) beside this tree, runs the benchmarks
# both binaries share on the same pinned workload (the search world and the
# reference controller as the baseline had them, bench/workload/), one
# binary after the other in one run, and prints the medians and their ratios
# (also into docs/benchmarks/baseline.txt, for docs/benchmarks.md).
# usage: scripts/bench-baseline.sh [REPETITIONS]   (default 5, at least 2)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
baseline=fed8a27
reps=${1:-5}
[ "$reps" -ge 2 ] || reps=2  # medians need at least two repetitions
jobs=$(nproc 2>/dev/null || echo 2)

git cat-file -e "$baseline^{commit}" 2>/dev/null || { echo "bench-baseline: commit $baseline is not in this clone"; exit 1; }
tree=$root/build/baseline-src
if [ ! -d "$tree" ]; then git worktree add --detach "$tree" "$baseline" > /dev/null; fi
# The late-programs benchmark, written against the baseline's interfaces,
# goes into the baseline's benchmark binary (the worktree is a measuring copy).
cp "$root/bench/baseline/bench_late_programs.cpp" "$tree/bench/"
grep -q bench_late_programs.cpp "$tree/bench/CMakeLists.txt" ||
  sed -i 's/bench_simulation.cpp)/bench_simulation.cpp bench_late_programs.cpp)/' "$tree/bench/CMakeLists.txt"
cmake -S "$tree" -B "$root/build/baseline" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O3 -g -DNDEBUG" > /dev/null
cmake --build "$root/build/baseline" --target korevo-bench -j "$jobs" > /dev/null
cmake --preset host > /dev/null
cmake --build --preset host --target korevo-bench -j "$jobs" > /dev/null

# The benchmarks of the pinned workload that exist in both binaries.
filter='run20s/reference|run20s/oracle-physics-only|scenario/setup|run20s/late-programs'
out=$root/build/bench-baseline
mkdir -p "$out"
for binary in baseline host; do
  "$root/build/$binary/bench/korevo-bench" --benchmark_filter="$filter" --benchmark_repetitions="$reps" \
    --benchmark_report_aggregates_only=true --benchmark_format=csv > "$out/$binary.csv" 2> /dev/null
done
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
  # The late generation: the late programs with this tree's defaults (the
  # levers on, late-programs/1) against the baseline (no levers, late-programs/0).
  awk -F, '
    $1 ~ /late-programs\/0_median/ && FNR == NR { b = $3 }
    $1 ~ /late-programs\/1_median/ && FNR != NR { n = $3 }
    END { if (b > 0 && n > 0) printf "late generation: %.2fx faster than the baseline\n", b / n
          else print "late generation: not measured (a late-programs benchmark is missing)" }
  ' "$out/baseline.csv" "$out/host.csv"
} | tee docs/benchmarks/baseline.txt  # for docs/benchmarks.md (scripts/benchmarks-page.sh)

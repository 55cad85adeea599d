#!/usr/bin/env bash
# Writes docs/benchmarks.md from one benchmark run's committed outputs in
# docs/benchmarks/: korevo-bench.csv and korevo-bench-runs.csv (Google
# Benchmark, medians of 5 repetitions, one thread; the 20 s runs apart), arm-kernels.md (scripts/kernel-instructions.sh:
# instructions and modelled cycles under qemu-arm -cpu pxa255),
# test-command.txt (the lines scripts/test-all.sh prints of its presets'
# times, on a fresh clone), profile-late-generation.txt and
# profile-main-job.txt (scripts/profile.sh) and machine.txt (where they were
# measured).
#
# usage: scripts/benchmarks-page.sh            the page from the committed outputs
#        scripts/benchmarks-page.sh --check    fail when the page differs from them (the test command)
#        scripts/benchmarks-page.sh --run      measure again (about 5 minutes; nothing else
#                                              should run), then write the page
#        scripts/benchmarks-page.sh --test-command LOG   take the presets' times from a
#                                              test-all.sh log, then write the page
set -euo pipefail
cd "$(dirname "$0")/.."
out=docs/benchmarks

measure() {
  cmake --preset host > /dev/null
  cmake --build --preset host --target korevo-bench > /dev/null
  {
    echo "cpu: $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n 1)"
    echo "cores: $(nproc)"
    echo "compiler: $(c++ --version | head -n 1)"
  } > "$out/machine.txt"
  # Two invocations: the CSV reporter wants one set of counters a run, and
  # only the 20 s runs have theirs.
  local flags=(--benchmark_repetitions=5 --benchmark_report_aggregates_only=true --benchmark_min_time=0.2
               --benchmark_format=csv)
  # On the last CPU, as scripts/bench-baseline.sh: a virtual machine's CPUs
  # need not run at one speed.
  local cpu=$(($(nproc) - 1))
  taskset -c "$cpu" build/host/bench/korevo-bench "${flags[@]}" --benchmark_filter='-^run20s/' 2> /dev/null |
    grep -E '^name,|_median"' > "$out/korevo-bench.csv"
  taskset -c "$cpu" build/host/bench/korevo-bench "${flags[@]}" --benchmark_filter='^run20s/' 2> /dev/null |
    grep -E '^name,|_median"' > "$out/korevo-bench-runs.csv"
  bash scripts/kernel-instructions.sh > "$out/arm-kernels.md"
}

# The median real time of benchmark NAME in microseconds ("" when absent).
us() {
  awk -F, -v n="\"$1_median\"" '$1 == n {
    t = $3; u = $5
    if (u == "ns") t /= 1000; else if (u == "ms") t *= 1000; else if (u == "s") t *= 1e6
    printf (t >= 1000 ? "%.0f" : "%.3g"), t }' "$out/korevo-bench.csv" "$out/korevo-bench-runs.csv"
}
# A user counter of NAME's median row, by its column's name.
counter() {
  awk -F, -v n="\"$1_median\"" -v c="\"$2\"" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) col = i }
    $1 == n && col { printf "%.0f", $col }' "$out/korevo-bench-runs.csv"
}
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (a > 0 && b > 0) printf "%.2f", a / b }'; }

kernels_table() {
  echo "| primitive | mask | korevo (us) | OpenCV (us) | korevo / OpenCV |"
  echo "|---|---|---|---|---|"
  local p side k o
  for p in MAX MIN MEAN MEDIAN STDV CONV; do
    for side in 3 5 7; do
      k=$(us "$p/korevo/$side") o=$(us "$p/opencv/$side")
      echo "| $p | ${side}x$side | $k | $o | $(ratio "$k" "$o") |"
    done
  done
  for p in ADD.MM SUB.MM MUL.MM DIV.MM THRESH MMEAN EXTRACT; do
    k=$(us "$p/korevo") o=$(us "$p/opencv")
    echo "| $p | | $k | $o | $(ratio "$k" "$o") |"
  done
  k=$(us "CoGH/korevo") o=$(us "CoG/opencv-moments")
  echo "| CoGH | | $k | $o (moments) | $(ratio "$k" "$o") |"
  echo
  echo "korevo's own routes, no OpenCV counterpart:"
  echo
  echo "| benchmark | korevo (us) |"
  echo "|---|---|"
  for p in CoGV/korevo DIV.MM/korevo-large-quotients DIV.MS/korevo DIV.SM/korevo MUL.MS/korevo MUL.MS/korevo-fraction; do
    echo "| \`$p\` | $(us "$p") |"
  done
}

runs_table() {
  echo "| benchmark | median (ms) | simulated seconds a second (one thread) | frames a run |"
  echo "|---|---|---|---|"
  local b
  for b in run20s/reference run20s/reference-unshared run20s/oracle-physics-only run20s/generated-20 \
    run20s/late-programs/0 run20s/late-programs/1 run20s/improved-programs/0 run20s/improved-programs/1; do
    local t
    t=$(us "$b")
    [ -n "$t" ] || continue
    echo "| \`$b\` | $(awk -v t="$t" 'BEGIN { printf "%.3g", t / 1000 }') | $(counter "$b" realtime_factor) | $(counter "$b" frames_per_run) |"
  done
}

camera_table() {
  echo "| benchmark | median (us) |"
  echo "|---|---|"
  local b
  for b in camera/planar camera/planar-portable camera/osmesa camera/noise scenario/setup programs/korevo-200-random; do
    local t
    t=$(awk -F, -v n="\"$b" 'index($1, n) == 1 { print $1 }' "$out/korevo-bench.csv" | head -n 1 | tr -d '"' |
      sed 's/_median$//')
    [ -n "$t" ] || continue
    echo "| \`$t\` | $(us "$t") |"
  done
}

# The two profiles side by side, rank by rank (scripts/profile.sh).
profile_table() {
  echo "| rank | pinned late generation: function | share | the main job: function | share |"
  echo "|---|---|---|---|---|"
  paste -d '\t' "$out/profile-late-generation.txt" "$out/profile-main-job.txt" |
    awk -F'\t' '{ printf "| %d | `%s` | %s | `%s` | %s |\n", NR, $2, $1, $4, $3 }'
}

# Issue goals, each with the committed figure that answers it ("not
# measured" where the file that would is absent).
goals_table() {
  local late reference main cores
  late=$(sed -n 's/^late generation: \([0-9.]*x\).*/\1/p' "$out/baseline.txt" 2> /dev/null || true)
  reference=$(awk -F', ' '$1 == "run20s/reference" { print $4 }' "$out/baseline.txt" 2> /dev/null || true)
  main=$(sed -n 's/^complete-runs-stop true: wall \([0-9]*\) s.*/\1 s/p' "$out/main-job.txt" 2> /dev/null || true)
  cores=$(sed -n 's/^complete-runs-stop true: .*, \([0-9.]*\) cores$/\1/p' "$out/main-job.txt" 2> /dev/null || true)
  echo "| what | goal | measured |"
  echo "|---|---|---|"
  echo "| the pinned late generation against the baseline (\`scripts/bench-baseline.sh\`) | 6x or more, results identical | ${late:-not measured} |"
  echo "| a 20 s run of the pinned reference against the baseline (the same script) | 3x or more | ${reference:-not measured} |"
  local over="" p side r
  for p in MAX MIN MEAN MEDIAN STDV CONV; do
    for side in 3 5 7; do
      r=$(ratio "$(us "$p/korevo/$side")" "$(us "$p/opencv/$side")")
      awk -v r="$r" 'BEGIN { exit !(r > 2) }' && over="$over${over:+, }$p ${side}x$side ${r}x"
    done
  done
  for p in ADD.MM SUB.MM MUL.MM DIV.MM THRESH MMEAN EXTRACT; do
    r=$(ratio "$(us "$p/korevo")" "$(us "$p/opencv")")
    awk -v r="$r" 'BEGIN { exit !(r > 2) }' && over="$over${over:+, }$p ${r}x"
  done
  echo "| every primitive against OpenCV (the table below) | within 2x of OpenCV's time | ${over:-all within 2x}${over:+ the time of OpenCV; the others within 2x} |"
  local off
  off=$(sed -n 's/^complete-runs-stop false: wall \([0-9]*\) s.*/\1 s/p' "$out/main-job.txt" 2> /dev/null || true)
  echo "| the README's main job, 10 generations on 2 cores (\`scripts/bench-main-job.sh\`) | 60% of its time before the speed work | ${main:-not measured}${off:+ (without the complete-runs lever: $off)}; against the tree before the speed work: not measurable side by side (that tree reads neither the main job's configuration nor world files) |"
  local camera
  camera=$(sed -n 's/^planar camera: \([0-9.]*x\) faster a frame than where its goal was set (\(.*\))$/\1 (\2)/p' \
    "$out/baseline.txt" 2> /dev/null || true)
  echo "| the planar camera's frame, pinned frames, against the tree its goal was set on (\`scripts/bench-baseline.sh\`) | 2x or more | ${camera:-not measured} |"
  echo "| CPU use of the main job on 2 threads (the same script) | 1.9 cores or more | ${cores:-not measured} |"
  echo "| the test command on a fresh clone, 2 cores (below) | 10 minutes or less | $(sed -n 's/^=== all presets built and tested in \([0-9]*\) s$/\1 s/p' "$out/test-command.txt") |"
}

page() {
  cat <<'EOF'
# Benchmarks

Figures from one run of each measurement, written into this page by
`scripts/benchmarks-page.sh` from the files in `docs/benchmarks/` (the test
command fails when the page differs from them). Times are medians of five
repetitions on one thread, pinned to the machine's last CPU (a virtual
machine's CPUs can differ in speed by a third); compare figures within a
table, measured side by side in one run, not across runs: shared machines
drift. Measure again with
`scripts/benchmarks-page.sh --run` (about five minutes, nothing else running).

EOF
  echo "## Against the goals"
  echo
  goals_table
  echo
  echo "Measured on:"
  echo
  sed 's/^/    /' "$out/machine.txt"
  echo
  echo "## The primitives against OpenCV"
  echo
  echo "One 160x120 frame, the camera-like test frame (\`build/host/bench/korevo-bench --benchmark_filter='/(korevo|opencv)'\`)."
  echo
  kernels_table
  echo
  echo "## Whole runs"
  echo
  echo "A 20 s run of the simulated robot in the pinned workload (bench/workload/: the search world, the reference"
  echo "controller and the cost profile as the speed baseline had them), one thread; \`/0\` and \`/1\`: the shared-subtree"
  echo "lever off and on. \`scripts/bench-baseline.sh\` sets the same benchmarks beside the baseline's binary."
  echo
  runs_table
  echo
  echo "## The cameras and the evaluator"
  echo
  camera_table
  echo
  if [ -f "$out/profile-late-generation.txt" ] && [ -f "$out/profile-main-job.txt" ]; then
    echo "## Where the time goes"
    echo
    echo "The ten functions with the largest shares of the samples (\`perf record\`, \`scripts/profile.sh\`) in the pinned"
    echo "late generation (\`run20s/late-programs/1\`, one thread) and in the README's main job's late generations as a"
    echo "user runs them (its seed-5 run from before restarts resumed for three more generations on every core): the order to attack them in."
    echo
    profile_table
    echo
  fi
  if [ -f "$out/main-job.txt" ]; then
    echo "## The main job"
    echo
    echo "The README's main job twice (\`scripts/bench-main-job.sh\`), one run after the other: with every exact lever"
    echo "on, as a user runs it, and with the complete-runs lever off; the populations are the same."
    echo
    sed 's/^/    /' "$out/main-job.txt"
    echo
  fi
  echo "## The robot's kernels on the XScale"
  echo
  echo "ARM instructions and modelled XScale cycles a pixel at 160x120 under \`qemu-arm -cpu pxa255\`, beside what the"
  echo "committed profile charges (\`scripts/kernel-instructions.sh\`; counts, not times: the same on any machine)."
  echo
  cat "$out/arm-kernels.md"
  echo
  echo "## The test command's time"
  echo
  echo "\`scripts/test-all.sh\` on a fresh clone (its packages installed already), 2 cores, as it prints each"
  echo "preset's times (a preset's tests run beside the next preset's build; the budget: 15 minutes):"
  echo
  sed 's/^/    /' "$out/test-command.txt"
}

case "${1:-}" in
  --run) measure ;;
  --test-command)
    grep -E '^=== .*(built in|tested in|all presets)' "${2:?a test-all.sh log}" > "$out/test-command.txt"
    ;;
  --check)
    if ! diff -u docs/benchmarks.md <(page) > /tmp/benchmarks-page.diff; then
      echo "docs/benchmarks.md differs from docs/benchmarks/ (scripts/benchmarks-page.sh rewrites it):"
      head -30 /tmp/benchmarks-page.diff
      exit 1
    fi
    echo "benchmarks page: as docs/benchmarks/ gives it"
    exit 0
    ;;
  "") ;;
  *)
    echo "usage: scripts/benchmarks-page.sh [--check | --run | --test-command LOG]" >&2
    exit 2
    ;;
esac
page > docs/benchmarks.md
echo "wrote docs/benchmarks.md"

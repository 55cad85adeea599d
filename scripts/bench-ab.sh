#!/usr/bin/env bash
# Two korevo-bench binaries side by side: both run at the same time, each
# pinned to one core, then again with the cores swapped, so that both meet
# the same neighbours on a shared machine (one after the other, a virtual
# machine's speed can drift by 2x within minutes). Prints each benchmark's median for
# both placements and the ratios old / new.
# usage: scripts/bench-ab.sh OLD_BENCH NEW_BENCH FILTER [REPETITIONS]   (default 3)
# e.g.   scripts/bench-ab.sh /tmp/old/korevo-bench build/host/bench/korevo-bench 'CoGH|run20s/reference$'
set -euo pipefail
[ $# -ge 3 ] || { sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
old=$1 new=$2 filter=$3 reps=${4:-3}
for b in "$old" "$new"; do [ -x "$b" ] || { echo "bench-ab: $b is not an executable"; exit 1; }; done
[ "$(nproc)" -ge 2 ] || { echo "bench-ab: needs two cores"; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
medians() {  # binary core file
  taskset -c "$2" "$1" --benchmark_filter="$filter" --benchmark_repetitions="$reps" \
    --benchmark_report_aggregates_only=true --benchmark_format=csv 2> /dev/null |
    awk -F, '$1 ~ /_median"?$/ { n = $1; gsub(/"/, "", n); sub(/_median$/, "", n); print n, $3, $5 }' > "$3"
}
medians "$old" 0 "$out/old0" & medians "$new" 1 "$out/new1"; wait
medians "$old" 1 "$out/old1" & medians "$new" 0 "$out/new0"; wait
echo "benchmark: old (core 0, core 1) | new (core 1, core 0) | old / new"
paste -d' ' "$out/old0" "$out/old1" "$out/new1" "$out/new0" |
  awk '{ printf "%s: %s %s %s | %s %s | %.2fx %.2fx\n", $1, $2, $5, $3, $8, $11, $2 / $8, $5 / $11 }'

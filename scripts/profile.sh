#!/usr/bin/env bash
# Where the evaluation's time goes: `perf record` on the pinned late
# generation (korevo-bench run20s/late-programs/1, one thread) and on the
# README's main job's late generations as a user runs them (its committed
# seed-5 run from before restarts, docs/results/main-hall-seed5, resumed
# for three more generations of the same population on every core), and
# the ten functions with the largest shares of each,
# written to docs/benchmarks/profile-late-generation.txt and
# profile-main-job.txt for docs/benchmarks.md (scripts/benchmarks-page.sh).
# Shares, not times: they hold on a busy machine too. About 3 minutes.
#
# usage: scripts/profile.sh    (installs linux-perf when perf is missing)
set -euo pipefail
cd "$(dirname "$0")/.."
out=docs/benchmarks
command -v perf > /dev/null || DEBIAN_FRONTEND=noninteractive apt-get install -y -q linux-perf > /dev/null
[ -f build/host/build.ninja ] || cmake --preset host > /dev/null
cmake --build --preset host --target korevo korevo-bench > /dev/null
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

# The top ten symbols of a recording as "share<TAB>function", names shorn of
# the namespaces, anonymous namespaces, clones and arguments (sed, not
# head, takes the ten: head would end the pipe early and fail it).
top_ten() {
  perf report -i "$1" --no-children --sort symbol --stdio -q 2> /dev/null |
    awk '$1 ~ /%$/ { share = $1; $1 = ""; $2 = ""; sub(/^ +/, ""); sub(/ +-? +-? *$/, ""); print share "\t" $0 }' |
    sed -E 's/korevo::|\(anonymous namespace\)::| \[clone [^]]*\]//g; s/\(.*\)( const)?$//' | sed -n '1,10p'
}

perf record -q -o "$scratch/late.data" build/host/bench/korevo-bench \
  --benchmark_filter='^run20s/late-programs/1$' --benchmark_min_time=5 > /dev/null 2>&1
top_ten "$scratch/late.data" > "$out/profile-late-generation.txt"

# The main job's late generations: its committed seed-5 run (10 generations)
# carried on for three more, as a user's --resume would.
cp -r docs/results/main-hall-seed5 "$scratch/main-job"
rm -f "$scratch/main-job/.lock"
perf record -q -F 499 -o "$scratch/main.data" build/host/tools/korevo evolve --resume "$scratch/main-job" \
  --generations 13 --no-assess > /dev/null 2>&1
top_ten "$scratch/main.data" > "$out/profile-main-job.txt"
echo "wrote $out/profile-late-generation.txt and $out/profile-main-job.txt"

#!/usr/bin/env bash
# The README's main job (configs/improved.toml, 10 generations, every core,
# no final assessment) twice, one after the other: with this tree's exact
# levers on, as a user runs it, and with the complete-runs lever off
# (--complete-runs-stop false). The two checkpoints must hold the same
# populations; their wall and CPU times, and the CPU use (CPU seconds over
# wall seconds), go to docs/benchmarks/main-job.txt for docs/benchmarks.md.
# About 10 to 20 minutes; nothing else should run.
#
# usage: scripts/bench-main-job.sh [SEED]   (default 1)
set -euo pipefail
cd "$(dirname "$0")/.."
seed=${1:-1}
[ -f build/host/build.ninja ] || cmake --preset host > /dev/null
cmake --build --preset host --target korevo > /dev/null
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

for lever in true false; do
  /usr/bin/time -f "%e %U %S" -o "$scratch/$lever.time" build/host/tools/korevo evolve --config configs/improved.toml \
    --generations 10 --seed "$seed" --no-assess --complete-runs-stop "$lever" --out "$scratch/$lever" > /dev/null
done
population() { grep -v -e '"wall_s"' -e '"checksum"' "$1/checkpoint.json"; }
if ! cmp -s <(population "$scratch/true") <(population "$scratch/false"); then
  echo "bench-main-job: the lever changed the population: it is not exact" >&2
  exit 1
fi
{
  echo "seed $seed, $(nproc) cores, the same populations with the lever on and off"
  for lever in true false; do
    read -r wall user sys < "$scratch/$lever.time"
    awk -v l="$lever" -v w="$wall" -v u="$user" -v s="$sys" 'BEGIN {
      printf "complete-runs-stop %s: wall %.0f s, CPU %.0f s, %.2f cores\n", l, w, u + s, (u + s) / w }'
  done
} | tee docs/benchmarks/main-job.txt

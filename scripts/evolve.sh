#!/usr/bin/env bash
# The README's main job as one command, on a fresh Debian 12 as on a machine
# that has run it before: installs the packages the host build needs that
# are missing (scripts/install-deps.sh --host: nothing when all are
# present; no cross toolchain, emulator or clang), configures and
# builds the desktop command when it is missing or older than the sources
# (only `korevo`, not the tests), then evolves.
#
# usage: scripts/evolve.sh [korevo evolve options]
#   the main job: --config configs/improved.toml --generations 10 --out runs/quick,
#   each unless given (--resume runs/quick --generations 21 carries it to the
#   configuration's full budget)
#   e.g. scripts/evolve.sh --seed 2 --out runs/seed2   (the main job on seed 2)
#        scripts/evolve.sh --config configs/paper.toml --generations 50 --out runs/paper
#        scripts/evolve.sh --resume runs/quick
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh --host
[ -f build/host/build.ninja ] || cmake --preset host
cmake --build --preset host --target korevo -j "$(nproc 2>/dev/null || echo 2)"

# The main job's settings, each unless the command line gives its own:
# options add to the main job (--seed 2 is the main job on seed 2), and
# --resume continues a run with the settings it started with.
has() {
  local flag=$1 a
  shift
  for a in "$@"; do [ "$a" = "$flag" ] || [[ $a == "$flag="* ]] && return 0; done
  return 1
}
if ! has --resume "$@"; then
  has --config "$@" || set -- --config configs/improved.toml "$@"
  has --generations "$@" || set -- --generations 10 "$@"
  has --out "$@" || set -- --out runs/quick "$@"
fi
exec build/host/tools/korevo evolve "$@"

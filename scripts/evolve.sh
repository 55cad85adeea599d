#!/usr/bin/env bash
# The README's main job as one command, on a fresh Debian 12 as on a machine
# that has run it before: installs the packages the host build needs that
# are missing (scripts/install-deps.sh --host: nothing when all are
# present; no cross toolchain, emulator or clang), configures and
# builds the desktop command when it is missing or older than the sources
# (only `korevo`, not the tests), then evolves.
#
# usage: scripts/evolve.sh [korevo evolve options]
#   no options: --config configs/improved.toml --generations 10 --out runs/quick
#   (the main job; --resume runs/quick --generations 20 carries it to the
#   configuration's full budget)
#   e.g. scripts/evolve.sh --config configs/paper.toml --out runs/paper
#        scripts/evolve.sh --resume runs/quick
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh --host
[ -f build/host/build.ninja ] || cmake --preset host
cmake --build --preset host --target korevo -j "$(nproc 2>/dev/null || echo 2)"

if [ $# -eq 0 ]; then set -- --config configs/improved.toml --generations 10 --out runs/quick; fi
exec build/host/tools/korevo evolve "$@"

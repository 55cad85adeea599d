#!/usr/bin/env bash
# Regenerates the shipped cost profile, profiles/pxa255-estimated.toml, from the
# instructions the ARM build executes under qemu-arm -cpu pxa255 (about a
# minute on a 2-core machine), and its table, docs/profile-estimate.md.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset host > /dev/null
cmake --build --preset host --target korevo-estimate-profile
cmake --preset xscale > /dev/null
cmake --build --preset xscale --target korevo-cost-harness
build/host/tools/korevo-estimate-profile \
  --harness build/xscale/tools/korevo-cost-harness \
  --out profiles/pxa255-estimated.toml \
  --report docs/profile-estimate.md

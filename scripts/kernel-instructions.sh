#!/usr/bin/env bash
# The robot's kernels as the speed goals measure them: ARM instructions and modelled
# XScale cycles a pixel for each costly matrix primitive at 160x120, counted
# under qemu-arm -cpu pxa255 on the camera-like frame and on a THRESH output
# of it (0 and 255), beside what the committed profile charges
# (korevo-estimate-profile --measure). About a minute on 2 cores.
#   scripts/kernel-instructions.sh [PROFILE]
set -euo pipefail
cd "$(dirname "$0")/.."
profile=${1:-profiles/pxa255-estimated.toml}
cmake --preset host > /dev/null
cmake --build --preset host --target korevo-estimate-profile > /dev/null
cmake --preset xscale > /dev/null
cmake --build --preset xscale --target korevo-cost-harness > /dev/null
estimate=build/host/tools/korevo-estimate-profile
harness=build/xscale/tools/korevo-cost-harness
mask7="[$(seq -s ' ' -16 16) $(seq -s ' ' -7 7) 0]"  # 49 coefficients

row() {  # name, the primitive applied to X
  local name=$1 expr=$2 line
  printf '| %s |' "$name"
  for input in IMAGE "(THRESH IMAGE 100)"; do
    local base="(ROOT (MMEAN $input) 0)"
    line=$("$estimate" --harness "$harness" --measure "(ROOT (MMEAN ${expr//X/$input}) 0)" --baseline "$base" \
      --profile "$profile")
    # "... (N a pixel), M modelled cycles (C a pixel)" then "charged by ...: ... (P a pixel), R times ..."
    local insn cyc ratio
    insn=$(sed -n '1s/.*instructions (\([0-9.]*\) a pixel).*/\1/p' <<< "$line")
    cyc=$(sed -n '1s/.*modelled cycles (\([0-9.]*\) a pixel).*/\1/p' <<< "$line")
    ratio=$(sed -n '2s/.*, \([0-9.]*\) times the modelled cycles/\1/p' <<< "$line")
    printf ' %s | %s | %s |' "$insn" "$cyc" "$ratio"
  done
  printf '\n'
}

echo "| primitive | camera-like: instructions / pixel | modelled cycles / pixel | charged / modelled | THRESH output: instructions / pixel | modelled cycles / pixel | charged / modelled |"
echo "|---|---|---|---|---|---|---|"
row "MEDIAN 3x3" "(MEDIAN X 0)"
row "MEDIAN 5x5" "(MEDIAN X 0.4)"
row "MEDIAN 7x7" "(MEDIAN X 0.9)"
row "STDV 3x3" "(STDV X 0)"
row "STDV 5x5" "(STDV X 0.4)"
row "STDV 7x7" "(STDV X 0.9)"
row "CONV 3x3" "(CONV X [1 -2 3 -4 5 -6 7 -8 9])"
row "CONV 7x7" "(CONV X $mask7)"
row "DIV matrix / matrix" "(DIV IMAGE X)"

#!/usr/bin/env bash
# Deployment end to end: deploy into a temporary folder through the local
# transport, then run the deployed binary under qemu-arm from there.
# usage: deploy.sh SOURCE_DIR XSCALE_BUILD_DIR EMULATOR WORK_DIR
set -euo pipefail
src=$1 build=$2 emulator=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
"$src/scripts/deploy.sh" --no-build --build-dir "$build" --transport local --start-script \
  --program "$src/examples/reference-line-follower.kvp" "$work/robot" | tee "$work/deploy.txt"
for f in korevo-robot configs/korebot.toml profiles/pxa255-estimated.toml programs/reference-line-follower.kvp \
         korevo-start.sh; do
  [ -e "$work/robot/$f" ] || { echo "missing $f"; exit 1; }
done
file "$work/robot/korevo-robot" | grep -q "statically linked" || { echo "not static"; exit 1; }
file "$work/robot/korevo-robot" | grep -q "stripped" || { echo "not stripped"; exit 1; }
cd "$work/robot"
# shellcheck disable=SC2086
$emulator ./korevo-robot eval programs/reference-line-follower.kvp --image "$src/examples/line.pgm" > eval.txt
grep -q "^omega_radps" eval.txt
# shellcheck disable=SC2086
$emulator ./korevo-robot --version
# A bad program is refused before any device is touched.
printf ';; korevo-program 1\n(ROOT (BAD) 1)\n' > bad.kvp
# shellcheck disable=SC2086
if $emulator ./korevo-robot run bad.kvp 2> bad.txt; then echo "a bad program was run"; exit 1; fi
grep -q "bad.kvp:2:8: unknown primitive 'BAD'" bad.txt || { cat bad.txt; exit 1; }
# selftest reports what it finds (no camera or motors here) and says so in its status.
# shellcheck disable=SC2086
if $emulator ./korevo-robot selftest > selftest.txt; then echo "selftest found devices that are not here"; exit 1; fi
cat selftest.txt
grep -q "^clock       CLOCK_MONOTONIC resolution" selftest.txt
grep -q "^camera      FAILED: /dev/video0" selftest.txt
echo "deploy: ok"

#!/usr/bin/env bash
# `korevo eval` on the desktop and `korevo-robot eval` (host build, or the ARM
# build under qemu-arm) print the same text for every example program and test
# frame.
# usage: eval_agreement.sh KOREVO ROBOT EMULATOR FRAMES_TOOL SOURCE_DIR WORK_DIR
set -euo pipefail
korevo=$1 robot=$2 emulator=$3 frames_tool=$4 src=$5 work=$6
rm -rf "$work" && mkdir -p "$work"
"$frames_tool" "$work"
config="$src/configs/korebot.toml"
n=0
for program in "$src"/examples/*.kvp "$src"/tests/commands/programs/*.kvp; do
  for frame in "$work"/*.pgm "$work"/*.yuv; do
    "$korevo" eval "$program" --image "$frame" --config "$config" > "$work/desktop.txt"
    # shellcheck disable=SC2086
    $emulator "$robot" eval "$program" --image "$frame" --config "$config" > "$work/robot.txt"
    if ! cmp -s "$work/desktop.txt" "$work/robot.txt"; then
      echo "MISMATCH: $program on $frame"
      diff "$work/desktop.txt" "$work/robot.txt" || true
      exit 1
    fi
    n=$((n + 1))
  done
done
[ "$n" -gt 0 ] || { echo "no program was compared"; exit 1; }
# Without --config both read configs/korebot.toml from the working directory.
desktop_default=$(cd "$src" && "$korevo" eval examples/steer-to-dark.kvp --image examples/line.pgm)
# shellcheck disable=SC2086
robot_default=$(cd "$src" && $emulator "$robot" eval examples/steer-to-dark.kvp --image examples/line.pgm)
if [ "$desktop_default" != "$robot_default" ]; then
  echo "MISMATCH with the default configuration"
  diff <(echo "$desktop_default") <(echo "$robot_default") || true
  exit 1
fi
echo "eval agreement: $n program/frame pairs print identical text"

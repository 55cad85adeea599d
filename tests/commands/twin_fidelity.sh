#!/usr/bin/env bash
# Twin fidelity: 1000 random well-typed programs from the generator, on several
# frames, give bit-identical outputs (omega, V, cycles) on the desktop build and
# on the ARM build under qemu-arm -cpu pxa255.
# usage: twin_fidelity.sh KOREVO ROBOT EMULATOR FRAMES_TOOL SOURCE_DIR WORK_DIR
set -euo pipefail
korevo=$1 robot=$2 emulator=$3 frames_tool=$4 src=$5 work=$6
rm -rf "$work" && mkdir -p "$work"
"$frames_tool" "$work"
config="$src/configs/korebot.toml"
# Half without the state primitives, half with them: the frames run in order
# from zero registers, so a state program's outputs depend on the frames before.
"$korevo" generate --count 500 --seed 2026 --min-depth 2 --max-depth 6 --out "$work/programs.txt"
"$korevo" generate --count 500 --seed 2027 --min-depth 2 --max-depth 6 --state-registers 4 --last-outputs | grep -v '^;' >> "$work/programs.txt"
grep -q '(WRITE ' "$work/programs.txt" || { echo "no state primitive among the programs"; exit 1; }
grep -q "LASTOMEGA" "$work/programs.txt" && grep -q "LASTV" "$work/programs.txt" || { echo "no last output among the programs"; exit 1; }
images=()
for f in "$work"/*.pgm "$work"/*.yuv; do images+=(--image "$f"); done
"$korevo" eval --list "$work/programs.txt" "${images[@]}" --config "$config" > "$work/desktop.txt"
# shellcheck disable=SC2086
$emulator "$robot" eval --list "$work/programs.txt" "${images[@]}" --config "$config" > "$work/arm.txt"
lines=$(wc -l < "$work/desktop.txt")
[ "$lines" -eq $((1000 * ${#images[@]} / 2)) ] || { echo "expected $((1000 * ${#images[@]} / 2)) results, got $lines"; exit 1; }
if ! cmp -s "$work/desktop.txt" "$work/arm.txt"; then
  echo "MISMATCH between host and ARM results:"
  diff "$work/desktop.txt" "$work/arm.txt" | head -20
  exit 1
fi
echo "twin fidelity: $lines program/frame results bit-identical on x86-64 and ARM (qemu-arm -cpu pxa255)"

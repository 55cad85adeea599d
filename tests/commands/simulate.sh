#!/usr/bin/env bash
# `korevo simulate` end to end, as a user runs it: both cameras, the files it
# leaves (trajectory CSV, top view PNG, camera animation), the same numbers on a
# second run, and a clear refusal of a bad program before anything runs.
# usage: simulate.sh KOREVO SOURCE_DIR WORK_DIR
set -euo pipefail
korevo=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
cd "$src"
program=examples/reference-line-follower.kvp

"$korevo" simulate "$program" --runs 2 --seed 4 --out "$work/planar" --video > "$work/planar.txt"
cat "$work/planar.txt"
grep -q "^mean fitness" "$work/planar.txt"
for f in run-1.csv run-1.png run-1-camera.gif run-2.csv run-2.png; do
  [ -s "$work/planar/$f" ] || { echo "missing $f"; exit 1; }
done
[ "$(head -c 6 "$work/planar/run-1-camera.gif")" = GIF89a ] || { echo "run-1-camera.gif is not a GIF89a"; exit 1; }
[ "$(head -c 4 "$work/planar/run-1.png" | tail -c 3)" = PNG ] || { echo "run-1.png is not a PNG"; exit 1; }
# 20 s at 2 ms a physics step: 10000 trajectory rows and the header.
[ "$(wc -l < "$work/planar/run-1.csv")" -eq 10001 ] || { echo "unexpected trajectory length"; exit 1; }
head -1 "$work/planar/run-1.csv" | grep -q "^t_s,x_m,y_m,heading_rad,left_mps,right_mps,segment,distance_m$"

# Deterministic: the same command prints the same numbers.
"$korevo" simulate "$program" --runs 2 --seed 4 --out "$work/again" > "$work/again.txt"
diff <(grep -v "^wrote" "$work/planar.txt") <(grep -v "^wrote" "$work/again.txt")
cmp "$work/planar/run-1.csv" "$work/again/run-1.csv"

# The OSMesa camera, black background and fog, a shorter run.
"$korevo" simulate "$program" --runs 1 --seconds 5 --camera osmesa --background black --fog --noise \
  --out "$work/osmesa" > "$work/osmesa.txt"
grep -q "camera osmesa, background black, fog, noise" "$work/osmesa.txt"
[ -s "$work/osmesa/run-1.png" ]

# A malformed program is refused with the loader's message and nothing is written.
printf ';; korevo-program 1\n(ROOT (BAD 1) 2)\n' > "$work/bad.kvp"
if "$korevo" simulate "$work/bad.kvp" --out "$work/bad" 2> "$work/bad.txt"; then
  echo "a bad program was accepted"; exit 1
fi
grep -q "bad.kvp:2:8: unknown primitive 'BAD'" "$work/bad.txt" || { cat "$work/bad.txt"; exit 1; }
[ ! -e "$work/bad" ] || { echo "output written for a bad program"; exit 1; }
echo "simulate: ok"

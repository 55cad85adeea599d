#!/usr/bin/env bash
# Every end of every range the world reader accepts (docs/simulation.md,
# "World files") runs through `korevo assess` and `korevo simulate`, and the
# harshest through `korevo evolve`: what a world file may say, the code
# behind it must carry out, never abort. Just past an end, the reader refuses
# with the key named, before any run folder is made. With KOREVO_SANITIZED
# set (the sanitizer build), assess alone runs the harshest ends (the
# largest floor, the most spots, control points and segments, the widest
# ring and sweep, the farthest fog, the most noise) and evolve one (the most
# control points, a cheap one): the sanitizers look for memory and
# arithmetic errors, which these reach, in a third of the time.
# usage: world_ranges.sh KOREVO SOURCE_DIR WORK_DIR
set -euo pipefail
korevo=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
cd "$src"
program=examples/reference-line-follower.kvp

# One setting a line: the section, then key = value lines (\n-separated).
worlds=(
  "floor|size_m = 1.0
clamp_m_placeholder"
  "floor|size_m = 20.0"
  "floor|gray = 0"
  "floor|gray = 255"
  "spots|count = 0"
  "spots|count = 10000"
  "spots|radius_min_m = 0.001
radius_max_m = 0.001"
  "spots|radius_min_m = 0.5
radius_max_m = 0.5"
  "spots|gray_min = 0
gray_max = 0"
  "spots|gray_min = 255
gray_max = 255"
  "line|width_m = 0.002"
  "line|width_m = 0.5"
  "line|gray = 255"
  "line.search|control_points = 4
[line.paper]
control_points = 4"
  "line.paper|control_points = 64
[line.search]
control_points = 64"
  "line|weight_min = 0.001
weight_max = 0.001"
  "line|weight_min = 100.0
weight_max = 100.0"
  "line|segments = 10"
  "line|segments = 255"
  "line|segments = 10000"
  "line.search|radius_min_m = 0.1
radius_max_m = 0.1"
  "line.search|radius_min_m = 25.0
radius_max_m = 25.0"
  "line.search|sweep_min_deg = 0.001
sweep_max_deg = 0.001"
  "line.search|sweep_min_deg = 720.0
sweep_max_deg = 720.0"
  "line.paper|step_min_m = 0.011
step_max_m = 0.011"
  "line.paper|step_min_m = 10.0
step_max_m = 10.0"
  "line.paper|turn_max_deg = 0.0
start_heading_sd_deg = 0.0
start_offset_m = 0.0"
  "line.paper|turn_max_deg = 180.0
start_heading_sd_deg = 180.0
start_offset_m = 1.0"
  "line.paper|region_m = 0.001"
  "line.paper|region_m = 25.0"
  "start|sd_m = 0.0
clamp_m = 0.0"
  "start|sd_m = 10.0
clamp_m = 2.49"
  "background|gray_medium = 255
gray_black = 255"
  "fog|start_m = 0.0
end_m = 0.001"
  "fog|start_m = 99.0
end_m = 100.0"
  "camera|noise_sd = 64.0"
  "line.paper|back_control_points = 2"
  "line.paper|back_control_points = 64"
)

write_world() {  # FILE SECTION BODY
  local body=$3
  # A floor smaller than the default start region needs a smaller clamp.
  if [[ $body == *clamp_m_placeholder* ]]; then
    body=${body/clamp_m_placeholder/}
    printf 'format = "korevo-world 2"\n[start]\nclamp_m = 0.4\n[%s]\n%s\n' "$2" "$body" > "$1"
  else
    printf 'format = "korevo-world 2"\n[%s]\n%s\n' "$2" "$body" > "$1"
  fi
}

harshest=" 2 6 15 20 22 24 35 36 "
n=0 ran=0
for w in "${worlds[@]}"; do
  n=$((n + 1))
  [ -n "${KOREVO_SANITIZED:-}" ] && [[ $harshest != *" $n "* ]] && continue
  ran=$((ran + 1))
  section=${w%%|*} body=${w#*|}
  file="$work/world-$n.toml"
  write_world "$file" "$section" "$body"
  echo "--- world $n: [$section] $(echo "$body" | tr '\n' ' ')"
  "$korevo" assess "$program" --world "$file" --lines 1 --probe-lines 1 --seconds 0.5 --no-transfer --threads 1 \
    > "$work/assess-$n.txt" 2>&1 || { cat "$work/assess-$n.txt"; echo "assess failed on world $n"; exit 1; }
  grep -q "fog" "$work/assess-$n.txt" || { cat "$work/assess-$n.txt"; exit 1; }
  [ -n "${KOREVO_SANITIZED:-}" ] && continue
  # assess ran both scenarios; simulate (which also draws its files) the one the setting is of.
  scenario=paper
  [ "$section" = line.search ] && scenario=search
  "$korevo" simulate "$program" --world "$file" --scenario "$scenario" --runs 1 --seconds 0.5 \
    --out "$work/simulate-$n" > "$work/simulate-$n.txt" 2>&1 ||
    { cat "$work/simulate-$n.txt"; echo "simulate failed on world $n ($scenario)"; exit 1; }
done

# Evolution in the harshest worlds: the most segments, the largest floor,
# the most spots (without the final assessment: assess ran there above).
evolve_worlds=(2 6 20)
[ -n "${KOREVO_SANITIZED:-}" ] && evolve_worlds=(15)
for n in "${evolve_worlds[@]}"; do
  cat > "$work/evolve-$n.toml" <<EOF
format = "korevo-evolution 1"
[evolution]
seed = 3
population = 4
generations = 1
oversize_ratio = 2.0
[evaluation]
runs = 1
seconds = 1.0
validation_lines = 1
validation_candidates = 1
[world]
file = "world-$n.toml"
[robot]
description = "$src/configs/korebot.toml"
EOF
  "$korevo" evolve --config "$work/evolve-$n.toml" --out "$work/run-$n" --workers 1 --no-assess \
    > "$work/evolve-$n.txt" 2>&1 || { cat "$work/evolve-$n.txt"; echo "evolve failed in world $n"; exit 1; }
  [ -s "$work/run-$n/best.kvp" ] || { echo "no best.kvp in world $n"; exit 1; }
done

# Just past the ends: refused, naming the key, with nothing made.
past=(
  "line|segments = 9|line.segments: must be in [10, 10000] (it is 9)"
  "line.paper|control_points = 3|line.paper.control_points: must be in [4, 64] (a cubic NURBS) (it is 3)"
  "line.paper|back_control_points = 1|line.paper.back_control_points: must be 0 (off) or in [2, 64] (it is 1)"
  "line|segments = 10001|line.segments: must be in [10, 10000] (it is 10001)"
  "floor|size_m = 20.5|floor.size_m: must be in [1, 20]"
  "line.search|radius_min_m = 0.0|line.search: 0.1 <= radius_min_m"
  "spots|radius_max_m = 0.6|spots: 0 < radius_min_m <= radius_max_m <= 0.5"
)
for p in "${past[@]}"; do
  IFS='|' read -r section body expected <<< "$p"
  file="$work/past.toml"
  write_world "$file" "$section" "$body"
  for cmd in assess simulate; do
    if "$korevo" $cmd "$program" --world "$file" --out "$work/past-out" > "$work/past.txt" 2>&1; then
      echo "$cmd accepted [$section] $body"; exit 1
    fi
    grep -qF "$expected" "$work/past.txt" || { cat "$work/past.txt"; echo "expected: $expected"; exit 1; }
    grep -q "terminate\|Aborted" "$work/past.txt" && { cat "$work/past.txt"; exit 1; }
  done
  printf 'format = "korevo-evolution 1"\n[world]\nfile = "past.toml"\n[robot]\ndescription = "%s"\n' \
    "$src/configs/korebot.toml" > "$work/past-evolve.toml"
  if "$korevo" evolve --config "$work/past-evolve.toml" --out "$work/past-run" > "$work/past.txt" 2>&1; then
    echo "evolve accepted [$section] $body"; exit 1
  fi
  grep -qF "$expected" "$work/past.txt" || { cat "$work/past.txt"; exit 1; }
  [ ! -e "$work/past-run" ] || { echo "evolve made its folder for a refused world"; exit 1; }
  [ ! -e "$work/past-out" ] || { echo "a refused world left output"; exit 1; }
done
# The probe takes at least one line.
if "$korevo" assess "$program" --probe-lines 0 > "$work/probe.txt" 2>&1; then echo "--probe-lines 0 accepted"; exit 1; fi
grep -q -- "--probe-lines" "$work/probe.txt" || { cat "$work/probe.txt"; exit 1; }
echo "world ranges: $ran of the ${#worlds[@]} worlds at the ends of the ranges ran; just past them, refused: ok"

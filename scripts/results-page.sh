#!/usr/bin/env bash
# Writes docs/results.md from the committed run folders (docs/results/*):
# every figure is read from a run's assessment.txt, stats.csv and
# run-identity, none is typed by hand. --check compares the committed page
# with the one the folders give and fails when they differ (the test command
# runs it); --unused lists the run folders no table cites.
#
# usage: scripts/results-page.sh [--check | --unused]
set -euo pipefail
cd "$(dirname "$0")/.."
results=docs/results

# The tables: a title, what the runs answer, the command that reproduces a
# run (N: its seed), then the folders, one a row.
tables() {
  hand_table "Hand-written programs" \
    "The examples, assessed the same way: the reference controller (a centre of gravity of the lower image, with a search from the state primitives: a frame counter and the last omega), steering towards the dark side, and going straight (figure 7 of the paper). The oracle's raw fitness is the fraction of the line a 20 s run can visit at all." \
    "build/host/tools/korevo assess examples/NAME.kvp --no-transfer --out docs/results/hand-NAME/assessment.txt" \
    hand-reference-line-follower hand-steer-to-dark hand-go-straight
  table "The main job over seeds" \
    "The README's main job: 10 generations of \`configs/improved.toml\` in the paper scenario, where the line begins at the robot, and more (up to 20) while the best holds under 80% of the oracle on the validation lines or ignores the line (the adaptive budget)." \
    "scripts/evolve.sh --seed N --out runs/main-seedN" \
    main-seed1 main-seed2 main-seed3 main-seed4 main-seed5
  table "The main job with a fixed budget" \
    "The same ten generations without the adaptive budget (\`configs/improved.toml\` before it; each folder holds its configuration); seeds 1 to 3 on a slower machine than 4 and 5." \
    "build/host/tools/korevo evolve --config docs/results/DIR/config.toml --generations 10 --seed N --out runs/DIR" \
    improved10-seed1 improved10-seed2 improved10-seed3 improved10-seed4 improved10-seed5
  table "The improved configuration's full budget" \
    "20 generations (25 where a run was carried on with \`--resume DIR --generations 25\`) of the settings that became \`configs/improved.toml\`, over five seeds; each folder holds its configuration." \
    "build/host/tools/korevo evolve --config docs/results/DIR/config.toml --seed N --out runs/DIR" \
    improved20-keep-spread-seed1 improved20-keep-spread-seed2 improved20-keep-spread-seed3 \
    improved20-keep-spread-seed4 improved20-keep-spread-seed5 \
    improved20-spread-seed1 improved20-spread-seed3 improved20-spread-seed4 improved20-spread-seed5 \
    improved25-spread-seed3 improved25-spread-seed5
  table "Searching for the line" \
    "Evolution in the search scenario, where the robot starts away from the line: \`configs/improved-search.toml\` (the state primitives) and its variants without state (nostate) or with the last outputs (last), 10 or 20 generations." \
    "build/host/tools/korevo evolve --config docs/results/DIR/config.toml --seed N --out runs/DIR" \
    improved-search-seed1 improved-search-seed2 improved-search-nostate-seed1 improved-search-nostate-seed2 \
    improved-search-last-seed1 improved20-search-seed1
  table "The paper's evolution" \
    "\`configs/paper.toml\` (Table 1: 50 generations, decimation, 3 runs an individual) in the paper scenario. Figure 5 of the paper: the best a little over 0.70 and the population mean about 0.35, stalling after about 25 generations." \
    "build/host/tools/korevo evolve --config configs/paper.toml --seed N --out runs/paper-seedN" \
    paper-paperscenario-seed1 paper-paperscenario-seed2 paper-paperscenario-seed3
  table "The improved settings one at a time" \
    "10 generations of a smaller population (50), each variant one setting away from the full set: without branch-first crossover (nobranch), without lexicase selection (nolexicase), without the noise envelope (nonoise), with the paper's 3 runs an individual (paperruns)." \
    "build/host/tools/korevo evolve --config docs/results/DIR/config.toml --seed N --out runs/DIR" \
    abl-full-seed1 abl-full-seed2 abl-full-seed3 abl-nobranch-seed1 abl-nobranch-seed2 abl-nobranch-seed3 \
    abl-nolexicase-seed1 abl-nolexicase-seed2 abl-nolexicase-seed3 abl-nonoise-seed1 abl-nonoise-seed2 \
    abl-nonoise-seed3 abl-paperruns-seed1 abl-paperruns-seed2 abl-paperruns-seed3
  table "Other variants of 20 generations" \
    "Pilots of one setting each, 20 generations: no branch-first crossover (nobranch), a size limit of 14 (size14), sharper corners in training (sharp; sharp-both: with clean validation lines), the state primitives (state), the last outputs (last)." \
    "build/host/tools/korevo evolve --config docs/results/DIR/config.toml --seed N --out runs/DIR" \
    improved20-nobranch-seed1 improved20-nobranch-seed2 improved20-nobranch-seed3 improved20-nobranch-seed4 \
    improved20-nobranch-seed5 improved20-size14-seed1 improved20-size14-seed2 improved20-size14-seed3 \
    improved20-size14-seed4 improved20-size14-seed5 improved20-sharp-seed1 improved20-sharp-both-seed1 \
    improved20-state-seed1 improved20-last-seed1
}

# A share of the oracle from an assessment: SCENARIO STAGE COLUMN (5: share, 6: noisy).
share() { awk -v sc="$2" -v st="$3" -v col="$4" '$1 == sc && $2 == st { print ($col == "" ? "-" : $col) }' "$1"; }

# A table's heading: its title, what its runs answer, the command.
heading() {
  printf '## %s\n\n%s\n\n    %s\n\n' "$1" "$2" "$3"
}

table() {
  heading "$1" "$2" "$3"
  shift 3
  echo "| run | seed | gen. | wall | paper gray | paper black | paper black+fog | noisy black+fog | search gray | search black | search black+fog | omega | best, mean (last 10 gen.) |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  local dir
  for dir in "$@"; do
    local d=$results/$dir a=$results/$dir/assessment.txt s=$results/$dir/stats.csv
    for f in "$a" "$s" "$d/run-identity" "$d/config.toml"; do
      [ -f "$f" ] || { echo "results-page: $f is missing" >&2; exit 1; }
    done
    local seed generations wall omega last10
    seed=$(sed -n 's/^seed //p' "$d/run-identity")
    generations=$(tail -n 1 "$s" | cut -d, -f1)
    wall=$(awk -F, 'NR > 1 { s += $13 } END { printf "%.0f min", s / 60 }' "$s")
    omega=$(grep -q "FLAG: omega does not respond" "$a" && echo "**flagged**" || echo "follows")
    last10=$(awk -F, -v g="$generations" 'NR > 1 && $1 > g - 10 { b += $3; m += $4; n++ }
                                          END { printf "%.3f, %.3f", b / n, m / n }' "$s")
    printf '| [%s](results/%s) | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "$dir" "$dir" \
      "$seed" "$generations" "$wall" "$(share "$a" paper gray 5)" "$(share "$a" paper black 5)" \
      "$(share "$a" paper black+fog 5)" "$(share "$a" paper black+fog 6)" "$(share "$a" search gray 5)" \
      "$(share "$a" search black 5)" "$(share "$a" search black+fog 5)" "$omega" "$last10"
  done
  echo
}

# Programs written by hand: an assessment alone, no evolution.
hand_table() {
  heading "$1" "$2" "$3"
  shift 3
  echo "| program | paper gray | paper black | paper black+fog | noisy black+fog | search gray | search black | search black+fog | search black+fog, no state | omega | oracle's raw fitness, paper and search |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
  local dir
  for dir in "$@"; do
    local a=$results/$dir/assessment.txt omega
    [ -f "$a" ] || { echo "results-page: $a is missing" >&2; exit 1; }
    omega=$(grep -q "FLAG: omega does not respond" "$a" && echo "**flagged**" || echo "follows")
    printf '| [%s](results/%s) | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s, %s |\n' "${dir#hand-}" "$dir" \
      "$(share "$a" paper gray 5)" "$(share "$a" paper black 5)" "$(share "$a" paper black+fog 5)" \
      "$(share "$a" paper black+fog 6)" "$(share "$a" search gray 5)" "$(share "$a" search black 5)" \
      "$(share "$a" search black+fog 5)" "$(share "$a" search black+fog 7)" "$omega" "$(share "$a" paper gray 4)" \
      "$(share "$a" search gray 4)"
  done
  echo
}

page() {
  cat <<'EOF'
# Results

What evolution gives: each evolved best's share of the oracle (the best a
20 s run allows on that line) on 30 held-out lines a scenario (assessment
seed 1, a seed domain evolution never draws from), in every stage of the
paper (gray, black, black + fog) and in both scenarios: the paper's, where
the line begins at the robot, and the search scenario, where the robot
starts away from the line. "noisy": the same runs with the noise envelope
on, as evolution met them. "no state": the same clean runs with READ,
LASTOMEGA and LASTV zeroed before every frame, for a program that reads
them ("-": it reads none; assessments made before the column have none). "omega": whether the best's omega responds to
the line at all (`korevo assess`'s behavioural probe; a flagged best
steers the same whatever it sees). "wall": the generations' time as the
run's stats.csv records it, on the machine that made the run.

This page is written by `scripts/results-page.sh` from the run folders in
`docs/results/` (each with its configuration, run identity, statistics,
plots, best program and assessment); the test command fails when it
differs from what the folders give. Check any row with
`build/host/tools/korevo assess docs/results/DIR/best.kvp --no-transfer`,
or on other held-out lines with `--seed S --lines L`.

EOF
  tables
}

case "${1:-}" in
  --check)
    if ! diff -u docs/results.md <(page) > /tmp/results-page.diff; then
      echo "docs/results.md differs from what the run folders give (scripts/results-page.sh rewrites it):"
      head -40 /tmp/results-page.diff
      exit 1
    fi
    echo "results page: as the run folders give it"
    ;;
  --unused)
    cited=$(tables | grep -oE '\]\(results/[^)]+\)' | sed -E 's/^\]\(results\///; s/\)$//' | sort -u)
    for d in "$results"/*/; do
      d=$(basename "$d")
      grep -qxF "$d" <<< "$cited" || echo "$d"
    done
    ;;
  "")
    page > docs/results.md
    echo "wrote docs/results.md"
    ;;
  *)
    echo "usage: scripts/results-page.sh [--check | --unused]" >&2
    exit 2
    ;;
esac

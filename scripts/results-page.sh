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
  goals_table
  calibration_table
  hand_table "Hand-written programs" \
    "The examples, assessed the same way: the reference controller (a centre of gravity of the lower image, with a search from the state primitives: a frame counter and the last omega), steering towards the dark side, and going straight (figure 7 of the paper). The oracle's raw fitness is the fraction of the line a 20 s run can visit at all." \
    "build/host/tools/korevo assess examples/NAME.kvp --no-transfer --out docs/results/hand-NAME/assessment.txt" \
    hand-reference-line-follower hand-steer-to-dark hand-go-straight
  # shellcheck disable=SC2046
  table "The main job over seeds" \
    "The README's main job: 10 generations of \`configs/improved.toml\` in the paper scenario, trained on the paper world's lines through the robot's start (\`configs/worlds/long-through-lines.toml\`: the paper world's walk of 10 control points and one of 3 back from the start, the robot facing either) and its best picked on 90 other lines of the paper world among the final 10 and each generation's best (the hall of fame), and more generations while the best holds under 80% of the oracle on the validation lines or ignores the line (the adaptive budget), from a new population after generation 10 (\`evolution.restart_after\`), up to 21. Their wall times include other runs that shared the machine." \
    "scripts/evolve.sh --seed N --out runs/main-seedN" \
    $(present main-seed1 main-seed2 main-seed3 main-seed4 main-seed5)
  # shellcheck disable=SC2046
  table "The main job on more seeds" \
    "The same command on seeds 6 to 10, none of which any choice of configuration looked at: how often a seed gives a follower at 90%." \
    "scripts/evolve.sh --seed N --out runs/main-seedN" \
    $(present main-seed6 main-seed7 main-seed8 main-seed9 main-seed10)
  # shellcheck disable=SC2046
  main_setting_table "The main job on the paper world's lines against the shorter lines before them" \
    "Each seed's run of the main job beside its run on the shorter training lines it had before (main-through: \`configs/worlds/through-lines.toml\`, walks of 6 and 3 control points 0.7 to 1.0 m apart through the start; each folder holds its configuration; nothing else differs). The shorter walks rarely reach the paper world's sharpest corners, where the line turns back towards the centre, and the bests trained on them drove straight on there ([evolution.md](evolution.md#training-lines)). Paper scenario, gray / black / black + fog and the mean over the stages." \
    "scripts/evolve.sh --seed N --out runs/main-seedN" \
    main main-through $(for n in 1 2 3 4 5 6 7 8 9 10; do [ -d "$results/main-seed$n" ] && [ -d "$results/main-through-seed$n" ] && echo "$n"; done)
  # shellcheck disable=SC2046
  main_setting_table "The main job with restarts against the main job before them" \
    "Each seed's run of the main job on the shorter lines (main-through) beside its run before restarts (main-hall: the same configuration without \`restart_after\`, going on with the same population up to 20 generations; each folder holds its configuration). The first attempt is the run without restarts: a seed whose best passes at generation 10 gives the same run either way; the others' second attempts start from a new generation 0, and the run's best is picked among both attempts. Paper scenario, gray / black / black + fog and the mean over the stages." \
    "cp docs/results/DIR/config.toml configs/rerun.toml && build/host/tools/korevo evolve --config configs/rerun.toml --generations 10 --seed N --out runs/DIR" \
    main-through main-hall $(for n in 1 2 3 4 5 6 7 8 9 10; do [ -d "$results/main-through-seed$n" ] && echo "$n"; done)
  # shellcheck disable=SC2046
  main_setting_table "The main job with a hall of fame against the main job without one" \
    "Each seed's run of the main job before restarts (main-hall) beside the run of the main job as it was before the hall of fame (main30: its best picked among the final 10 alone, on 30 validation lines; each folder holds its configuration). The hall never changes the evolution: both runs of a seed hold the same generations (stats.csv) up to where the adaptive budget, which tests the pick's share, ends the shorter. Paper scenario, gray / black / black + fog and the mean over the stages." \
    "cp docs/results/DIR/config.toml configs/rerun.toml && build/host/tools/korevo evolve --config configs/rerun.toml --generations 10 --seed N --out runs/DIR" \
    main-hall main30 $(for n in 1 2 3 4 5 6 7 8 9 10; do [ -d "$results/main-hall-seed$n" ] && echo "$n"; done)
  # shellcheck disable=SC2046
  candidates_table $(present main-seed1 main-seed2 main-seed3 main-seed4 main-seed5 main-seed6 main-seed7 main-seed8 \
    main-seed9 main-seed10)
  table "The main job before the hall of fame" \
    "The main job as it was before the hall of fame, seeds 1 to 10 (\`validation_lines = 30\`, \`hall_of_fame = 0\`; each folder holds its configuration): seeds 6 to 10 were looked at by no choice of configuration." \
    "cp docs/results/DIR/config.toml configs/rerun.toml && build/host/tools/korevo evolve --config configs/rerun.toml --generations 10 --seed N --out runs/DIR" \
    main30-seed1 main30-seed2 main30-seed3 main30-seed4 main30-seed5 main30-seed6 main30-seed7 main30-seed8 \
    main30-seed9 main30-seed10
  tuning_table base keep init keepinit islands runs9 keep-runs9 keepinit-runs9
  hall_table base:hall base:hall90 keep:hall keep:hall90 init:hall init:hall90 keepinit:hall keepinit:hall90 \
    islands:hall islands:hall90 runs9:hall runs9:hall90 keep-runs9:hall keep-runs9:hall90 keepinit-runs9:hall \
    keepinit-runs9:hall90
  main_hall_table main30-seed1 main30-seed2 main30-seed3 main30-seed4 main30-seed5 main30-seed6 main30-seed7 \
    main30-seed8 main30-seed9 main30-seed10
  # shellcheck disable=SC2046
  main_setting_table "The main job with the earlier stages kept" \
    "The main job with \`stages.keep_earlier = true\` (an individual's six runs: three on gray and three on black from generation 3, two in each stage once fog is on at 6; nothing else changed; each folder holds its configuration, run from a copy of \`configs/improved.toml\` with that key alone changed), beside the main job's run of the same seed; seeds 1 to 5 so far, tried because two of the main job's ten bests lose the gray background (seeds 1 and 8). Every stage of the five at 85% or more on assessment seed 1 (seed 1's gray mended), and the mean over the stages higher; black + fog a little lower on average, and on seed 29 three of the five just under 90%. Seeds 6 to 10 are still to be run before it can be adopted. Paper scenario, gray / black / black + fog and the mean over the stages." \
    "cp docs/results/DIR/config.toml configs/rerun.toml && build/host/tools/korevo evolve --config configs/rerun.toml --generations 10 --seed N --out runs/DIR" \
    main-keep main $(for n in 1 2 3 4 5 6 7 8 9 10; do [ -d "$results/main-keep-seed$n" ] && echo "$n"; done)
  # shellcheck disable=SC2046
  main_setting_table "The main job on the shorter lines with the earlier stages kept" \
    "The main job on the shorter lines (main-through) with \`stages.keep_earlier = true\` (an individual's six runs: three on gray and three on black from generation 3, two in each stage once fog is on at 6; nothing else changed; each folder holds its configuration), on seeds 1 to 5 (run first on the two whose bests lose a stage: seed 1, its best distracted on gray, and seed 4, its pick a program of generation 3). Not adopted: it mends seed 1's gray, but black + fog, the goal's stage, moves by a point or two either way on the other seeds, seed 5 loses black, and seed 4's population, settled by generation 2, does not move. Paper scenario, gray / black / black + fog and the mean over the stages, beside the same seed's run of the main job before restarts." \
    "cp docs/results/DIR/config.toml configs/rerun.toml && build/host/tools/korevo evolve --config configs/rerun.toml --generations 10 --seed N --out runs/DIR" \
    main-through-keep main-hall $(for n in 1 2 3 4 5; do [ -d "$results/main-through-keep-seed$n" ] && echo "$n"; done)
  main_setting_table "The main job with nine runs and a hall of fame" \
    "The main job before the hall with the two settings the tuning seeds favoured together: nine runs an individual and 200 children (\`evaluation.runs = 9\`, \`oversize_ratio = 3.0\`), and a hall of fame on 90 validation lines (\`hall_of_fame = 1\`, \`validation_lines = 90\`); each folder holds its configuration. Paper scenario, gray / black / black + fog and the mean over the stages, beside that main job's run of the same seed. Stopped after three seeds: every one lower, and every one ran to 20 generations." \
    "cp docs/results/DIR/config.toml configs/rerun.toml && build/host/tools/korevo evolve --config configs/rerun.toml --generations 10 --seed N --out runs/DIR" \
    main-runs9-hall90 main30 1 2 3
  table "The main job on lines that begin at the robot" \
    "The same main job trained on \`configs/worlds/short-lines.toml\` (lines that begin at the robot, which a follower covers in 20 s), as it was before the lines through the start; each folder holds its configuration." \
    "cp docs/results/DIR/config.toml configs/rerun.toml && build/host/tools/korevo evolve --config configs/rerun.toml --generations 10 --seed N --out runs/DIR" \
    main-short-seed1 main-short-seed2 main-short-seed3 main-short-seed4 main-short-seed5
  table "The main job with a fixed budget" \
    "The same ten generations without the adaptive budget (\`configs/improved.toml\` before it; each folder holds its configuration); seeds 1 to 3 on a slower machine than 4 and 5." \
    "cp docs/results/DIR/config.toml configs/rerun.toml && build/host/tools/korevo evolve --config configs/rerun.toml --generations 10 --seed N --out runs/DIR" \
    improved10-seed1 improved10-seed2 improved10-seed3 improved10-seed4 improved10-seed5
  table "The improved configuration's full budget" \
    "20 generations (25 where a run was carried on with \`--resume DIR --generations 25\`) of the settings that became \`configs/improved.toml\`, over five seeds; each folder holds its configuration." \
    "cp docs/results/DIR/config.toml configs/rerun.toml && build/host/tools/korevo evolve --config configs/rerun.toml --seed N --out runs/DIR" \
    improved20-keep-spread-seed1 improved20-keep-spread-seed2 improved20-keep-spread-seed3 \
    improved20-keep-spread-seed4 improved20-keep-spread-seed5 \
    improved20-spread-seed1 improved20-spread-seed3 improved20-spread-seed4 improved20-spread-seed5 \
    improved25-spread-seed3 improved25-spread-seed5
  # shellcheck disable=SC2046
  table "The search configuration" \
    "\`configs/improved-search.toml\`, 20 generations: the main job with the state registers, following the line until generation 8 and finding it from there, its best picked on and assessed in the search world. The seeds run so far." \
    "build/host/tools/korevo evolve --config configs/improved-search.toml --seed N --out runs/search-seedN" \
    $(present search-seed1 search-seed2 search-seed3 search-seed4 search-seed5)
  # shellcheck disable=SC2046
  table "Attempts at the search configuration" \
    "One setting away from it, each folder with its configuration: half the runs in search from generation 8 (search-half); seed 1 carried on to 40 generations (search40, \`korevo evolve --resume\` with \`--generations 40\`); the state terminals LASTOMEGA and LASTV on (search-last, \`initialisation.last_outputs\`); training lines through the robot's start until the search begins (search-through: \`configs/worlds/through-lines.toml\`, where a follower that takes the short way must turn round at the line's end). Their wall times include other runs that shared the machine." \
    "cp docs/results/DIR/config.toml configs/rerun.toml && build/host/tools/korevo evolve --config configs/rerun.toml --seed N --out runs/DIR" \
    $(present search-half-seed1 search40-seed1 search-last-seed1 search-through-seed1 search-through-seed2 \
      search-through-seed3 search-through-seed4 search-through-seed5)
  table "Searching for the line from the first generation" \
    "Earlier attempts at the search scenario, where the robot starts away from the line: evolution there from the first generation, with the state primitives (improved-search), without state (nostate) or with the last outputs (last), 10 or 20 generations; each folder holds its configuration." \
    "cp docs/results/DIR/config.toml configs/rerun.toml && build/host/tools/korevo evolve --config configs/rerun.toml --seed N --out runs/DIR" \
    improved-search-seed1 improved-search-seed2 improved-search-nostate-seed1 improved-search-nostate-seed2 \
    improved-search-last-seed1 improved20-search-seed1
  table "The paper's evolution" \
    "\`configs/paper.toml\` (Table 1: 50 generations, decimation, 3 runs an individual) in the calibrated paper world. Figure 5 of the paper: the best a little over 0.70 and the population mean about 0.35, stalling after about 25 generations. The last column is the raw fitness (visited segments), as in figure 5." \
    "build/host/tools/korevo evolve --config configs/paper.toml --seed N --out runs/paper-seedN" \
    paper-seed1 paper-seed2 paper-seed3
  table "The paper's evolution before the calibration" \
    "The same configuration in the paper world whose lines a follower covers in 20 s (\`[line.paper]\` with 7 control points 0.7 to 1.0 m apart): the fitness saturates, the best is 1.000 from the first generations and the mean converges on it." \
    "build/host/tools/korevo evolve --config configs/paper.toml --seed N --out runs/paper-seedN (in that world)" \
    paper-paperscenario-seed1 paper-paperscenario-seed2 paper-paperscenario-seed3
  table "The improved settings one at a time" \
    "10 generations of a smaller population (50), each variant one setting away from the full set: without branch-first crossover (nobranch), without lexicase selection (nolexicase), without the noise envelope (nonoise), with the paper's 3 runs an individual (paperruns)." \
    "cp docs/results/DIR/config.toml configs/rerun.toml && build/host/tools/korevo evolve --config configs/rerun.toml --seed N --out runs/DIR" \
    abl-full-seed1 abl-full-seed2 abl-full-seed3 abl-nobranch-seed1 abl-nobranch-seed2 abl-nobranch-seed3 \
    abl-nolexicase-seed1 abl-nolexicase-seed2 abl-nolexicase-seed3 abl-nonoise-seed1 abl-nonoise-seed2 \
    abl-nonoise-seed3 abl-paperruns-seed1 abl-paperruns-seed2 abl-paperruns-seed3
  table "Other variants of 20 generations" \
    "Pilots of one setting each, 20 generations: no branch-first crossover (nobranch), a size limit of 14 (size14), sharper corners in training (sharp; sharp-both: with clean validation lines), the state primitives (state), the last outputs (last)." \
    "cp docs/results/DIR/config.toml configs/rerun.toml && build/host/tools/korevo evolve --config configs/rerun.toml --seed N --out runs/DIR" \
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

# A run's row of table(): seed (run-identity), generations and wall
# (stats.csv, the sum of its wall_s column), the assessment's shares
# (share()'s, "-" for a column the file leaves empty), omega, and last10()'s
# best and mean, the assessment read once.
run_row() {
  local d=$results/$1 best mean children
  read -r best mean children <<< "$(last10 "$d")"
  [ "$children" = - ] || mean="$mean, children $children"
  awk -v dir="$1" -v best="$best" -v mean="$mean" '
    FNR == 1 { file++ }
    file == 1 && /^seed / { seed = $2 }
    file == 2 && FNR > 1 { split($0, f, ","); g = f[1]; wall += f[13] }
    file == 3 {
      if (index($0, "FLAG: omega does not respond")) flagged = 1
      for (col = 4; col <= 7; col++) cell[$1, $2, col] = ($col == "" ? "-" : $col)
    }
    function share(sc, st, col) { return ((sc, st, col) in cell) ? cell[sc, st, col] : "" }
    END {
      printf "| [%s](results/%s) | %s | %s | %.0f min | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s, %s |\n",
        dir, dir, seed, g, wall / 60, share("paper", "gray", 5), share("paper", "black", 5),
        share("paper", "black+fog", 5), share("paper", "black+fog", 6), share("search", "gray", 5),
        share("search", "black", 5), share("search", "black+fog", 5), share("search", "black+fog", 7),
        flagged ? "**flagged**" : "follows", best, mean
    }' "$d/run-identity" "$d/stats.csv" "$d/assessment.txt"
}

table() {
  heading "$1" "$2" "$3"
  shift 3
  echo "| run | seed | gen. | wall | paper gray | paper black | paper black+fog | noisy black+fog | search gray | search black | search black+fog | search black+fog, no state | omega | best, mean (last 10 gen.; the children's mean before survival where recorded) |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  local dir
  for dir in "$@"; do
    local d=$results/$dir a=$results/$dir/assessment.txt s=$results/$dir/stats.csv
    for f in "$a" "$s" "$d/run-identity" "$d/config.toml"; do
      [ -f "$f" ] || { echo "results-page: $f is missing" >&2; exit 1; }
    done
    run_row "$dir"
  done
  echo
}

# The folders among the arguments that exist (runs not yet made are left out).
present() {
  local d
  for d in "$@"; do [ -d "$results/$d" ] && echo "$d"; done
}

# A run's best, population mean and children's mean (before survival; "-"
# where stats.csv has no such column) over its last 10 generations.
last10() {
  local s=$1/stats.csv generations
  generations=$(tail -n 1 "$s" | cut -d, -f1)
  awk -F, -v g="$generations" 'NR > 1 && $1 > g - 10 { b += $3; m += $4; n++; if ($14 != "") { c += $14; k++ } }
    END { printf "%.3f %.3f %s", b / n, m / n, (k == n ? sprintf("%.3f", c / k) : "-") }' "$s"
}

# Whether X lies in [LO, HI]: "met" or "**missed**".
verdict() { awk -v x="$1" -v lo="$2" -v hi="$3" 'BEGIN { print (x >= lo && x <= hi) ? "met" : "**missed**" }'; }

# The black + fog shares of SCENARIO in the folders' FILE (assessment.txt,
# or assessment-seed29.txt), "flagged" where omega ignores the line, and how
# many reach AT_LEAST: "LIST|PASSED|MEASURED".
shares_of() {
  local file=$1 scenario=$2 at_least=$3 list="" pass=0 n=0 dir a x flag
  shift 3
  for dir in "$@"; do
    a=$results/$dir/$file
    [ -f "$a" ] || continue
    x=$(share "$a" "$scenario" black+fog 5) flag=""
    grep -q "FLAG: omega does not respond" "$a" && flag=" (flagged)"
    list="$list${list:+, }$x$flag" n=$((n + 1))
    [ "$(verdict "${x%\%}" "$at_least" 1000)" = met ] && [ -z "$flag" ] && pass=$((pass + 1))
  done
  echo "${list:-not run}|$pass|$n"
}

# The goals, each measured from the folders that answer it on assessment
# seed 1 and on seed 29, which no choice looked at; a folder not yet made
# counts as not run.
goals_table() {
  heading "Against the goals" \
    "Each goal with what the folders below give: black + fog, share of the oracle unless said, on the 30 lines of assessment seed 1 (the tables below) and of seed 29, which no choice of world, configuration or best looked at (each folder's assessment-seed29.txt). \"met\" and \"missed\" are computed, not typed, on seed 29." \
    "build/host/tools/korevo assess docs/results/DIR/best.kvp --no-transfer --seed 29 --out docs/results/DIR/assessment-seed29.txt"
  echo "| goal | target | seed 1 | seed 29 | |"
  echo "|---|---|---|---|---|"
  local a=$results/hand-go-straight/assessment.txt b=$results/hand-go-straight/assessment-seed29.txt
  echo "| paper world: the oracle's raw fitness | 0.80 to 0.92 | $(share "$a" paper gray 4) | $(share "$b" paper gray 4) | $(verdict "$(share "$b" paper gray 4)" 0.80 0.92) |"
  echo "| paper world: going straight's raw fitness | 0.15 to 0.45 (figure 7: 0.40) | $(share "$a" paper gray 3) | $(share "$b" paper gray 3) | $(verdict "$(share "$b" paper gray 3)" 0.15 0.45) |"
  local main="main-seed1 main-seed2 main-seed3 main-seed4 main-seed5"
  local search="search-seed1 search-seed2 search-seed3 search-seed4 search-seed5"
  local one two
  # shellcheck disable=SC2086
  one=$(shares_of assessment.txt paper 90 $main) two=$(shares_of assessment-seed29.txt paper 90 $main)
  echo "| the README's main job, seeds 1 to 5, paper scenario | 90% or more in all 5, none flagged | ${one%%|*} | ${two%%|*} | $(IFS='|' read -r _ p n <<< "$two"; [ "$n" = 5 ] && [ "$p" = 5 ] && echo met || echo "**missed** ($p of 5)") |"
  # Figure 5's mean twice: of the population kept, and of the children
  # before survival (Open BEAGLE's statistics of a deme the oversize step has filled).
  local list="" pass=0 n=0 dir bst mean children clist="" cpass=0 cn=0
  for dir in paper-seed1 paper-seed2 paper-seed3; do
    [ -f "$results/$dir/stats.csv" ] || continue
    read -r bst mean children <<< "$(last10 "$results/$dir")"
    list="$list${list:+; }$bst, $mean" n=$((n + 1))
    [ "$(verdict "$bst" 0.65 1)" = met ] && [ "$(verdict "$mean" 0.25 0.45)" = met ] && pass=$((pass + 1))
    [ "$children" = - ] && continue
    clist="$clist${clist:+; }$bst, $children" cn=$((cn + 1))
    [ "$(verdict "$bst" 0.65 1)" = met ] && [ "$(verdict "$children" 0.25 0.45)" = met ] && cpass=$((cpass + 1))
  done
  echo "| the paper's configuration, 3 seeds: figure 5's best, and the mean of the population kept (last 10 generations, raw, on its training lines) | best 0.65 or more, mean 0.25 to 0.45 | ${list:-not run} | | $([ "$n" = 3 ] && [ "$pass" = 3 ] && echo met || echo "**missed** ($pass of 3)") |"
  echo "| the same, with the mean of each generation's children before survival (figure 5's statistic if the paper's were taken, as Open BEAGLE's statistics operator can be, of the deme the oversize step fills: the paper does not give its operators' order) | best 0.65 or more, mean 0.25 to 0.45 | ${clist:-not recorded} | | $([ "$cn" = 3 ] && [ "$cpass" = 3 ] && echo met || echo "**missed** ($cpass of 3; $cn recorded)") |"
  # shellcheck disable=SC2086
  one=$(shares_of assessment.txt search 80 $search) two=$(shares_of assessment-seed29.txt search 80 $search)
  echo "| the search configuration, 5 seeds, search scenario | 80% or more in 4 of 5 | ${one%%|*} | ${two%%|*} | $(IFS='|' read -r _ p _ <<< "$two"; [ "$p" -ge 4 ] && echo met || echo "**missed** ($p of 5)") |"
  local reference29
  reference29=$(share "$results/hand-reference-line-follower/assessment-seed29.txt" search black+fog 5)
  # shellcheck disable=SC2086
  two=$(shares_of assessment-seed29.txt search "${reference29%\%}" $search)
  echo "| a search best at or above the reference, search scenario | at least one (the reference: $(share "$results/hand-reference-line-follower/assessment.txt" search black+fog 5) and $reference29) | | $(IFS='|' read -r _ p _ <<< "$two"; echo "$p of the search bests") | $(IFS='|' read -r _ p _ <<< "$two"; [ "$p" -ge 1 ] && echo met || echo "**missed**") |"
  local both=0 worst top=0
  for dir in $search; do
    a=$results/$dir/assessment-seed29.txt
    [ -f "$a" ] || continue
    worst=$(awk -v p="$(share "$a" paper black+fog 5)" -v q="$(share "$a" search black+fog 5)" \
      'BEGIN { p += 0; q += 0; print (p < q ? p : q) }')
    [ "$(verdict "$worst" 85 1000)" = met ] && both=$((both + 1))
    top=$(awk -v a="$top" -v b="$worst" 'BEGIN { print (b > a ? b : a) }')
  done
  echo "| one program for both scenarios | a search best at 85% or more in both | | the best's worse scenario: ${top}% | $([ "$both" -ge 1 ] && echo met || echo "**missed**") |"
  echo
}

# The paper world's calibration: the oracle and two hand-written programs
# on the assessment lines, from their assessments.
calibration_table() {
  heading "The paper world's calibration" \
    "Lines as long, against what a robot covers in 20 s, as the paper's (docs/simulation.md; chosen on assessment seeds 501 to 503): raw fitness, the fraction of the line's 200 segments visited, mean over the 30 assessment lines of the paper scenario, gray stage." \
    "build/host/tools/korevo assess examples/NAME.kvp --no-transfer [--seed 29] --out docs/results/hand-NAME/assessment.txt"
  echo "| assessment seed | oracle | going straight | reference line follower | steer to dark |"
  echo "|---|---|---|---|---|"
  local file seed
  for file in assessment.txt assessment-seed29.txt; do
    seed=$(sed -n 's/^assessment: .* assessment seed \([0-9]*\) .*/\1/p' "$results/hand-go-straight/$file")
    echo "| $seed | $(share "$results/hand-go-straight/$file" paper gray 4) | $(share "$results/hand-go-straight/$file" paper gray 3) | $(share "$results/hand-reference-line-follower/$file" paper gray 3) | $(share "$results/hand-steer-to-dark/$file" paper gray 3) |"
  done
  echo
}

# The candidates a run's best was picked among (validation.csv): the best's
# share in each stage on the validation lines, and the most any candidate
# holds there.
candidates_table() {
  heading "What the main job's best was picked among" \
    "Each run's validation.csv: the final generation's 10 best and the hall of fame (each generation's best, and at a restart the settled population's 10 best) on the 90 validation lines (the paper world's, never trained on; 30 a stage), the run's best the first the behavioural probe accepts (the first, when it accepts none). A stage where the best is weak and no candidate is stronger is one the run lost, which no pick mends." \
    "build/host/tools/korevo evolve --resume DIR   (on a copy of a finished run: its pick again, with validation.csv)"
  echo "| run | best: gray | black | black+fog | any candidate: gray | black | black+fog |"
  echo "|---|---|---|---|---|---|---|"
  local dir v
  for dir in "$@"; do
    v=$results/$dir/validation.csv
    [ -f "$v" ] || continue
    awk -F, -v run="$dir" 'NR > 1 && !picked && $8 == "follows" { picked = 1; for (k = 4; k <= 6; k++) b[k] = $k }
      NR > 1 { for (k = 4; k <= 6; k++) { if (NR == 2 || $k > m[k]) m[k] = $k; if (NR == 2) first[k] = $k } }
      END { if (!picked) for (k = 4; k <= 6; k++) b[k] = first[k]  # flagged: the first candidate is the best
            printf "| %s | %.1f%% | %.1f%% | %.1f%% | %.1f%% | %.1f%% | %.1f%% |\n", run, 100 * b[4], 100 * b[5],
            100 * b[6], 100 * m[4], 100 * m[5], 100 * m[6] }' "$v"
  done
  echo
}

# Settings tried on tuning seeds: each run's best (validation.csv's, picked
# as candidates_table picks) on its 30 validation lines, seed by seed.
tuning_table() {
  heading "Settings tried on tuning seeds" \
    "The main job's first 10 generations before the hall of fame (\`configs/improved.toml\` then, with 30 validation lines and the adaptive budget off), and settings changed from it, on seeds 11 to 20 (base and runs9; the others on 11 to 15), which no headline run uses: each best's share of the oracle on its run's 30 validation lines (the paper world's, 10 a stage), all stages and, in brackets, black + fog; \"at 80%\": the bests the adaptive budget would let stop at 10 generations. Settings: **base**, the main job; **keep**, the earlier stages kept (\`stages.keep_earlier\`: once fog is on, two runs in each stage); **init**, generation 0 drawn five times over (\`initialisation.initial_ratio = 5\`); **keepinit**, both; **islands**, four demes of 25 that send their best two to the next every third generation (\`evolution.demes = 4\`, \`migration_interval = 3\`, \`migrants = 2\`); **runs9**, nine runs a generation and 200 children (\`evaluation.runs = 9\`, \`evolution.oversize_ratio = 3.0\`: more lexicase cases for about the same runs a generation, 2700 against 2400); **keep-runs9** and **keepinit-runs9**, keep or keepinit with runs9. Each folder holds its configuration; wall times include other runs that shared the machine." \
    "cp docs/results/DIR/config.toml configs/tune.toml && build/host/tools/korevo evolve --config configs/tune.toml --generations 10 --seed N --no-assess --out runs/DIR"
  echo "| setting | seed 11 | 12 | 13 | 14 | 15 | 16 | 17 | 18 | 19 | 20 | mean, seeds 11-15 | mean, 11-20 | worst | at 80% | wall, mean |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  local setting seed dir args
  for setting in "$@"; do
    args=()
    for seed in 11 12 13 14 15 16 17 18 19 20; do
      dir=tune-$setting-seed$seed
      [ -f "$results/$dir/validation.csv" ] && args+=("dir=$dir" "$results/$dir/validation.csv" "$results/$dir/stats.csv")
    done
    [ ${#args[@]} -gt 0 ] || continue
    # Per seed: its pick's mean and black + fog (the first candidate the
    # probe accepts, else the first), then its wall (stats.csv).
    awk -F, -v setting="$setting" '
      FNR == 1 { validation = FILENAME ~ /validation\.csv$/; picked = 0 }
      validation && FNR == 2 { m1 = $3; f1 = $6 }
      validation && FNR > 1 && !picked && $8 == "follows" { picked = 1; pm = $3; pf = $6 }
      validation && FNR > 1 { seed = dir; sub(/.*-seed/, "", seed); mean[seed] = picked ? pm : m1; fog[seed] = picked ? pf : f1 }
      !validation && FNR > 1 { wall += $13 }
      END {
        worst = 1
        for (seed = 11; seed <= 20; seed++) {
          if (!(seed in mean)) { cells = cells " | -"; continue }
          cells = cells sprintf(" | [%.1f%% (%.1f%%)](results/tune-%s-seed%d)", 100 * mean[seed], 100 * fog[seed], setting, seed)
          n++; sum += mean[seed]; fsum += fog[seed]
          if (mean[seed] + 0 < worst) worst = mean[seed]
          if (seed == 15) first = sprintf("%.1f%% (%.1f%%)", 100 * sum / n, 100 * fsum / n)
          if (mean[seed] >= 0.8) pass++
        }
        all = n == 10 ? sprintf("%.1f%% (%.1f%%)", 100 * sum / n, 100 * fsum / n) : "-"
        printf "| %s%s | %s | %s | %.1f%% | %d of %d | %.0f s |\n", setting, cells, first, all, 100 * worst, pass, n, wall / n
      }' "${args[@]}"
  done
  echo
}

# The tuning runs' picks with a hall of fame: each run's best without it
# (the folder's assessment-seed501.txt) and with it (hall/: 30 validation lines as
# the run had; hall90/: 90), held out, mean over the paper scenario's stages.
# Arguments: SETTING:VARIANT ...
hall_table() {
  heading "The run's pick with a hall of fame" \
    "Each tuning run above picked again with \`evaluation.hall_of_fame = 1\` (each generation's best validated beside the final 10): on the run's 30 validation lines (hall), or on 90 (hall90: \`validation_lines = 90\`, 30 a stage). The evolution is the same with a hall or without one, and the hall's programs are the run's best/gen-NNN.kvp (checked: seed 12 of base run with the hall gives the same statistics, candidates and best as its pick here; the picks' validation.csv carry those files' four decimals of training fitness for the hall's rows). Both picks on 30 held-out lines of assessment seed 501 in each stage of the paper scenario (lines no pick saw; seeds 501 to 503 calibrated the world and are in none of this page's other tables, and seed 501 is where the base runs' generation bests that prompted the hall were assessed: the main job's table below is on seed 29, which nothing here looked at), mean over the stages, without the hall -> with it; each folder holds its best's assessment (assessment-seed501.txt), and its hall/ or hall90/ the pick (best.kvp, validation.csv) and the pick's." \
    "build/host/tools/korevo evolve --config CONFIG --generations 10 --seed N --no-assess --out runs/DIR   (CONFIG: DIR/config.toml with hall_of_fame = 1, and validation_lines = 90 for hall90, under [evaluation]); korevo assess BEST --no-transfer --seed 501 --scenario paper"
  echo "| setting | seed 11 | 12 | 13 | 14 | 15 | 16 | 17 | 18 | 19 | 20 | mean: without, with | worst: without, with | from the hall |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  local setting variant seed dir args
  for arg in "$@"; do
    setting=${arg%%:*} variant=${arg#*:}
    args=()
    for seed in 11 12 13 14 15 16 17 18 19 20; do
      dir=$results/tune-$setting-seed$seed/$variant
      [ -f "$dir/assessment-seed501.txt" ] && [ -f "$dir/../assessment-seed501.txt" ] &&
        args+=("seed=$seed" "$dir/../assessment-seed501.txt" "$dir/assessment-seed501.txt" "$dir/validation.csv")
    done
    [ ${#args[@]} -gt 0 ] || continue
    # Per seed: the paper scenario's mean over the stages without the hall
    # and with it, and whether the pick came from the hall (its row has no
    # slot in the last generation).
    awk -v label="$setting, $variant" '
      FNR == 1 { part = (part % 3) + 1; s = 0; k = 0; picked = 0; FS = part == 3 ? "," : " "; $0 = $0 }
      part < 3 && $1 == "paper" { s += $5; k++ }
      part < 3 { mean[seed, part] = sprintf("%.1f", s / k) }
      part == 3 && FNR == 2 { first = $2 }
      part == 3 && FNR > 1 && !picked && $8 == "follows" { picked = 1; slot = $2 }
      part == 3 { hall[seed] = (picked ? slot : first) == "" }
      END {
        lb = 100; la = 100
        for (seed = 11; seed <= 20; seed++) {
          if (!((seed, 1) in mean)) { cells = cells " | -"; continue }
          a = mean[seed, 1]; b = mean[seed, 2]
          cells = cells " | " a "% -> " b "%"
          n++; before += a; after += b; from += hall[seed]
          if (a + 0 < lb) lb = a; if (b + 0 < la) la = b
        }
        printf "| %s%s | %.1f%%, %.1f%% | %.1f%%, %.1f%% | %d of %d |\n", label, cells, before / n, after / n, lb, la, from, n
      }' "${args[@]}"
  done
  echo
}

# The main job's runs picked again with a hall of fame: paper scenario,
# assessment seed 29, the run's best and the picks in hall/ and hall90/.
main_hall_table() {
  heading "The main job's runs picked with a hall of fame" \
    "The main job's runs before the hall of fame (main30) picked again as in the table before (hall: 30 validation lines, hall90: 90, as the main job now picks), at the generation each run ended; with a hall the adaptive budget could have ended a run at another generation, so these are what the hall picks among the same programs (the main job's own runs with the hall are in the table of the main job against main30). Paper scenario, assessment seed 29 (no choice looked at it): gray / black / black + fog, and the mean over the stages (what the validation lines rank by)." \
    "build/host/tools/korevo assess docs/results/DIR/VARIANT/best.kvp --no-transfer --seed 29 --scenario paper"
  echo "| run | without a hall | mean | hall | mean | hall90 | mean |"
  echo "|---|---|---|---|---|---|---|"
  local dir row cells means all=""
  for dir in "$@"; do
    row=$(paper_cells "$results/$dir/assessment-seed29.txt" "$results/$dir/hall/assessment-seed29.txt" \
      "$results/$dir/hall90/assessment-seed29.txt") || exit 1
    IFS=$'\t' read -r cells means <<< "$row"
    all="$all$means"$'\n'
    echo "| $dir$cells |"
  done
  means_row 1 "$all"
  echo
}

# Each assessment file's paper scenario: " | gray / black / black+fog |
# mean" cells, then a tab and the means over the stages.
paper_cells() {
  local a cells="" means=""
  for a in "$@"; do
    [ -f "$a" ] || { echo "results-page: $a is missing" >&2; exit 1; }
    cells="$cells | $(awk '$1 == "paper" { v[++n] = $5; s += $5 } END { printf "%s / %s / %s | %.1f%%", v[1], v[2], v[3], s / n }' "$a")"
    means="$means $(awk '$1 == "paper" { s += $5; n++ } END { print s / n }' "$a")"
  done
  printf '%s\t%s\n' "$cells" "$means"
}

# The row of the means of paper_cells' means (a line a run), after SKIP
# empty cells; each mean after its empty stages cell.
means_row() {
  awk -v skip="$1" 'NF { for (k = 1; k <= NF; k++) s[k] += $k; n++; m = NF }
    END { printf "| mean of the %d |", n; for (k = 0; k < skip; k++) printf " |";
          for (k = 1; k <= m; k++) printf " %.1f%% |%s", s[k] / n, (k < m ? " |" : ""); printf "\n" }' <<< "$2"
}

# A setting of the main job against another, seed for seed: folders
# PREFIX-seedN beside BASE-seedN, paper scenario, on assessment seed 1
# (assessment.txt) and seed 29 (assessment-seed29.txt), gray / black /
# black + fog and the mean over the stages; then the means over the seeds.
main_setting_table() {
  local title=$1 text=$2 command=$3 prefix=$4 base=$5
  shift 5
  heading "$title" "$text" "$command"
  echo "| run | gen. | wall | seed 1 | mean | seed 29 | mean | $base-seedN, seed 29 | mean |"
  echo "|---|---|---|---|---|---|---|---|---|"
  local n dir s row cells means all=""
  for n in "$@"; do
    dir=$prefix-seed$n s=$results/$prefix-seed$n/stats.csv
    row=$(paper_cells "$results/$dir/assessment.txt" "$results/$dir/assessment-seed29.txt" \
      "$results/$base-seed$n/assessment-seed29.txt") || exit 1
    IFS=$'\t' read -r cells means <<< "$row"
    all="$all$means"$'\n'
    echo "| [$dir](results/$dir) | $(tail -n 1 "$s" | cut -d, -f1) | $(awk -F, 'NR > 1 { s += $13 } END { printf "%.0f min", s / 60 }' "$s")$cells |"
  done
  means_row 3 "$all"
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

# The assessments' worlds: the paper world, and the search world for runs
# that evolved in it (the same world but for its scenario, which assess
# replaces). More than two, and the page's figures are not comparable.
worlds_of_assessments() {
  local worlds
  worlds=$(cat $results/*/assessment.txt | sed -n 's/^program .*, world \([0-9a-f]*\)$/\1/p' | sort -u)
  if [ "$(wc -l <<< "$worlds")" -gt 2 ]; then
    echo "results-page: the assessments are of more than two worlds ($(echo $worlds)): assess them again" >&2
    exit 1
  fi
  echo $worlds | sed 's/ / and /'
}

page() {
  local world
  world=$(worlds_of_assessments)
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
  echo "Every assessment is in the calibrated worlds of \`configs/worlds/\` (world $world: the paper world, and the"
  echo "search world for runs picked there). The runs other than main-*, paper-seedN and search-* were evolved"
  echo "before the calibration, in the paper world whose lines a follower covers in 20 s (\`[line.paper]\` with 7"
  echo "control points 0.7 to 1.0 m apart, today's \`configs/worlds/short-lines.toml\`); their \`config.toml\`"
  echo "names \`configs/worlds/paper.toml\` as it was then: they are assessed, not resumed, in today's."
  echo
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

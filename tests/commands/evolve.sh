#!/usr/bin/env bash
# korevo evolve end to end: results do not depend on how the work is spread
# (1 thread, 2 threads, MPI with 3 ranks give bit-identical populations) or
# on the speed levers (shared subtrees, unread frames, complete runs: on and off), a
# run killed with SIGKILL and resumed equals one never interrupted, a damaged
# or mismatched checkpoint is refused, and the outputs are there.
# usage: evolve.sh KOREVO SOURCE_DIR WORK_DIR [MPIRUN]
set -euo pipefail
korevo=$1 src=$2 work=$3 mpirun=${4:-}
rm -rf "$work" && mkdir -p "$work"
cd "$src"
config=tests/evolve/tiny.toml

# What must be identical: the checkpoint without wall times and its checksum.
population() { grep -v -e '"wall_s"' -e '"checksum"' "$1/checkpoint.json"; }
same() {
  if ! diff <(population "$1") <(population "$2") > "$work/diff.txt"; then
    echo "DIFFERENT: $1 and $2"; head -20 "$work/diff.txt"; exit 1
  fi
}

"$korevo" evolve --config $config --out "$work/one" --workers 1 --assess-lines 3 > "$work/one.txt"
cat "$work/one.txt"
for f in stats.csv best.kvp best/gen-000.kvp best/gen-003.kvp checkpoint.json paths/line-1.png evolution.png config.toml run-identity; do
  [ -s "$work/one/$f" ] || { echo "missing $f"; exit 1; }
done
[ "$(wc -l < "$work/one/stats.csv")" -eq 5 ] || { echo "stats.csv: expected 4 generations"; exit 1; }
cmp "$work/one/config.toml" "$config" || { echo "config.toml is not the configuration the run read"; exit 1; }
grep -q "^; korevo-provenance config=[0-9a-f]* robot=[0-9a-f]* profile=[0-9a-f]* world=[0-9a-f]* seed=7 generation=3$" "$work/one/best.kvp"
cut -d, -f2 "$work/one/stats.csv" | tr '\n' ' ' | grep -q "stage gray black black+fog black+fog" \
  || { echo "stages do not switch as configured"; cat "$work/one/stats.csv"; exit 1; }
# The best program loads in the evaluator as it is, and says when the robot
# description differs from the one it was evolved with.
"$korevo" eval "$work/one/best.kvp" --image examples/line.pgm > /dev/null 2> "$work/warn.txt"
[ ! -s "$work/warn.txt" ] || { echo "unexpected warning"; cat "$work/warn.txt"; exit 1; }
sed 's/^wheelbase_m = 0.105/wheelbase_m = 0.106/; s|^profile = "|profile = "'"$src"'/|' configs/korebot.toml > "$work/other.toml"
"$korevo" eval "$work/one/best.kvp" --image examples/line.pgm --config "$work/other.toml" > /dev/null 2> "$work/warn.txt"
grep -q "is not the robot description this program was evolved with" "$work/warn.txt"

grep -q "^paper    black+fog" "$work/one/assessment.txt" && grep -q "^search   gray" "$work/one/assessment.txt" \
  && grep -q "omega response to the line" "$work/one/assessment.txt" || { echo "no assessment"; exit 1; }

# KOREVO_SKIP_REPEATS (the sanitizer build): the repeats that show the
# results do not depend on the thread count or the speed levers are the
# optimised build's check.
skip_repeats=${KOREVO_SKIP_REPEATS:-}
if [ -z "$skip_repeats" ]; then
  "$korevo" evolve --config $config --out "$work/two" --workers 2 --no-assess > /dev/null
  same "$work/one" "$work/two"
  echo "1 thread = 2 threads"
  # The exact speed levers change the speed, never the result.
  "$korevo" evolve --config $config --out "$work/levers-off" --workers 1 --shared-subtrees false --unread-frames false \
    --complete-runs-stop false \
    --no-assess > /dev/null
  same "$work/one" "$work/levers-off"
  echo "the levers on = off"
fi

if [ -n "$mpirun" ]; then
  "$mpirun" --allow-run-as-root --oversubscribe -np 3 "$korevo" evolve --mpi --no-assess --config $config --out "$work/mpi" \
    > "$work/mpi.txt"
  grep -q "2 MPI evaluating ranks" "$work/mpi.txt"
  same "$work/one" "$work/mpi"
  echo "1 thread = MPI with 3 ranks"
fi

# Kill with SIGKILL once the first checkpoint is there, then resume.
"$korevo" evolve --config $config --out "$work/killed" --workers 1 --no-assess > "$work/killed.txt" &
pid=$!
for _ in $(seq 1 600); do
  [ -s "$work/killed/checkpoint.json" ] && break
  sleep 0.05
done
kill -9 $pid 2> /dev/null || true
wait $pid 2> /dev/null || true
grep -q '"generation": 3' "$work/killed/checkpoint.json" && echo "note: the run had finished before the kill"
"$korevo" evolve --resume "$work/killed" --no-assess > "$work/resumed.txt"
grep -q "resuming after generation" "$work/resumed.txt"
same "$work/one" "$work/killed"
echo "killed and resumed = uninterrupted"

# A finished run resumed with more generations goes on.
cp -r "$work/one" "$work/longer"
"$korevo" evolve --resume "$work/longer" --generations 4 --no-assess > /dev/null
grep -q '"generation": 4' "$work/longer/checkpoint.json"

# A run started shorter than its configuration and resumed without
# --generations keeps the length it was started with.
"$korevo" evolve --config $config --out "$work/short" --generations 1 --workers 1 --no-assess > /dev/null
"$korevo" evolve --resume "$work/short" --no-assess > /dev/null
[ "$(wc -l < "$work/short/stats.csv")" -eq 3 ] || { echo "a resumed run did not keep its length"; exit 1; }
# Fewer generations than a run has done, or a negative count: refused,
# naming what is done, and the run's files left as they were.
cp "$work/longer/checkpoint.json" "$work/longer.json"
if "$korevo" evolve --resume "$work/longer" --generations 2 --no-assess 2> "$work/fewer.txt"; then
  echo "a run was resumed to fewer generations than done"; exit 1
fi
grep -q "has 4 generations done; --generations 2 would end it before them (give 4 or more)" "$work/fewer.txt" \
  || { cat "$work/fewer.txt"; exit 1; }
cmp "$work/longer/checkpoint.json" "$work/longer.json"
if "$korevo" evolve --config $config --out "$work/negative" --generations -5 2> "$work/negative.txt"; then
  echo "--generations -5 was accepted"; exit 1
fi
grep -q "generations" "$work/negative.txt" && [ ! -e "$work/negative" ] || { cat "$work/negative.txt"; exit 1; }

# The adaptive budget: a best under extend_below_validation on the
# validation lines earns the run generations up to extend_to_generations.
# With a hall of fame, earlier generations' bests are candidates too.
sed -e 's/^generations = 3$/generations = 1\nextend_below_validation = 0.99\nextend_to_generations = 2/' \
  -e 's/^seconds = 3.0$/seconds = 3.0\nvalidation_lines = 2\nvalidation_candidates = 2\nhall_of_fame = 1/' \
  -e "s|^description = .*|description = \"$src/configs/korebot.toml\"|" $config > "$work/extend.toml"
"$korevo" evolve --config "$work/extend.toml" --out "$work/extend" --workers 1 --no-assess > "$work/extend.txt"
grep -q "one more generation (up to 2)" "$work/extend.txt" || { cat "$work/extend.txt"; exit 1; }
[ "$(tail -n 1 "$work/extend/stats.csv" | cut -d, -f1)" -eq 2 ] || { echo "the run did not extend to 2"; exit 1; }
# The candidates its best was picked among: a header and one row each, the
# last generation's two best (their slots) and the hall's earlier bests
# (no slot), each with the generation it is from.
head -n 1 "$work/extend/validation.csv" | grep -q "^rank,individual,validation,gray,black,black+fog,.*,generation$" &&
  awk -F, 'NR > 1 { if ($2 != "") { slots++; bad += $9 != 2 } else { hall++; bad += $9 >= 2 } }
    END { exit !(slots == 2 && hall >= 1 && !bad) }' "$work/extend/validation.csv" ||
  { cat "$work/extend/validation.csv"; exit 1; }

# Restarts under the adaptive budget: attempts of two generations (gray,
# black), a new population at generations 2 and 4, earlier attempts'
# programs still candidates at the last pick.
sed -e 's/^generations = 3$/generations = 1\nextend_below_validation = 0.99\nextend_to_generations = 4\nrestart_after = 1/' \
  -e 's/^seconds = 3.0$/seconds = 3.0\nvalidation_lines = 2\nvalidation_candidates = 2\nhall_of_fame = 1/' \
  -e "s|^description = .*|description = \"$src/configs/korebot.toml\"|" $config > "$work/restart.toml"
"$korevo" evolve --config "$work/restart.toml" --out "$work/restart" --workers 1 --no-assess > "$work/restart.txt"
[ "$(grep -c "from a new population" "$work/restart.txt")" -eq 2 ] || { cat "$work/restart.txt"; exit 1; }
[ "$(cut -d, -f2 "$work/restart/stats.csv" | tail -n +2 | tr '\n' ' ')" = "gray black gray black gray " ] ||
  { cat "$work/restart/stats.csv"; exit 1; }
awk -F, 'NR > 1 && $2 == "" { from[$9] = 1 } END { exit !(from[1] && from[3]) }' "$work/restart/validation.csv" ||
  { cat "$work/restart/validation.csv"; exit 1; }

# One run a folder: a run started on a folder whose lock another process
# holds (here flock(1)) is refused at once.
mkdir -p "$work/held"
if flock "$work/held/.lock" "$korevo" evolve --config $config --out "$work/held" --no-assess 2> "$work/held.txt" > /dev/null
then echo "two runs in one folder"; exit 1; fi
grep -q "in use by another korevo evolve" "$work/held.txt" || { cat "$work/held.txt"; exit 1; }
[ ! -e "$work/held/checkpoint.json" ] || { echo "the refused run wrote a checkpoint"; exit 1; }

# A damaged checkpoint is refused whole, with a message.
cp -r "$work/one" "$work/damaged"
sed -i '0,/"fitness": 0/s//"fitness": 1/' "$work/damaged/checkpoint.json"
if "$korevo" evolve --resume "$work/damaged" 2> "$work/damaged.txt"; then echo "a damaged checkpoint was accepted"; exit 1; fi
grep -q "checksum mismatch" "$work/damaged.txt" || { cat "$work/damaged.txt"; exit 1; }
head -c 300 "$work/one/checkpoint.json" > "$work/damaged/checkpoint.json"
if "$korevo" evolve --resume "$work/damaged" 2> "$work/truncated.txt"; then echo "a truncated checkpoint was accepted"; exit 1; fi
grep -q "not valid JSON" "$work/truncated.txt" || { cat "$work/truncated.txt"; exit 1; }
# Starting over an existing run is refused; so is changing its seed on resume.
if "$korevo" evolve --config $config --out "$work/one" 2> "$work/again.txt"; then echo "overwrote a run"; exit 1; fi
grep -q "holds a run already" "$work/again.txt"
if "$korevo" evolve --resume "$work/one" --seed 3 2> "$work/seed.txt"; then echo "changed a run's seed"; exit 1; fi
grep -q "cannot change" "$work/seed.txt"
# A bad configuration names its key.
printf 'format = "korevo-evolution 1"\n[evolution]\npopulaton = 3\n' > "$work/bad.toml"
if "$korevo" evolve --config "$work/bad.toml" --out "$work/bad" 2> "$work/bad.txt"; then echo "bad config accepted"; exit 1; fi
grep -q "bad.toml:3:13: evolution.populaton: unknown key" "$work/bad.txt" || { cat "$work/bad.txt"; exit 1; }

# The improved settings (lexicase parents and survivors, branch-first
# variation, oracle shares, lines kept, validation in every stage): still a function of the
# configuration, however the work is spread.
sed -e 's/^\[evaluation\]/[evaluation]\nlines_every = 2\nvalidation_lines = 3\nvalidation_candidates = 3\nvalidation_stages = "every"/' \
    -e 's/^\[evolution\]/[evolution]\nsurvival = "lexicase"/' \
    -e 's|^description = "../../configs/korebot.toml".*|description = "'"$src"'/configs/korebot.toml"|' $config > "$work/improved.toml"
cat >> "$work/improved.toml" <<EOF
[operators]
branch_first = true
parent_selection = "lexicase"
lexicographic_parsimony = true
[initialisation]
gain_share = 0.3
[fitness]
oracle_share = true
[world]
file = "$work/world.toml"
EOF
cp configs/worlds/paper.toml "$work/world.toml"
"$korevo" evolve --config "$work/improved.toml" --out "$work/imp1" --workers 1 --no-assess > "$work/imp1.txt"
grep -q "validation fitness" "$work/imp1/best.kvp" || { echo "no validation"; cat "$work/imp1/best.kvp"; exit 1; }
if [ -z "$skip_repeats" ]; then
  "$korevo" evolve --config "$work/improved.toml" --out "$work/imp2" --workers 2 --no-assess > /dev/null
  same "$work/imp1" "$work/imp2"
  echo "improved settings: 1 thread = 2 threads"
fi
grep -q '"cases"' "$work/imp1/checkpoint.json"
# A checkpoint copied in from another run is refused, not mixed with this
# folder's files.
cp "$work/one/checkpoint.json" "$work/one-checkpoint.json"
cp "$work/imp1/checkpoint.json" "$work/one/checkpoint.json"
if "$korevo" evolve --resume "$work/one" --generations 4 --no-assess 2> "$work/foreign.txt"; then
  echo "resumed a copied-in checkpoint"; exit 1
fi
grep -q "was it copied from another run" "$work/foreign.txt" || { cat "$work/foreign.txt"; exit 1; }
cp "$work/one-checkpoint.json" "$work/one/checkpoint.json"
# A population that cannot fit in memory is refused before anything is allocated.
sed -e 's/^population = .*/population = 100000/' -e 's/^oversize_ratio = .*/oversize_ratio = 100/' \
  "$work/improved.toml" > "$work/huge.toml"
if "$korevo" evolve --config "$work/huge.toml" --out "$work/huge" 2> "$work/huge.txt"; then echo "huge run accepted"; exit 1; fi
grep -q "needs about [0-9]* MiB, more than this machine's" "$work/huge.txt" || { cat "$work/huge.txt"; exit 1; }
# A run is not resumed in another world.
sed -i 's/^gray = 200/gray = 190/' "$work/world.toml"
if "$korevo" evolve --resume "$work/imp1" --generations 4 2> "$work/world.txt"; then echo "resumed in another world"; exit 1; fi
grep -q "is not the one the run started in" "$work/world.txt" || { cat "$work/world.txt"; exit 1; }
# A run judged on other lines than it trains on: the validation, probe,
# paths and assessment are of world.held_out_file's world, and a resume
# with that world changed is refused.
cp "$src/configs/worlds/short-lines.toml" "$work/train.toml"
cp "$src/configs/worlds/paper.toml" "$work/held.toml"
sed -e 's|^file = .*|file = "'"$work"'/train.toml"\nheld_out_file = "'"$work"'/held.toml"|' "$work/improved.toml" \
  > "$work/held-out.toml"
"$korevo" evolve --config "$work/held-out.toml" --out "$work/held" --generations 1 --workers 1 --assess-lines 1 \
  > "$work/held.txt"
world_of() { "$korevo" simulate examples/go-straight.kvp --world "$1" --runs 1 --seconds 0.1 --out "$work/sim-world" |
  sed -n 's/.*, world \([0-9a-f]*\)$/\1/p'; }
held=$(world_of "$work/held.toml") train=$(world_of "$work/train.toml")
[ -n "$held" ] && [ "$held" != "$train" ] || { echo "the two worlds' hashes: '$held' '$train'"; exit 1; }
[ "$(head -n 1 "$work/held/assessment.txt")" = "program best.kvp, world $held" ] ||
  { head -n 1 "$work/held/assessment.txt"; echo "the assessment is not of the held-out world $held"; exit 1; }
grep -q " world=$train " "$work/held/best.kvp" || { echo "the best's provenance is not the training world"; exit 1; }
sed -i 's/^gray = 200/gray = 190/' "$work/held.toml"
if "$korevo" evolve --resume "$work/held" --generations 2 2> "$work/held-resume.txt"; then
  echo "resumed with another held-out world"; exit 1
fi
grep -q "the held-out world .* is not the one the run started with" "$work/held-resume.txt" ||
  { cat "$work/held-resume.txt"; exit 1; }
echo "evolve: ok"

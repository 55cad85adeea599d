#!/usr/bin/env bash
# The example outputs README.md shows are what the commands print: each
# indented block whose first line runs build/host/tools/korevo and that shows
# output lines below it is run (with this build's korevo), and the lines
# shown must appear in its output, in order and together.
# usage: readme_examples.sh KOREVO SOURCE_DIR WORK_DIR
set -euo pipefail
korevo=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
# The commands run in WORK, where their outputs land, with the tree's
# examples, configurations and profiles beside them as in the tree.
for d in examples configs profiles; do ln -s "$src/$d" "$work/$d"; done
cd "$src"
# Blocks of 4-space-indented lines, separated by anything else: block k goes
# to WORK/block-k.txt.
awk -v dir="$work" '
  /^    / { if (!in_block) { n++; in_block = 1 } sub(/^    /, ""); print > (dir "/block-" n ".txt"); next }
  { in_block = 0 }' README.md
checked=0
for block in "$work"/block-*.txt; do
  head -n 1 "$block" | grep -q '^build/host/tools/korevo ' || continue
  [ "$(wc -l < "$block")" -gt 1 ] || continue
  command=$(head -n 1 "$block")
  shown=$(tail -n +2 "$block")
  # shellcheck disable=SC2086
  output=$(cd "$work" && "$korevo" ${command#build/host/tools/korevo } 2>&1) ||
    { echo "README: '$command' failed:"; echo "$output"; exit 1; }
  if ! awk -v shown="$shown" 'BEGIN { n = split(shown, want, "\n") }
       { got[++m] = $0 }
       END { for (s = 1; s + n - 1 <= m; s++) { ok = 1; for (k = 1; k <= n; k++) if (got[s + k - 1] != want[k]) { ok = 0; break }
                                               if (ok) exit 0 }
             exit 1 }' <<< "$output"; then
    echo "README shows for '$command':"; echo "$shown"
    echo "but it prints:"; echo "$output"
    exit 1
  fi
  checked=$((checked + 1))
done
[ $checked -gt 0 ] || { echo "README.md shows no example output"; exit 1; }
echo "README examples: $checked outputs as shown"

#!/usr/bin/env bash
# Checks that keep the structure as docs describe it: nothing in firmware/
# or hal/ includes the desktop, evolver or tools headers (the core and the
# HAL depend on nothing above them), and every relative link in README.md
# and docs/ names a file that exists.
# usage: structure.sh SOURCE_DIR
set -euo pipefail
cd "$1"
status=0
if bad=$(grep -rnE '#include *"korevo/(desktop|evolve)/|#include *"(\.\./)*tools/' firmware hal); then
  echo "firmware/ or hal/ reaches up:"; echo "$bad"; status=1
fi
for doc in README.md docs/*.md; do
  dir=$(dirname "$doc")
  # [text](target) with a relative target, without its #anchor.
  { grep -oE '\]\([^)#[:space:]]+(#[^)]*)?\)' "$doc" || true; } | sed -E 's/^\]\(//; s/\)$//; s/#.*$//' | while read -r target; do
    case "$target" in http://*|https://*|mailto:*|"") continue ;; esac
    [ -e "$dir/$target" ] || { echo "$doc: broken link to $target"; exit 1; }
  done || status=1
done
[ $status -eq 0 ] && echo "structure: ok"
exit $status

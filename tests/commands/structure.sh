#!/usr/bin/env bash
# Checks that keep the structure as docs describe it: nothing in firmware/
# or hal/ includes the desktop, evolver or tools headers (the core and the
# HAL depend on nothing above them), the core opens no file, and every relative link in README.md
# and docs/ names a file that exists, and each #anchor a heading in it.
# usage: structure.sh SOURCE_DIR
set -euo pipefail
cd "$1"
status=0
if bad=$(grep -rnE '#include *"korevo/(desktop|evolve)/|#include *"(\.\./)*tools/' firmware hal); then
  echo "firmware/ or hal/ reaches up:"; echo "$bad"; status=1
fi
# The core parses; it opens no file (firmware/files reads them, bounded).
if bad=$(grep -rnE '<fstream>|std::fopen|[^a-z_]fopen\(|::open\(' firmware/core); then
  echo "firmware/core opens files (read them through korevo/files):"; echo "$bad"; status=1
fi
for doc in README.md docs/*.md; do
  dir=$(dirname "$doc")
  # [text](target) with a relative target, without its #anchor.
  { grep -oE '\]\([^)#[:space:]]+(#[^)]*)?\)' "$doc" || true; } | sed -E 's/^\]\(//; s/\)$//; s/#.*$//' | while read -r target; do
    case "$target" in http://*|https://*|mailto:*|"") continue ;; esac
    [ -e "$dir/$target" ] || { echo "$doc: broken link to $target"; exit 1; }
  done || status=1
done
# A heading's anchor as GitHub makes it: lower case, punctuation dropped,
# spaces as hyphens, -1, -2 ... after a repeated heading.
slugs() {
  awk '/^```/ { code = !code } !code && /^#+ / { sub(/^#+ +/, ""); print }' "$1" | tr 'A-Z' 'a-z' |
    sed -E 's/[^a-z0-9 _-]//g; s/ /-/g' | awk '{ n[$0]++; print (n[$0] > 1 ? $0 "-" (n[$0] - 1) : $0) }'
}
for doc in README.md docs/*.md; do
  dir=$(dirname "$doc")
  { grep -oE '\]\([^)[:space:]]*#[^)]*\)' "$doc" || true; } | sed -E 's/^\]\(//; s/\)$//' | while read -r link; do
    file=${link%%#*} anchor=${link#*#}
    case "$file" in http://*|https://*) continue ;; esac
    target=$doc
    [ -n "$file" ] && target="$dir/$file"
    [ -f "$target" ] || continue  # a missing file is reported above
    slugs "$target" | grep -qxF -- "$anchor" || { echo "$doc: no heading for #$anchor in $target"; exit 1; }
  done || status=1
done
[ $status -eq 0 ] && echo "structure: ok"
exit $status

#!/usr/bin/env bash
# The committed cost profile against what the ARM build executes under qemu:
# entries of every kind of dispatch and small kernels of each family (all 47
# take 1.5 minutes: scripts/estimate-profile.sh re-estimates them). Then the
# check itself: a copy with ROOT's base 30 cycles off is refused, naming ROOT.
# usage: profile_check.sh ESTIMATOR HARNESS QEMU SOURCE_DIR WORK_DIR
set -euo pipefail
estimator=$1 harness=$2 qemu=$3 src=$4 work=$5
rm -rf "$work" && mkdir -p "$work"
profile="$src/profiles/pxa255-estimated.toml"
"$estimator" --harness "$harness" --qemu "$qemu" --check "$profile" \
  --entries ROOT,ADD.SS,ADD.SM,DIV.MM,IfThenElse.M,THRESH,CoGH,EXTRACT,MAX.3,WRITE

awk '/^"ROOT" = /{ match($0, /base = [0-9]+/); b = substr($0, RSTART + 7, RLENGTH - 7);
                    sub(/base = [0-9]+/, "base = " (b + 30)) } { print }' "$profile" > "$work/stale.toml"
grep -q '^"ROOT"' "$work/stale.toml"
if "$estimator" --harness "$harness" --qemu "$qemu" --check "$work/stale.toml" --entries ROOT 2> "$work/stale.err"; then
  echo "a profile with ROOT 30 cycles off was accepted"; exit 1
fi
grep -q '^ROOT: the profile says base' "$work/stale.err" || { echo "the stale entry was not named:"; cat "$work/stale.err"; exit 1; }
echo "profile check: the committed profile agrees with the ARM code; a stale entry is named"

#!/usr/bin/env bash
# The committed cost profile against what the ARM build executes under qemu:
# entries of every kind of dispatch and small kernels of each family (all 52
# take 1.5 minutes: scripts/estimate-profile.sh re-estimates them). Then the
# check itself: a copy with ROOT's base 30 cycles off is refused, naming ROOT.
# Then the charge of the data-dependent kernels against what the ARM code
# executes on a camera-like frame, a THRESH output and a wide input
# (korevo-estimate-profile --measure): within 20%.
# usage: profile_check.sh ESTIMATOR HARNESS QEMU SOURCE_DIR WORK_DIR
set -euo pipefail
estimator=$1 harness=$2 qemu=$3 src=$4 work=$5
rm -rf "$work" && mkdir -p "$work"
profile="$src/profiles/pxa255-estimated.toml"
"$estimator" --harness "$harness" --qemu "$qemu" --check "$profile" \
  --entries ROOT,ADD.SS,ADD.SM,DIV.MM,IfThenElse.M,THRESH,CoGH,EXTRACT,MAX.3,WRITE,MEDIAN.5,STDV.7,CONV.7

awk '/^"ROOT" = /{ match($0, /base = [0-9]+/); b = substr($0, RSTART + 7, RLENGTH - 7);
                    sub(/base = [0-9]+/, "base = " (b + 30)) } { print }' "$profile" > "$work/stale.toml"
grep -q '^"ROOT"' "$work/stale.toml"
if "$estimator" --harness "$harness" --qemu "$qemu" --check "$work/stale.toml" --entries ROOT 2> "$work/stale.err"; then
  echo "a profile with ROOT 30 cycles off was accepted"; exit 1
fi
grep -q '^ROOT: the profile says base' "$work/stale.err" || { echo "the stale entry was not named:"; cat "$work/stale.err"; exit 1; }
measure() {  # expression, baseline: prints the charged / modelled ratio
  "$estimator" --harness "$harness" --qemu "$qemu" --measure "$1" --baseline "$2" --size 48x36 --profile "$profile" \
    > "$work/measure.txt"
  grep -q ' at 48x36: [0-9]* instructions' "$work/measure.txt" || { cat "$work/measure.txt"; exit 1; }
  sed -n 's/.*, \([0-9.]*\) times the modelled cycles/\1/p' "$work/measure.txt"
}
# A camera-like frame and a THRESH output (narrow), 4 times the frame (a wide
# MEDIAN, a barely wide 7x7 STDV) and 40 times it (a wide STDV at every side).
for case in "MEDIAN IMAGE 0.9|IMAGE" "MEDIAN (THRESH IMAGE 100) 0.4|(THRESH IMAGE 100)" \
            "STDV (THRESH IMAGE 100) 0.9|(THRESH IMAGE 100)" "MEDIAN (MUL IMAGE 4) 0.9|(MUL IMAGE 4)" \
            "STDV (MUL IMAGE 4) 0.9|(MUL IMAGE 4)" "STDV (MUL IMAGE 40) 0|(MUL IMAGE 40)"; do
  op=${case%%|*} input=${case#*|}
  ratio=$(measure "(ROOT (MMEAN ($op)) 0)" "(ROOT (MMEAN $input) 0)")
  awk -v r="$ratio" 'BEGIN { exit !(r >= 0.8 && r <= 1.2) }' ||
    { echo "($op): charged $ratio times what the ARM code executes"; exit 1; }
done
if "$estimator" --harness "$harness" --qemu "$qemu" --measure "(ROOT 0 0)" --size 48 2> "$work/size.err"; then
  echo "--size 48 was accepted"; exit 1
fi
grep -q -- "--size 48: expected WxH" "$work/size.err" || { cat "$work/size.err"; exit 1; }
echo "profile check: the committed profile agrees with the ARM code; a stale entry is named; charges follow the data"

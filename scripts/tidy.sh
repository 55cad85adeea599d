#!/usr/bin/env bash
# clang-tidy's checks of .clang-tidy over korevo's own sources, with the host
# build's compile commands (configured if missing). Without arguments every
# source of firmware/, hal/, desktop/, evolve/ and tools/; or the files given.
# Prints the findings and fails when there are any. Minutes on 2 cores.
#   scripts/tidy.sh [FILE...]
set -euo pipefail
cd "$(dirname "$0")/.."
[ -f build/host/compile_commands.json ] || cmake --preset host > /dev/null
if [ $# -eq 0 ]; then
  mapfile -t files < <(git ls-files 'firmware/*.cpp' 'hal/*.cpp' 'desktop/*.cpp' 'evolve/*.cpp' 'tools/*.cpp')
else
  files=("$@")
fi
status=0
for f in "${files[@]}"; do
  # gcc's own warning flags are unknown to clang's front end: not findings.
  found=$(clang-tidy -p build/host --quiet --extra-arg=-Wno-unknown-warning-option "$f" 2> /dev/null |
    grep -E 'warning:|error:' || true)
  if [ -n "$found" ]; then
    echo "$found"
    status=1
  fi
done
[ $status -eq 0 ] && echo "tidy: ${#files[@]} files, no findings"
exit $status

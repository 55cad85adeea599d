#!/usr/bin/env bash
# The C++ sources in the project's style (.clang-format): rewrites them in
# place, or with --check lists the files that differ and fails (the test
# command runs the check).
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t sources < <(git ls-files '*.cpp' '*.hpp' 2> /dev/null || find . -name '*.[ch]pp' -not -path './build/*')
if [ "${1:-}" = "--check" ]; then
  # One clang-format for every file (its start-up is most of a file's time);
  # each violation it reports begins with the file's name.
  rc=0
  report=$(clang-format --style=file --dry-run --Werror "${sources[@]}" 2>&1) || rc=$?
  mapfile -t bad < <(sed -n 's/^\(.*\):[0-9]*:[0-9]*: error: .*\[-Wclang-format-violations\]$/\1/p' <<< "$report" | sort -u)
  if [ "$rc" -ne 0 ] && [ ${#bad[@]} -eq 0 ]; then
    echo "clang-format failed (exit $rc):"; echo "$report"; exit 1
  fi
  if [ ${#bad[@]} -gt 0 ]; then
    echo "not in the project's style (scripts/format.sh rewrites them):"
    printf '  %s\n' "${bad[@]}"
    exit 1
  fi
  echo "format: ${#sources[@]} files in style"
else
  clang-format --style=file -i "${sources[@]}"
fi

#!/usr/bin/env bash
# The C++ sources in the project's style (.clang-format): rewrites them in
# place, or with --check lists the files that differ and fails (the test
# command runs the check).
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t sources < <(git ls-files '*.cpp' '*.hpp' 2> /dev/null || find . -name '*.[ch]pp' -not -path './build/*')
if [ "${1:-}" = "--check" ]; then
  bad=()
  for f in "${sources[@]}"; do
    clang-format --style=file --dry-run --Werror "$f" > /dev/null 2>&1 || bad+=("$f")
  done
  if [ ${#bad[@]} -gt 0 ]; then
    echo "not in the project's style (scripts/format.sh rewrites them):"
    printf '  %s\n' "${bad[@]}"
    exit 1
  fi
  echo "format: ${#sources[@]} files in style"
else
  clang-format --style=file -i "${sources[@]}"
fi

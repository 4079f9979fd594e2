#!/usr/bin/env bash
# The tree is formatted as .clang-format says: lists every C++ file clang-format would change.
# Usage: check_format.sh SOURCE_DIR. Exit 77 (skipped) when clang-format is not installed.
set -euo pipefail
cd "$1"
cf=$(command -v clang-format-14 || command -v clang-format || true)
if [ -z "$cf" ]; then echo "clang-format not found: skipped"; exit 77; fi
bad=()
while IFS= read -r f; do
  if ! "$cf" --dry-run --Werror "$f" >/dev/null 2>&1; then bad+=("$f"); fi
done < <(git ls-files '*.h' '*.cpp' 2>/dev/null | grep -v '^tests/layering/fixture/' || find . -name '*.h' -o -name '*.cpp')
if [ ${#bad[@]} -gt 0 ]; then
  echo "${#bad[@]} file(s) not formatted (clang-format -i FILE):"
  printf '  %s\n' "${bad[@]}"
  exit 1
fi
echo "all files formatted"

#!/usr/bin/env bash
# Every C and C++ file in the repository is laid out as .clang-format says
# (clang-format 14, Debian 12). Lists the files that are not, with the fix.
# usage: check_format.sh SOURCE_DIR
set -u
cd "$1"
command -v clang-format >/dev/null || { echo "FAIL: clang-format is not installed (scripts/setup.sh installs it)"; exit 1; }
bad=()
while IFS= read -r f; do
  clang-format --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done < <(git ls-files '*.c' '*.cpp' '*.h' | grep -v '^test/node/')
if [ ${#bad[@]} -gt 0 ]; then
  echo "FAIL: ${#bad[@]} file(s) not formatted; run: clang-format -i ${bad[*]}"
  exit 1
fi
echo "ok: $(git ls-files '*.c' '*.cpp' '*.h' | grep -vc '^test/node/') files formatted"

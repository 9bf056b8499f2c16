#!/bin/sh
# Every C++ source of the project matches .clang-format (clang-format 14, Debian's clang-format).
# Exit 0 when all match, 1 with the offending files listed (fix: the same command with --fix).
#   scripts/check_format.sh [--fix]
set -eu
cd "$(dirname "$0")/.."
if ! command -v clang-format > /dev/null; then
  echo "clang-format is not installed (Debian package clang-format; .ci/deps installs it)" >&2
  exit 1
fi
files=$(find common dem coarse_grain analysis continuum coupling app tests bench -name '*.cpp' -o -name '*.hpp' | grep -v '^tests/data/' | sort)
if [ "${1:-}" = --fix ]; then
  echo "$files" | xargs clang-format -i
  exit 0
fi
bad=""
for f in $files; do
  clang-format --dry-run -Werror "$f" > /dev/null 2>&1 || bad="$bad $f"
done
if [ -n "$bad" ]; then
  echo "not formatted as .clang-format says (run scripts/check_format.sh --fix):" >&2
  for f in $bad; do echo "  $f" >&2; done
  exit 1
fi
echo "$(echo "$files" | wc -l) sources match .clang-format"

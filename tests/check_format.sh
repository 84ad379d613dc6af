#!/usr/bin/env bash
# Every C source and header against .clang-format (clang-format 14, as
# Debian 12 ships it).  Lists the files that differ and how to fix them;
# exit 77 (skipped) when clang-format is not installed.
set -euo pipefail
cd "$(dirname "$0")/.."
fmt=""
for c in clang-format-14 clang-format; do
  if command -v "$c" > /dev/null; then fmt=$c; break; fi
done
if [ -z "$fmt" ]; then
  echo "check_format: SKIPPED: no clang-format (on Debian: apt-get install clang-format)"
  exit 77
fi
bad=0
while IFS= read -r -d '' f; do
  if ! "$fmt" --style=file --dry-run --Werror "$f" > /dev/null 2>&1; then
    echo "not formatted: $f"
    bad=$((bad + 1))
  fi
done < <(find src include tests -name '*.[ch]' -print0 | sort -z)
if [ "$bad" -gt 0 ]; then
  echo "check_format: $bad file(s) differ from .clang-format; fix with: $fmt -i --style=file FILE"
  exit 1
fi
echo "check_format: every C file is formatted"

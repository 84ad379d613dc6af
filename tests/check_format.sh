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
# one run over every file: its warnings name the files that differ
mapfile -d '' files < <(find src include tests -name '*.[ch]' -print0 | sort -z)
bad=$("$fmt" --style=file --dry-run --Werror "${files[@]}" 2>&1 |
      sed -n 's/^\([^:]*\.[ch]\):[0-9]*:[0-9]*: error: code should be clang-formatted.*/\1/p' |
      sort -u || true)
if [ -n "$bad" ]; then
  printf 'not formatted: %s\n' $bad
  echo "check_format: $(printf '%s\n' $bad | wc -l) file(s) differ from .clang-format;" \
       "fix with: $fmt -i --style=file FILE"
  exit 1
fi
echo "check_format: all ${#files[@]} C files are formatted"

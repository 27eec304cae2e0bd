#!/usr/bin/env bash
# Every C++ file of the repository is laid out as .clang-format says (clang-format --dry-run).
# Usage: format_test.sh SOURCE_DIR CLANG_FORMAT
set -euo pipefail
source="$1" clang_format="$2"
cd "$source"
mapfile -t files < <(find . \( -name 'build*' -o -name node_modules -o -name '.git' \) -prune -o \
  \( -name '*.cpp' -o -name '*.hpp' \) -print | sort)
if out=$("$clang_format" --dry-run --Werror "${files[@]}" 2>&1); then
  echo "${#files[@]} files checked: all laid out as .clang-format says"
  exit 0
fi
bad=$(printf '%s\n' "$out" | grep -o '^[^:]*\.[ch]pp' | sort -u)
printf '%s\n' "$bad" | sed "s|\$|: not as .clang-format lays it out (fix: $clang_format -i FILE)|" >&2
echo "${#files[@]} files checked, $(printf '%s\n' "$bad" | wc -l) not laid out as .clang-format says" >&2
exit 1

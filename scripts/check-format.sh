#!/usr/bin/env bash
# Fails when a C or C++ source differs from .clang-format (Debian 12's clang-format 14).
# Fix with: clang-format -i <file> (or every file: scripts/check-format.sh --fix).
set -euo pipefail
cd "$(dirname "$0")/.."
# Tracked files and new ones git does not ignore (a file about to be added is checked too).
mapfile -t files < <(git ls-files --cached --others --exclude-standard '*.c' '*.h' '*.cpp' '*.hpp' '*.inc')
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
clang-format --dry-run --Werror "${files[@]}"
echo "check-format: ${#files[@]} files match .clang-format"

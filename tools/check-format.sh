#!/usr/bin/env bash
# Fails when a tracked C++ file differs from .clang-format (clang-format 14, Debian 12).
# Fix with: git ls-files '*.cpp' '*.hpp' '*.h' | xargs clang-format -i
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format >/dev/null || { echo "check-format: clang-format is not installed" >&2; exit 1; }
out=$(git ls-files '*.cpp' '*.hpp' '*.h' | xargs clang-format --dry-run 2>&1 || true)
if [ -n "$out" ]; then
  echo "$out" | grep "warning:" | sed 's/:[0-9]*:[0-9]*: warning.*//' | sort -u | sed 's/^/check-format: not formatted: /' >&2
  echo "check-format: run  git ls-files '*.cpp' '*.hpp' '*.h' | xargs clang-format -i" >&2
  exit 1
fi
echo "check-format: every tracked C++ file follows .clang-format"

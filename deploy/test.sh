#!/usr/bin/env bash
# Runs every check of the project on a built tree: clang-format (Google style, 100 columns) and
# the whole CTest suite (unit, integration and multi-process tests).
set -euo pipefail
cd "$(dirname "$0")/.."
echo "== clang-format"
git ls-files '*.cc' '*.h' | xargs clang-format --dry-run --Werror
echo "== tests"
ctest --test-dir build --output-on-failure -j 2

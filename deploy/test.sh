#!/usr/bin/env bash
# Runs every check of the project on a built tree: clang-format (Google style, 100 columns), the
# CTest suite (unit, integration, multi-process and Slurm tests; the soak test is run on its own:
# `ctest --test-dir build -L soak`) and a short libFuzzer run of each fuzz target.
set -euo pipefail
cd "$(dirname "$0")/.."
echo "== clang-format"
git ls-files '*.cc' '*.h' | xargs clang-format --dry-run --Werror
echo "== tests"
ctest --test-dir build --output-on-failure -j 2 -LE soak
echo "== fuzz (20 s per target)"
./deploy/fuzz.sh 20

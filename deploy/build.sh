#!/usr/bin/env bash
# Configures and builds stitchlab into ./build (Ninja, RelWithDebInfo, two jobs: this machine
# class has two cores, and more parallel compiles only swap).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
cmake --build build -j "${STITCHLAB_JOBS:-2}"

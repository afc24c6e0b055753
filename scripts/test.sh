#!/usr/bin/env bash
# Installs what is missing, configures and builds pebblepack (Release, in build/) and runs the
# whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
ctest --test-dir build --output-on-failure -j2

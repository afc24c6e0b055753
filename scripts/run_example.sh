#!/usr/bin/env bash
# Installs the dependencies, builds pebblepack and packs the 5000-sphere example into out/.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
./build/pebblepack pack examples/periodic_mono.toml

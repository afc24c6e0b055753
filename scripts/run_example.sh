#!/usr/bin/env bash
# Installs the dependencies, builds pebblepack and packs the paper's X-ray cylinder (examples/xray_cylinder.toml) into out/.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
./build/pebblepack pack examples/xray_cylinder.toml

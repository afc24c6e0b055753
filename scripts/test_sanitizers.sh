#!/usr/bin/env bash
# Builds pebblepack with AddressSanitizer and UndefinedBehaviorSanitizer (the CMake preset
# "sanitize", in build-sanitize/) and runs the whole test suite with it. Any sanitizer report
# (memory error, leak, undefined behaviour) aborts the process and fails its test.
# Needs what scripts/setup.sh installs. About 7 minutes to build and 2.5 to test on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
cmake --preset sanitize
cmake --build build-sanitize -j2
ctest --test-dir build-sanitize --output-on-failure -j2

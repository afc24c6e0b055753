#!/usr/bin/env bash
# Packs every bundled example (analysis and figures included), analyses the X-ray cylinder again
# with `analyze`, converts one packing to every export format, and prints the SHA-256 of every
# file written, one line each, sorted: two builds that print the same lines write the same
# bytes. summary.json and analysis.json are hashed with their wall-time fields removed (the only
# fields that differ from run to run). For refactors that must not change any output:
#   scripts/output_hashes.sh build > before.txt; ...; scripts/output_hashes.sh build > after.txt
#   diff before.txt after.txt
set -euo pipefail
build=$(realpath "${1:-build}")
cd "$(dirname "$0")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for config in examples/*.toml; do
  name=$(basename "$config" .toml)
  [ "$name" = analyze_xray_cylinder ] && continue
  "$build/pebblepack" pack "$config" -o "$work/$name" -q || echo "$name: exit $?" >&2
done
"$build/pebblepack" analyze "$work/xray_cylinder/packing.csv" -c examples/analyze_xray_cylinder.toml \
  -o "$work/analyze_xray" -q
mkdir -p "$work/convert"
for format in lammps liggghts yade vtk csv; do
  "$build/pebblepack" convert "$work/xray_cylinder/packing.csv" --to "$format" \
    -c examples/xray_cylinder.toml -o "$work/convert/xray.$format" -q
done
cd "$work"
find . -type f | sort | while read -r file; do
  case "$file" in
    *.json) sed -E '/"(wall_seconds|wall_time|seconds)"/d' "$file" | sha256sum | sed "s|-|$file|" ;;
    *) sha256sum "$file" ;;
  esac
done

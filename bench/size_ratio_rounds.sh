#!/usr/bin/env bash
# The wide-size-ratio benchmark of docs/performance.md: binary mixtures (phi_L = 0.7) at size
# ratios 7, 15 and 20 against equal spheres, N = 40 000, delta = 1e-3, in a periodic box. This
# machine's timings drift by 20-40 % within minutes, so the cases run in rounds, one process
# each, equal spheres first in every round; each mixture's cost is reported per round as a
# multiple of that round's equal-sphere ns per iteration, with the median over the rounds.
# Usage: bench/size_ratio_rounds.sh [BUILD_DIR] [ROUNDS]   (defaults: build, 7)
# Build first (Release): cmake -S . -B build && cmake --build build -j2 --target bench_pack
set -euo pipefail
cd "$(dirname "$0")/.."
bench="${1:-build}/bench/bench_pack"
rounds="${2:-7}"
cases=("--mono 40000 1e-3" "--binary 40000 1e-3 20 0.7" "--binary 40000 1e-3 15 0.7"
       "--binary 40000 1e-3 7 0.7")
for ((r = 1; r <= rounds; ++r)); do
  for c in "${cases[@]}"; do
    # shellcheck disable=SC2086
    "$bench" $c | grep -E '^(equal|binary)' | sed -E "s/^/round $r /"
  done
done | tee /dev/stderr | awk '
  {
    label = $3 == "equal" ? "equal" : "ratio " $5
    for (i = 1; i <= NF; ++i) if ($i ~ /^ns\/iter=/) { split($i, kv, "="); ns = kv[2] }
    if (label == "equal") equal[$2] = ns; else ratios[label] = ratios[label] " " sprintf("%.2f", ns / equal[$2])
    if (label == "equal") equals = equals " " ns
  }
  function median(list,   v, n, i, j, t) {
    n = split(list, v, " ")
    for (i = 1; i <= n; ++i) for (j = i + 1; j <= n; ++j) if (v[j] + 0 < v[i] + 0) { t = v[i]; v[i] = v[j]; v[j] = t }
    return n % 2 ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2
  }
  END {
    printf "equal spheres: median %.0f ns/iteration over the rounds\n", median(equals)
    split("7 15 20", order, " ")
    for (k = 1; k <= 3; ++k) {
      label = "ratio " order[k]
      printf "%s: per round%s x equal; median %.2f x\n", label, ratios[label], median(ratios[label])
    }
  }'

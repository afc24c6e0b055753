#!/usr/bin/env bash
# Builds the readers' libFuzzer harnesses (the CMake preset "fuzz", clang++ with AddressSanitizer
# and UndefinedBehaviorSanitizer, in build-fuzz/) and runs each on a scratch copy of its seed
# corpus (fuzz/corpus/<harness>/, never modified here) for FUZZ_SECONDS (default 60), two at a
# time. Fails if any harness reports a crash, a sanitizer error, a leak, a timeout (10 s for one
# input) or running out of memory (2 GB); the input that did it is left in the scratch folder
# (printed) and the log shown. Needs what scripts/setup.sh installs. docs/reliability.md.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds="${FUZZ_SECONDS:-60}"
jobs="${FUZZ_JOBS:-2}"               # harnesses run at a time
build_jobs="${FUZZ_BUILD_JOBS:-2}"
harnesses=(fuzz_config fuzz_stl fuzz_packing_csv fuzz_text_readers fuzz_checkpoint)

cmake --preset fuzz
cmake --build build-fuzz -j"${build_jobs}" --target pebblepack_fuzzers

scratch="$(mktemp -d "${TMPDIR:-/tmp}/pebblepack-fuzz-XXXXXX")"
echo "test_fuzz: ${seconds} s per harness, ${jobs} at a time, in ${scratch}"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

run_one() {
  local name="$1"
  local dir="${scratch}/${name}"
  mkdir -p "${dir}/corpus" "${dir}/artifacts"
  cp fuzz/corpus/"${name}"/* "${dir}/corpus/"
  local dict=()
  if [ -f "fuzz/${name}.dict" ]; then dict=(-dict="fuzz/${name}.dict"); fi
  if build-fuzz/fuzz/"${name}" "${dict[@]}" -max_total_time="${seconds}" -timeout=10 \
       -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="${dir}/artifacts/" \
       "${dir}/corpus" >"${dir}/log" 2>&1; then
    echo "test_fuzz: ${name}: $(grep -E '^#[0-9]+.*DONE' "${dir}/log" | tail -1)"
  else
    echo "test_fuzz: ${name}: FAILED (log ${dir}/log, input in ${dir}/artifacts/)"
    tail -60 "${dir}/log"
    return 1
  fi
}

failed=0
pids=()
for name in "${harnesses[@]}"; do
  run_one "${name}" &
  pids+=($!)
  if [ "${#pids[@]}" -ge "${jobs}" ]; then
    wait "${pids[0]}" || failed=1
    pids=("${pids[@]:1}")
  fi
done
for pid in "${pids[@]}"; do wait "${pid}" || failed=1; done

if [ "${failed}" -ne 0 ]; then
  echo "test_fuzz: a harness failed; inputs kept in ${scratch}"
  exit 1
fi
rm -rf "${scratch}"
echo "test_fuzz: no crash, leak, timeout or out-of-memory"

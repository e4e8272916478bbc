#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ with clang 14 in their own build folder and runs each
# for a bounded time from a freshly generated seed corpus (plus whatever corpus earlier runs
# kept there). Fails on any crash, hang (> 10 s on one input), leak, out-of-memory or sanitizer
# report; the input that triggered it is left in $BUILD/artifacts/<harness>/.
#
# Usage: bash scripts/fuzz.sh [SECONDS_PER_HARNESS=60] [HARNESS...]   (harnesses: gltf obj rays)
# Env:   FUZZ_BUILD_DIR (default build-fuzz), FUZZ_CXX (default clang++-14), FUZZ_JOBS (default 2)
set -euo pipefail
cd "$(dirname "$0")/.."

secs=${1:-60}
shift || true
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(gltf obj rays)
build=${FUZZ_BUILD_DIR:-build-fuzz}
cxx=${FUZZ_CXX:-clang++-14}

echo "== fuzz: build ($cxx, $build)"
cmake -S fuzz -B "$build" -G Ninja -DCMAKE_CXX_COMPILER="$cxx" >/dev/null
ninja -C "$build" -j"${FUZZ_JOBS:-2}" make_seeds $(printf '%s_fuzzer ' "${harnesses[@]}")

seeds=$build/seeds
rm -rf "$seeds"
"$build/make_seeds" "$seeds"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
for h in "${harnesses[@]}"; do
  corpus=$build/corpus/$h
  artifacts=$build/artifacts/$h
  log=$build/fuzz-$h.log
  mkdir -p "$corpus" "$artifacts"
  dict=()
  [ -f "fuzz/$h.dict" ] && dict=(-dict="fuzz/$h.dict")
  echo "== fuzz: $h for ${secs}s ($(ls "$seeds/$h" | wc -l) seeds, $(ls "$corpus" | wc -l) kept inputs)"
  # New inputs go to the first folder (kept between runs); the seeds are read only.
  if "$build/${h}_fuzzer" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
       -print_final_stats=1 -artifact_prefix="$artifacts/" "${dict[@]}" "$corpus" "$seeds/$h" >"$log" 2>&1; then
    grep -E '^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)|^#[0-9]+ *DONE' "$log" | tr '\n' ' '
    echo "corpus $(ls "$corpus" | wc -l) files"
  else
    echo "!! fuzz: $h FAILED (log $log, inputs in $artifacts):"
    grep -E 'ERROR|runtime error|Test unit written|SUMMARY' "$log" | head -20 || true
    tail -40 "$log"
    status=1
  fi
done
[ $status -eq 0 ] && echo "== fuzz: no findings"
exit $status

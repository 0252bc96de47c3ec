#!/usr/bin/env bash
# Builds the fuzz preset (clang++, ASan + UBSan, libFuzzer) and runs each harness of tests/fuzz for
# SECONDS (default 600) from its committed seeds, one after another, then prints per harness the
# executions, the corpus size, the findings (crash-*, leak-*, timeout-*, oom-* files) and the slow
# units (inputs over 10 s).
# Usage: scripts/fuzz.sh [seconds] [harness ...]
# The grown corpora and any findings stay in build/fuzz/long/<harness>/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
shift || true
harnesses=("$@")
[ "${#harnesses[@]}" -gt 0 ] || harnesses=(fuzz_safetensors fuzz_track_reader fuzz_track_buffer fuzz_spec_graph fuzz_models)
scripts/install-deps.sh
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz
declare -A seeds_extra=([fuzz_track_reader]="tests/data/malformed/test tests/data/synthetic/test")
# Seconds one input may take (tests/fuzz/CMakeLists.txt says why spec_graph needs more).
declare -A input_timeout=([fuzz_spec_graph]=120 [fuzz_models]=60)
for h in "${harnesses[@]}"; do
  out=build/fuzz/long/${h}
  mkdir -p "${out}/corpus" "${out}/findings"
  echo "=== ${h}: ${seconds} s ==="
  # shellcheck disable=SC2086
  ASAN_OPTIONS=abort_on_error=1:strict_string_checks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    build/fuzz/tests/fuzz/${h} -max_total_time="${seconds}" -timeout="${input_timeout[${h}]:-20}" -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="${out}/findings/" "${out}/corpus" "tests/fuzz/corpus/${h}" ${seeds_extra[${h}]:-} \
    > "${out}/log" 2>&1 || echo "${h}: exit status $? (see ${out}/log)"
  runs=$(grep -a -o 'stat::number_of_executed_units: *[0-9]*' "${out}/log" | grep -o '[0-9]*$' || echo "?")
  # Findings are crash-, leak-, timeout- and oom- files; slow-unit- files are inputs that took over
  # 10 s (libFuzzer's -report_slow_units), worth a look but not failures.
  findings=$(find "${out}/findings" -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l)
  slow=$(find "${out}/findings" -type f -name 'slow-unit-*' | wc -l)
  echo "${h}: ${runs} executions, corpus $(ls "${out}/corpus" | wc -l) inputs, findings: ${findings}, slow units: ${slow}"
done

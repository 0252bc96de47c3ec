#!/usr/bin/env bash
# Speed of the generated models against the C++ float reference and our PyTorch reference (eager,
# one thread), measured in one session on this machine, plus this core's peak FLOP rates and the
# generated footprints. One table of times and ratios per model family and build directory:
#   mcsgcn   the generated Multiclass-SGCN (official SDD checkpoint, MaxAgents 64), bench/bench_models.cpp
#   uniedge  the generated UniEdge (official ETH checkpoint, MaxAgents 64), bench/bench_uniedge.cpp,
#            with the deployable protocol's whole cost per scene (retrieval + K forwards + sampling)
#   scripts/bench-models.sh [build dir ...]   (default: build/release, and build/release-v3 when
#                                             this CPU has AVX2)
#   BENCH_FAMILIES="uniedge" scripts/bench-models.sh   (only some families; default: both)
#   BENCH_ROUNDS=1 ...                                 (a quick try of the script itself)
# The machine's speed drifts (a VM: one process's median moves by up to 40% from one launch to
# the next), so the measurements run in 4 interleaved rounds — each a fresh PyTorch process, then
# each build's benchmarks — and every number is the fastest of its 4 round medians, the same
# statistic on both sides of a ratio; the ratios to PyTorch of each round's pair (adjacent in
# time) are printed as a range beside them. Builds the benchmarks if needed (configuring a missing
# preset build/<preset>); needs ../shared/checkpoints and Debian's PyTorch
# (scripts/install-training-deps.sh).
# ONNX Runtime joins every family's rounds as a peer when Node.js is there: the PyTorch reference
# exported per model and n (trajmicro_train.export_onnx) and run by scripts/onnxruntime-timing.js
# (CPU provider, one thread), its outputs checked against PyTorch's first; without Node it is
# skipped with a message.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/bench-builds.sh
read -r -a families <<< "${BENCH_FAMILIES:-mcsgcn uniedge}"
declare -A binary=([mcsgcn]=trajmicro_bench_models [uniedge]=trajmicro_bench_uniedge)
out=$(mktemp -d)
for build in "${builds[@]}"; do
  [ -d "$build" ] || cmake --preset "$(basename "$build")" >/dev/null
  for family in "${families[@]}"; do cmake --build "$build" --target "${binary[$family]}" >/dev/null; done
done
rounds=${BENCH_ROUNDS:-4}  # fewer only to try the script: the statistics assume 4
# Installs onnxruntime-node, exports build/onnx and checks every output against PyTorch (a
# mismatch stops the benchmark here); prints nothing on stdout when it skips.
ort=0
scripts/onnxruntime-timing.sh 5 > "$out/ort_check.json"
if [ -s "$out/ort_check.json" ]; then ort=1; fi
for r in $(seq 0 $((rounds - 1))); do
  for family in "${families[@]}"; do
    # UniEdge's forward is ~20x Multiclass-SGCN's: fewer PyTorch repeats keep a round short.
    repeats=200
    [ "$family" = mcsgcn ] || repeats=30
    (cd training && /usr/bin/python3 -m trajmicro_train.timing --model "$family" --json --one-thread \
        --repeats "$repeats") > "$out/torch_${family}_$r.json"
    if [ "$ort" = 1 ]; then
      NODE_PATH="$PWD/build/onnxruntime/node_modules" node scripts/onnxruntime-timing.js build/onnx "$repeats" 1e-4 \
          "$family" > "$out/ort_${family}_$r.json"
    fi
    for i in "${!builds[@]}"; do
      "${builds[$i]}/bench/${binary[$family]}" --benchmark_format=json --benchmark_min_time=0.2 \
          --benchmark_repetitions=3 --benchmark_report_aggregates_only=true > "$out/cpp_${family}_${i}_$r.json"
    done
  done
done
for family in "${families[@]}"; do
  for i in "${!builds[@]}"; do
    flags=$(grep -m1 -E '^CMAKE_CXX_FLAGS:' "${builds[$i]}/CMakeCache.txt" | cut -d= -f2-)
    echo "=== ${family}, ${builds[$i]}: CMAKE_CXX_FLAGS='${flags}', Release (-O3), -ffp-contract=off"
    /usr/bin/python3 scripts/lib/bench_models_table.py "$family" "$rounds" "$out"/cpp_"${family}"_"${i}"_*.json \
        "$out"/torch_"${family}"_*.json $(ls "$out"/ort_"${family}"_*.json 2>/dev/null)
  done
done
rm -rf "$out"

#!/usr/bin/env bash
# Each hand-tuned kernel against its scalar reference (bench/bench_kernels.cpp: every kernel of
# tests/support/kernel_cases.hpp at its hot model shape for n = 8 and 32 agents), one table per build
# directory given: the fastest of 3 repetitions' times of each, and reference / fast.
#   scripts/bench-kernels.sh [build dir ...]   (default: build/release, and build/release-v3 when
#                                              this CPU has AVX2)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/bench-builds.sh
for build in "${builds[@]}"; do
  [ -d "$build" ] || cmake --preset "$(basename "$build")" >/dev/null
  cmake --build "$build" --target trajmicro_bench_kernels >/dev/null
  flags=$(grep -m1 -E '^CMAKE_CXX_FLAGS:' "${build}/CMakeCache.txt" | cut -d= -f2-)
  echo "=== ${build}: CMAKE_CXX_FLAGS='${flags}', Release (-O3), -ffp-contract=off"
  "${build}/bench/trajmicro_bench_kernels" --benchmark_format=json --benchmark_min_time=0.2 \
      --benchmark_repetitions=3 2>/dev/null | /usr/bin/python3 -c '
import json, re, sys
best = {}
for b in json.load(sys.stdin)["benchmarks"]:
    if b.get("run_type") != "iteration":
        continue
    kernel, variant, n = b["run_name"].split("/")
    key = (kernel, n, b.get("label", ""))
    side = "ref" if variant == "reference" else "fast"  # fast: <namespace>__<isa>
    t = b["real_time"]  # ns
    flops = b.get("FLOP/s", 0.0) * b["cpu_time"] * 1e-9  # the counter is a rate over CPU time
    cur = best.setdefault(key, {})
    if side not in cur or t < cur[side][0]:
        cur[side] = (t, flops / t)
print("%-48s %12s %9s %10s %12s" % ("kernel, shape", "reference ns", "fast ns", "ref / fast", "fast GFLOP/s"))
for (name, n, shape), v in best.items():
    r, f = v["ref"][0], v["fast"][0]
    print("%-48s %12.0f %9.0f %9.2fx %12.2f" % (shape, r, f, r / f, v["fast"][1]))
'
done

#!/usr/bin/env bash
# Each hand-tuned kernel against its scalar reference (bench/bench_kernels.cpp: the shapes of the
# generated Multiclass-SGCN at n = 32 and the 8 x 8 temporal images), one table per build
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
    m = re.match(r"BM_(\w+)<(true|false)>(?:/(\d+))?", b["run_name"])
    key = (m.group(1), m.group(3) or "")
    side = "fast" if m.group(2) == "true" else "ref"
    t = b["real_time"]  # ns
    flops = b.get("FLOP/s", 0.0) * b["cpu_time"] * 1e-9  # the counter is a rate over CPU time
    cur = best.setdefault(key, {})
    if side not in cur or t < cur[side][0]:
        cur[side] = (t, flops / t)
print("%-18s %4s %12s %9s %10s %12s" % ("kernel", "arg", "reference ns", "fast ns", "ref / fast", "fast GFLOP/s"))
for (name, arg), v in best.items():
    r, f = v["ref"][0], v["fast"][0]
    print("%-18s %4s %12.0f %9.0f %9.2fx %12.2f" % (name, arg, r, f, r / f, v["fast"][1]))
'
done

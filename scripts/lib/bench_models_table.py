"""One model family's table from bench-models.sh's interleaved rounds: argv = family, rounds, the
C++ benchmark JSON of each round, then PyTorch's (timing.py) of each round, then (when present)
ONNX Runtime's (scripts/onnxruntime-timing.js) of each round."""
import json, sys
family, rounds = sys.argv[1], int(sys.argv[2])
cpp_runs = [json.load(open(a)) for a in sys.argv[3:3 + rounds]]
torch_runs = [json.load(open(a)) for a in sys.argv[3 + rounds:3 + 2 * rounds]]
ort_runs = [json.load(open(a)) for a in sys.argv[3 + 2 * rounds:3 + 3 * rounds]]
torch = torch_runs[0]
def cpp_round(run):
    ms, rate, counters = {}, {}, {}
    for b in run["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        name = b["run_name"]
        ms[name] = b["real_time"] / 1e6 if b["time_unit"] == "ns" else b["real_time"]
        rate[name] = b.get("FLOP/s", 0.0)
        counters[name] = b
    return ms, rate, counters
per_round = [cpp_round(run) for run in cpp_runs]
ms = {k: min(r[0][k] for r in per_round) for k in per_round[0][0]}
rate = {k: max(r[1][k] for r in per_round) for k in per_round[0][1]}
counters = per_round[0][2]
py_rounds = [{r["agents"]: r["median_ms"] for r in run["results"] if r["threads"] == 1} for run in torch_runs]
py = {n: min(run[n] for run in py_rounds) for n in py_rounds[0]}
ort_rounds = [{r["agents"]: r["median_ms"] for r in run["results"]} for run in ort_runs]
ort = {n: min(run[n] for run in ort_rounds) for n in ort_rounds[0]} if ort_rounds else {}
ctx = cpp_runs[0]["context"]
print(f"{family} ({torch['weights']}); machine: {ctx.get('host_name')}, {ctx.get('num_cpus')} CPUs @ {ctx.get('mhz_per_cpu')} MHz; {rounds} interleaved rounds, "
      f"each number the fastest of its {rounds} round medians (C++: median of 3 repetitions; PyTorch {torch['torch']}, 1 thread: "
      f"median of {torch['repeats']} forwards in a fresh process)")
print("round medians, generated (ms) / PyTorch (ms): "
      + "; ".join(f"n={n}: " + "/".join(f"{r[0][f'BM_GeneratedFast/{n}']:.3f}" for r in per_round) + " | "
                  + "/".join(f"{run[n]:.2f}" for run in py_rounds) for n in (4, 32)))
if ort_runs:
    o = ort_runs[0]
    print(f"ONNX Runtime {o['onnxruntime']} (Node {o['node']}, CPU provider, 1 intra-op and 1 inter-op thread, all graph "
          f"optimisations; median of {o['repeats']} runs, fastest of {len(ort_runs)} rounds); outputs against PyTorch, "
          "largest absolute difference: " + ", ".join(f"n={r['agents']}: {r['max_abs_difference_to_torch']:.2e}"
                                                     for r in o["results"]))
    print("round medians, generated (ms) / ONNX Runtime (ms): "
          + "; ".join(f"n={n}: " + "/".join(f"{r[0][f'BM_GeneratedFast/{n}']:.3f}" for r in per_round) + " | "
                      + "/".join(f"{run[n]:.3f}" for run in ort_rounds) for n in (4, 32)))
# The core's arithmetic peak is its widest FMA: AVX-512's where the core has it (the probes skip
# themselves, and report no rate, on a core without).
peak_fma16, peak_muladd16 = rate.get("BM_PeakFma16", 0.0), rate.get("BM_PeakMulAdd16", 0.0)
peak_fma = max(rate.get("BM_PeakFma", 0.0), peak_fma16)
peak_muladd = rate.get("BM_PeakMulAdd", 0.0)
print(f"peak FLOP/s (fastest round): AVX2 FMA {rate.get('BM_PeakFma', 0.0)/1e9:.1f} G, SSE2 mul+add "
      f"{peak_muladd/1e9:.1f} G" + (f", AVX-512 FMA {peak_fma16/1e9:.1f} G, AVX-512 mul+add {peak_muladd16/1e9:.1f} G"
                                    if peak_fma16 else "") + f"; % FMA peak below is of {peak_fma/1e9:.1f} G")
print(f"{'n':>3} {'MFLOP':>7} {'generated ms':>12} {'ref-kernels ms':>14} {'float ref ms':>12} {'PyTorch ms':>10}"
      f" {'vs float ref':>12} {'vs PyTorch':>10} {'paired rounds':>13} {'GFLOP/s':>8} {'% FMA peak':>10} {'TSC Mcycles':>11}"
      + (f" {'ONNX RT ms':>10} {'vs ONNX RT':>10} {'paired rounds':>13}" if ort else ""))
for n in (2, 4, 8, 16, 32, 64):
    g = ms[f"BM_GeneratedFast/{n}"]
    r = ms[f"BM_GeneratedReferenceKernels/{n}"]
    f = ms[f"BM_FloatReference/{n}"]
    mflop = counters[f"BM_GeneratedFast/{n}"]["MFLOP"]
    gf = mflop * 1e6 / (g * 1e-3)
    p = py[n]
    paired = [run[n] / rr[0][f"BM_GeneratedFast/{n}"] for run, rr in zip(py_rounds, per_round)]
    tsc = min(rr[2][f"BM_GeneratedFast/{n}"]["tsc_cycles"] for rr in per_round)
    print(f"{n:3d} {mflop:7.2f} {g:12.3f} {r:14.3f} {f:12.3f} {p:10.3f} {f/g:11.2f}x"
          f" {p/g:9.2f}x {min(paired):6.1f}-{max(paired):4.1f}x {gf/1e9:8.2f} {100*gf/peak_fma if peak_fma else float('nan'):9.1f}%"
          f" {tsc/1e6:11.3f}", end="")
    if ort:
        paired_ort = [run[n] / rr[0][f"BM_GeneratedFast/{n}"] for run, rr in zip(ort_rounds, per_round)]
        print(f" {ort[n]:10.3f} {ort[n]/g:9.2f}x {min(paired_ort):6.1f}-{max(paired_ort):4.1f}x", end="")
    print()
fp = counters["BM_Footprint/iterations:1"]
if family == "mcsgcn":
    print(f"arena bytes: MaxAgents 16: {fp['arena16_B']:.0f}, 32: {fp['arena32_B']:.0f}, 64: {fp['arena64_B']:.0f}; "
          f"weights: {fp['weights_B']:.0f} bytes")
    print(f"max stack bytes (measured, forward + 20 samples at n = MaxAgents): MaxAgents 16: {fp['stack16_B']:.0f}, "
          f"32: {fp['stack32_B']:.0f}, 64: {fp['stack64_B']:.0f}")
else:
    print(f"MaxAgents 64: arena {fp['arena64_B']:.0f} bytes, whole workspace {fp['workspace64_B']:.0f}; weights "
          f"{fp['weights_B']:.0f}; goal database {fp['goal_database_B']:.0f}")
    ops = sorted(int(k[2:-3]) for k in counters["BM_GeneratedOps/2"] if k.startswith("op") and k.endswith("_ms"))
    print("the forward's ops timed apart (BM_GeneratedOps, fastest round; ms per forward, and each op's GFLOP/s "
          "and % of the FMA peak):")
    for n in (2, 4, 8, 16, 32, 64):
        cells = []
        for op in ops:
            op_ms = min(rr[2][f"BM_GeneratedOps/{n}"][f"op{op}_ms"] for rr in per_round)
            op_rate = max(rr[2][f"BM_GeneratedOps/{n}"][f"op{op}_FLOP/s"] for rr in per_round)
            cells.append(f"op{op} {op_ms:8.3f} ms {op_rate / 1e9:6.2f} GFLOP/s "
                         f"{100 * op_rate / peak_fma if peak_fma else float('nan'):5.1f}%")
        print(f"  n={n:2d}: " + " | ".join(cells))
    print("deployable protocol, whole cost per scene (fast kernels; ms, and in forwards of the same n):")
    for n in (2, 4, 8, 16, 32, 64):
        p = ms[f"BM_DeployablePredict/{n}"]
        print(f"  n={n:2d}: predict (retrieval + 1 forward) {p:9.3f} ms = {p / ms[f'BM_GeneratedFast/{n}']:5.1f} forwards")
    for n in (4, 32):
        for k in (1, 5, 10, 20):
            s = ms[f"BM_DeployableSample/{n}/{k}"]
            print(f"  n={n:2d}: sample K={k:2d} (retrieval + K forwards + K released draws) {s:9.3f} ms = "
                  f"{s / ms[f'BM_GeneratedFast/{n}']:5.1f} forwards")


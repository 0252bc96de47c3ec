// Google Benchmark: the generated Multiclass-SGCN (official SDD checkpoint, MaxAgents 64) with the
// hand-tuned kernels and with the reference kernels, against the C++ float reference, on the same
// pseudo-random scenes, for n = 2 .. 64 live agents; plus this core's peak FLOP rate (so the
// forward's FLOP/s can be read as a fraction of it) and the generated footprints.
//
// Read ratios measured in one run (shared machines drift); scripts/bench-models.sh prints them next
// to PyTorch's times from training/trajmicro_train/timing.py run in the same session.
#include <benchmark/benchmark.h>

#include <immintrin.h>

#include <memory>
#include <vector>

#include "../tests/support/scene_builders.hpp"
#include "bench_mcsgcn_16.hpp"
#include "bench_mcsgcn_32.hpp"
#include "bench_mcsgcn_64.hpp"
#include "bench_mcsgcn_64_ref.hpp"
#include "trajmicro/host/safetensors.hpp"
#include "trajmicro/host/sgcn_reference.hpp"

namespace {

using namespace trajmicro;
namespace fast64 = models::bench_mcsgcn_64;
namespace ref64 = models::bench_mcsgcn_64_ref;

template <int MaxAgents>
Scene<MaxAgents> scene_of(int n) {
  std::uint32_t state = 0x12345u + static_cast<std::uint32_t>(n);
  return test::make_pseudo_random_scene<MaxAgents>(n, &state);
}

void set_counters(benchmark::State& state, int n) {
  const double flops = fast64::forward_flops(n);
  state.counters["n"] = n;
  state.counters["MFLOP"] = flops / 1e6;
  state.counters["FLOP/s"] = benchmark::Counter(flops, benchmark::Counter::kIsIterationInvariantRate);
}

template <typename Workspace, typename Output, Status (*Forward)(const Scene<64>&, Output&, Workspace&)>
void generated(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto scene = std::make_unique<Scene<64>>(scene_of<64>(n));
  auto ws = std::make_unique<Workspace>();
  auto out = std::make_unique<Output>();
  for (auto _ : state) {
    const Status s = Forward(*scene, *out, *ws);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out->head[0][0]);
  }
  set_counters(state, n);
}

void BM_GeneratedFast(benchmark::State& state) {
  generated<fast64::Workspace, fast64::Output, &fast64::forward>(state);
}
void BM_GeneratedReferenceKernels(benchmark::State& state) {
  generated<ref64::Workspace, ref64::Output, &ref64::forward>(state);
}

void BM_FloatReference(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto spec = host::SgcnSpec::load(TRAJMICRO_OFFICIAL_SPEC);
  const host::SgcnReference model(host::load_sgcn_weights(spec, host::SafetensorsFile::load(spec.weights)));
  const auto scene = std::make_unique<Scene<64>>(scene_of<64>(n));
  const auto v = host::sgcn_input(*scene, true);
  for (auto _ : state) {
    auto out = model.forward(v, n);
    benchmark::DoNotOptimize(out.data());
  }
  set_counters(state, n);
}

// Peak of what the kernels can issue: independent multiply-then-add chains (no FMA: the numeric
// contract forbids contraction), SSE2 4-wide as the default x86-64 build compiles them.
void BM_PeakMulAdd(benchmark::State& state) {
  __m128 acc[8], x = _mm_set1_ps(0.999f), y = _mm_set1_ps(1e-7f);
  for (auto& a : acc) a = _mm_set1_ps(1.0f);
  constexpr int kIters = 4096;
  for (auto _ : state) {
    for (int i = 0; i < kIters; ++i) {
      for (auto& a : acc) a = _mm_add_ps(_mm_mul_ps(a, x), y);
      benchmark::ClobberMemory();
    }
    benchmark::DoNotOptimize(acc);
  }
  state.counters["FLOP/s"] = benchmark::Counter(kIters * 8.0 * 4 * 2, benchmark::Counter::kIsIterationInvariantRate);
}

// The core's arithmetic peak: 8-wide AVX2 fused multiply-adds, 10 independent chains.
__attribute__((target("avx2,fma"))) void peak_fma(benchmark::State& state) {
  __m256 acc[10], x = _mm256_set1_ps(0.999f), y = _mm256_set1_ps(1e-7f);
  for (auto& a : acc) a = _mm256_set1_ps(1.0f);
  constexpr int kIters = 4096;
  for (auto _ : state) {
    for (int i = 0; i < kIters; ++i) {
      for (auto& a : acc) a = _mm256_fmadd_ps(a, x, y);
      benchmark::ClobberMemory();
    }
    benchmark::DoNotOptimize(acc);
  }
  state.counters["FLOP/s"] = benchmark::Counter(kIters * 10.0 * 8 * 2, benchmark::Counter::kIsIterationInvariantRate);
}
void BM_PeakFma(benchmark::State& state) {
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
    state.SkipWithError("no AVX2/FMA on this core");
    return;
  }
  peak_fma(state);
}

void BM_Footprint(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(state.iterations());
  state.counters["arena16_B"] = static_cast<double>(models::bench_mcsgcn_16::kArenaBytes);
  state.counters["arena32_B"] = static_cast<double>(models::bench_mcsgcn_32::kArenaBytes);
  state.counters["arena64_B"] = static_cast<double>(fast64::kArenaBytes);
  state.counters["weights_B"] = static_cast<double>(fast64::kWeightBytes);
  state.counters["workspace64_B"] = static_cast<double>(sizeof(fast64::Workspace));
}

const std::vector<std::int64_t> kAgents = {2, 4, 8, 16, 32, 64};

BENCHMARK(BM_PeakMulAdd);
BENCHMARK(BM_PeakFma);
BENCHMARK(BM_GeneratedFast)->ArgsProduct({kAgents});
BENCHMARK(BM_GeneratedReferenceKernels)->ArgsProduct({kAgents});
BENCHMARK(BM_FloatReference)->ArgsProduct({kAgents});
BENCHMARK(BM_Footprint)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();

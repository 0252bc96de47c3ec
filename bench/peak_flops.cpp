// This core's peak FLOP rates (BM_PeakMulAdd, BM_PeakFma), linked into every model benchmark so
// each binary's forward FLOP/s can be read as a fraction of the peak measured in the same run.
#include <benchmark/benchmark.h>

#include <immintrin.h>

namespace {

// Peak FLOP rates of this core. Each loop runs kChains independent chains a = a * x + y, enough to
// cover the pipelines' latency, with the accumulators in registers for the whole timed loop (a
// memory clobber inside it would store and reload them every round and measure store forwarding
// instead: an earlier version of these loops did that and read about a third of the real peak).
constexpr int kPeakIters = 1 << 16;

// What the default x86-64 build's kernels can issue: SSE2 4-wide multiply, then add (no FMA: the
// numeric contract forbids contraction).
void BM_PeakMulAdd(benchmark::State& state) {
  constexpr int kChains = 12;
  const __m128 x = _mm_set1_ps(0.999f), y = _mm_set1_ps(1e-7f);
  for (auto _ : state) {
    __m128 acc[kChains];
    for (int c = 0; c < kChains; ++c) acc[c] = _mm_set1_ps(1.0f + static_cast<float>(c));
    for (int i = 0; i < kPeakIters; ++i) {
#pragma GCC unroll 16
      for (int c = 0; c < kChains; ++c) acc[c] = _mm_add_ps(_mm_mul_ps(acc[c], x), y);
    }
    __m128 sum = acc[0];
    for (int c = 1; c < kChains; ++c) sum = _mm_add_ps(sum, acc[c]);
    benchmark::DoNotOptimize(sum);
  }
  state.counters["FLOP/s"] =
      benchmark::Counter(kPeakIters * kChains * 4.0 * 2, benchmark::Counter::kIsIterationInvariantRate);
}

// The AVX2 core's arithmetic peak: 8-wide fused multiply-adds.
__attribute__((target("avx2,fma"))) void peak_fma(benchmark::State& state) {
  constexpr int kChains = 12;
  const __m256 x = _mm256_set1_ps(0.999f), y = _mm256_set1_ps(1e-7f);
  for (auto _ : state) {
    __m256 acc[kChains];
    for (int c = 0; c < kChains; ++c) acc[c] = _mm256_set1_ps(1.0f + static_cast<float>(c));
    for (int i = 0; i < kPeakIters; ++i) {
#pragma GCC unroll 16
      for (int c = 0; c < kChains; ++c) acc[c] = _mm256_fmadd_ps(acc[c], x, y);
    }
    __m256 sum = acc[0];
    for (int c = 1; c < kChains; ++c) sum = _mm256_add_ps(sum, acc[c]);
    benchmark::DoNotOptimize(sum);
  }
  state.counters["FLOP/s"] =
      benchmark::Counter(kPeakIters * kChains * 8.0 * 2, benchmark::Counter::kIsIterationInvariantRate);
}
void BM_PeakFma(benchmark::State& state) {
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
    state.SkipWithError("no AVX2/FMA on this core");
    return;
  }
  peak_fma(state);
}

// The same two with AVX-512's 16 lanes: what the release-v4 build's kernels issue (multiply, then
// add) and the core's arithmetic peak where it has AVX-512.
__attribute__((target("avx512f"))) void peak_16_lanes(benchmark::State& state, bool fused) {
  constexpr int kChains = 12;
  const __m512 x = _mm512_set1_ps(0.999f), y = _mm512_set1_ps(1e-7f);
  for (auto _ : state) {
    __m512 acc[kChains];
    for (int c = 0; c < kChains; ++c) acc[c] = _mm512_set1_ps(1.0f + static_cast<float>(c));
    if (fused) {
      for (int i = 0; i < kPeakIters; ++i) {
#pragma GCC unroll 16
        for (int c = 0; c < kChains; ++c) acc[c] = _mm512_fmadd_ps(acc[c], x, y);
      }
    } else {
      for (int i = 0; i < kPeakIters; ++i) {
#pragma GCC unroll 16
        for (int c = 0; c < kChains; ++c) acc[c] = _mm512_add_ps(_mm512_mul_ps(acc[c], x), y);
      }
    }
    __m512 sum = acc[0];
    for (int c = 1; c < kChains; ++c) sum = _mm512_add_ps(sum, acc[c]);
    benchmark::DoNotOptimize(sum);
  }
  state.counters["FLOP/s"] =
      benchmark::Counter(kPeakIters * kChains * 16.0 * 2, benchmark::Counter::kIsIterationInvariantRate);
}
void BM_PeakMulAdd16(benchmark::State& state) {
  if (!__builtin_cpu_supports("avx512f")) {
    state.SkipWithError("no AVX-512 on this core");
    return;
  }
  peak_16_lanes(state, false);
}
void BM_PeakFma16(benchmark::State& state) {
  if (!__builtin_cpu_supports("avx512f")) {
    state.SkipWithError("no AVX-512 on this core");
    return;
  }
  peak_16_lanes(state, true);
}

BENCHMARK(BM_PeakMulAdd);
BENCHMARK(BM_PeakFma);
BENCHMARK(BM_PeakMulAdd16);
BENCHMARK(BM_PeakFma16);

}  // namespace

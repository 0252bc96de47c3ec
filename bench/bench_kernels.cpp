// Google Benchmark: each hand-tuned kernel against its scalar reference on the shapes the
// generated Multiclass-SGCN runs at n = 32 agents (and the 8 x 8 temporal images), in one binary,
// so the ratio fast / reference is read from one run. Random inputs with the sparse masks' share
// of exact zeros where a kernel skips them.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "trajmicro/kernels/fast.hpp"
#include "trajmicro/kernels/reference.hpp"

namespace {

namespace fast = trajmicro::kernels::fast;
namespace ref = trajmicro::kernels::ref;

std::vector<float> values(std::size_t count, unsigned seed, double zero_fraction = 0.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::bernoulli_distribution zero(zero_fraction);
  std::vector<float> v(count);
  for (auto& x : v) x = zero(rng) ? 0.0f : u(rng);
  return v;
}

// `kernel(set)` works on the buffers `set` provides; benchmarks one call per iteration.
template <typename Kernel>
void run(benchmark::State& state, Kernel kernel, double flops) {
  for (auto _ : state) {
    kernel();
    benchmark::ClobberMemory();
  }
  state.counters["FLOP/s"] = benchmark::Counter(flops, benchmark::Counter::kIsIterationInvariantRate);
}

// The interaction-mask layer: 4 channels of side x side.
template <bool kFast>
void BM_AsymmetricConv(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const auto x = values(static_cast<std::size_t>(4 * side * side), 1), w31 = values(48, 2), w13 = values(48, 3),
             b = values(4, 4);
  std::vector<float> y(x.size());
  run(
      state,
      [&] {
        (kFast ? fast::asymmetric_conv : ref::asymmetric_conv)(x.data(), 4, side, side, w31.data(), w13.data(),
                                                               b.data(), 0.2f, y.data());
      },
      4.0 * side * side * (2 * 4 * 6 + 4));
}

// One TCN layer: 12 -> 12 channels of 4 x 16 with the residual.
template <bool kFast>
void BM_Conv3x3Prelu(benchmark::State& state) {
  const auto x = values(12 * 64, 5), w = values(12 * 12 * 9, 6), b = values(12, 7);
  std::vector<float> y(x.size());
  run(
      state,
      [&] {
        (kFast ? fast::conv3x3_prelu : ref::conv3x3_prelu)(x.data(), 12, 4, 16, w.data(), b.data(), 12, 0.1f, true,
                                                           y.data());
      },
      64.0 * 12 * (2 * 9 * 12 + 3));
}

// Q or K of one step: rows x 64 -> 64 (packed (in, out) weights for the fast kernel).
template <bool kFast>
void BM_Linear(benchmark::State& state) {
  const int rows = static_cast<int>(state.range(0));
  const auto x = values(static_cast<std::size_t>(rows * 64), 8), w = values(64 * 64, 9), b = values(64, 10);
  std::vector<float> y(static_cast<std::size_t>(rows * 64));
  run(
      state,
      [&] {
        if (kFast) {
          fast::linear(x.data(), rows, 64, 64, w.data(), b.data(), 64, y.data());
        } else {
          ref::linear(x.data(), rows, 64, 64, w.data(), b.data(), 64, y.data());
        }
      },
      2.0 * rows * 64 * 64);
}

// Spatial attention of one step: 4 heads of 16 over len agents, then the softmax of every row.
template <bool kFast>
void BM_AttentionScores(benchmark::State& state) {
  const int len = static_cast<int>(state.range(0));
  const auto q = values(static_cast<std::size_t>(len * 64), 11), k = values(static_cast<std::size_t>(len * 64), 12);
  std::vector<float> scores(static_cast<std::size_t>(4 * len * len));
  run(
      state,
      [&] {
        (kFast ? fast::attention_scores : ref::attention_scores)(q.data(), k.data(), len, 4, 16, 8.0f, scores.data());
      },
      4.0 * len * len * (2 * 16 + 1));
}

// ZeroSoftmax of one step's 4 x len rows of len.
template <bool kFast>
void BM_ZeroSoftmax(benchmark::State& state) {
  const int len = static_cast<int>(state.range(0));
  const auto a = values(static_cast<std::size_t>(4 * len * len), 13), m = values(a.size(), 14, 0.5);
  std::vector<float> z(a.size());
  run(
      state, [&] { (kFast ? fast::zero_softmax : ref::zero_softmax)(a.data(), m.data(), 4 * len, len, z.data()); },
      4.0 * len * len * 6);
}

// The spatial graph convolution's aggregation of one (step, head): len x len adjacency, half of
// it exact zeros, over 16 features.
template <bool kFast>
void BM_Aggregate(benchmark::State& state) {
  const int len = static_cast<int>(state.range(0));
  const auto z = values(static_cast<std::size_t>(len * len), 15, 0.5),
             x = values(static_cast<std::size_t>(len * 16), 16);
  std::vector<float> y(static_cast<std::size_t>(len * 16));
  run(
      state, [&] { (kFast ? fast::aggregate : ref::aggregate)(z.data(), len, len, x.data(), 16, 16, y.data()); },
      2.0 * len * len * 16);
}

// The adaptive mask of one step: 4 heads of len x len.
template <bool kFast>
void BM_MaskAdaptive(benchmark::State& state) {
  const int len = static_cast<int>(state.range(0));
  const auto m0 = values(static_cast<std::size_t>(4 * len * len), 17);
  std::vector<float> m = m0;
  run(
      state,
      [&] {
        m = m0;
        (kFast ? fast::mask_adaptive : ref::mask_adaptive)(m.data(), 4, len, len);
      },
      4.0 * len * len * 2);
}

BENCHMARK(BM_AsymmetricConv<false>)->Arg(8)->Arg(32);
BENCHMARK(BM_AsymmetricConv<true>)->Arg(8)->Arg(32);
BENCHMARK(BM_Conv3x3Prelu<false>);
BENCHMARK(BM_Conv3x3Prelu<true>);
BENCHMARK(BM_Linear<false>)->Arg(4)->Arg(8)->Arg(32);
BENCHMARK(BM_Linear<true>)->Arg(4)->Arg(8)->Arg(32);
BENCHMARK(BM_AttentionScores<false>)->Arg(8)->Arg(32);
BENCHMARK(BM_AttentionScores<true>)->Arg(8)->Arg(32);
BENCHMARK(BM_ZeroSoftmax<false>)->Arg(8)->Arg(32);
BENCHMARK(BM_ZeroSoftmax<true>)->Arg(8)->Arg(32);
BENCHMARK(BM_Aggregate<false>)->Arg(32);
BENCHMARK(BM_Aggregate<true>)->Arg(32);
BENCHMARK(BM_MaskAdaptive<false>)->Arg(8)->Arg(32);
BENCHMARK(BM_MaskAdaptive<true>)->Arg(8)->Arg(32);

}  // namespace

BENCHMARK_MAIN();

// Google Benchmark: the core runtime (validation, constant-velocity baseline, sampling, metrics)
// per live agent count on a MaxAgents = 64 build, and the deterministic math against libm in the
// same binary (the ratio is what to read; absolute times drift on shared machines).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "trajmicro/constant_velocity.hpp"
#include "trajmicro/kernels/det_math.hpp"
#include "trajmicro/metrics.hpp"
#include "trajmicro/sampling.hpp"

namespace {

using namespace trajmicro;

constexpr int kCap = 64;
constexpr int kSamples = 20;

struct Fixture {
  Scene<kCap> scene{};
  Prediction<kCap, kSamples> prediction{};
  GroundTruth<kCap> truth{};
  Point mean_traj[kCap][kPredLen];
  AgentErrors errors[kCap];
  ConstantVelocity model;

  explicit Fixture(int n) : model(make_sigma()) {
    scene.num_agents = n;
    truth.num_agents = n;
    for (int i = 0; i < n; ++i) {
      for (int t = 0; t < kObsLen; ++t) {
        scene.positions[i][t] =
            Point{0.3f * static_cast<float>(i) + 0.4f * static_cast<float>(t), 1.0f - 0.1f * static_cast<float>(i * t)};
      }
      for (int t = 0; t < kPredLen; ++t)
        truth.future[i][t] = Point{static_cast<float>(t), 0.5f * static_cast<float>(i)};
      scene.observed_mask[i] = Scene<kCap>::kAllObserved;
      scene.agent_ids[i] = i;
      scene.class_ids[i] = kNoClass;
    }
    model.predict(scene, prediction);
  }
  static ConstantVelocity make_sigma() {
    float ls[kPredLen];
    for (int t = 0; t < kPredLen; ++t) ls[t] = -2.0f + 0.1f * static_cast<float>(t);
    return ConstantVelocity(ls);
  }
};

void agent_counts(benchmark::internal::Benchmark* b) {
  for (const int n : {2, 8, 16, 32, 64}) b->Arg(n);
}

void BM_ValidateScene(benchmark::State& state) {
  const auto f = std::make_unique<Fixture>(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(validate_scene(f->scene));
}
BENCHMARK(BM_ValidateScene)->Apply(agent_counts);

void BM_ConstantVelocityPredict(benchmark::State& state) {
  const auto f = std::make_unique<Fixture>(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(f->model.predict(f->scene, f->prediction));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ConstantVelocityPredict)->Apply(agent_counts);

void BM_SampleFutures(benchmark::State& state) {
  const auto f = std::make_unique<Fixture>(static_cast<int>(state.range(0)));
  std::uint32_t window = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sample_futures(f->scene, f->prediction, kSamples, SampleKey{1, window++}));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0) * kSamples * kPredLen);  // sampled steps
}
BENCHMARK(BM_SampleFutures)->Apply(agent_counts);

void BM_MeanTrajectoryAndMetrics(benchmark::State& state) {
  const auto f = std::make_unique<Fixture>(static_cast<int>(state.range(0)));
  sample_futures(f->scene, f->prediction, kSamples, SampleKey{1, 0});
  for (auto _ : state) {
    mean_trajectory(f->scene, f->prediction, f->mean_traj);
    benchmark::DoNotOptimize(compute_agent_errors(f->prediction, f->mean_traj, f->truth, 1.0f, f->errors));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_MeanTrajectoryAndMetrics)->Apply(agent_counts);

// Deterministic math vs the host libm on the same inputs (libm is the baseline, never used in
// the forward path).
std::vector<float> math_inputs(float lo, float hi) {
  std::vector<float> v(4096);
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = lo + (hi - lo) * static_cast<float>(i) / static_cast<float>(v.size());
  return v;
}

// Called through a function pointer, so both sides pay the same call overhead.
void BM_Unary(benchmark::State& state, float (*fn)(float), float lo, float hi) {
  const auto in = math_inputs(lo, hi);
  for (auto _ : state) {
    float acc = 0.0f;
    for (const float x : in) acc += fn(x);
    benchmark::DoNotOptimize(acc);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(in.size()));
}

float libm_exp(float x) { return std::exp(x); }
float libm_log(float x) { return std::log(x); }
float libm_tanh(float x) { return std::tanh(x); }
float det_exp(float x) { return det::exp(x); }
float det_log(float x) { return det::log(x); }
float det_tanh(float x) { return det::tanh(x); }
float det_sin_turns(float t) {
  float s, c;
  det::sincos_turns(t, &s, &c);
  return s + c;
}
float libm_sin_cos_turns(float t) {
  const float a = 6.28318548f * t;
  return std::sin(a) + std::cos(a);
}

BENCHMARK_CAPTURE(BM_Unary, det_exp, det_exp, -10.0f, 10.0f);
BENCHMARK_CAPTURE(BM_Unary, libm_exp, libm_exp, -10.0f, 10.0f);
BENCHMARK_CAPTURE(BM_Unary, det_log, det_log, 1e-6f, 100.0f);
BENCHMARK_CAPTURE(BM_Unary, libm_log, libm_log, 1e-6f, 100.0f);
BENCHMARK_CAPTURE(BM_Unary, det_tanh, det_tanh, -5.0f, 5.0f);
BENCHMARK_CAPTURE(BM_Unary, libm_tanh, libm_tanh, -5.0f, 5.0f);
BENCHMARK_CAPTURE(BM_Unary, det_sincos_turns, det_sin_turns, 0.0f, 1.0f);
BENCHMARK_CAPTURE(BM_Unary, libm_sin_cos, libm_sin_cos_turns, 0.0f, 1.0f);

}  // namespace

BENCHMARK_MAIN();

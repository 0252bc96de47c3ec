// Google Benchmark: the generated UniEdge (the authors' ETH checkpoint, MaxAgents 64) with the
// hand-tuned kernels and with the reference kernels, against the C++ float reference, for n = 2 ..
// 64 live agents, on the scene training/trajmicro_train/timing.py times PyTorch on (agents on a
// 1.5 m grid walking straight, each one's goal half its step), so the patch graphs, and with them
// the work, are the same on both sides. The forward is predict_given with those goals. Then the
// deployable protocol's whole cost per scene: predict (goal retrieval + one forward) and sample
// with K hypotheses and the released sampler (retrieval + K forwards + K draws), K = 1, 5, 10, 20.
// BM_GeneratedOps times the forward's ops apart (the hooked copy of the model, op_hooks.hpp): op 2
// is the per-agent transformer, the GEMM-shaped stage.
//
// Read ratios measured in one run (shared machines drift); scripts/bench-models.sh prints them next
// to PyTorch's times from timing.py run in the same session, and this core's peak (peak_flops.cpp).
#include <benchmark/benchmark.h>

#include <immintrin.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "bench_uniedge_64.hpp"
#include "bench_uniedge_64_ops.hpp"
#include "bench_uniedge_64_ref.hpp"
#include "op_hooks.hpp"
#include "trajmicro/host/safetensors.hpp"
#include "trajmicro/models/uniedge/nodes.hpp"
#include "trajmicro/models/uniedge/reference.hpp"

namespace {

using namespace trajmicro;
namespace fast64 = models::bench_uniedge_64;
namespace ref64 = models::bench_uniedge_64_ref;
namespace ops64 = models::bench_uniedge_64_ops;

// timing.py's uniedge_scene: agent i starts at 1.5 m * (i mod 8, i div 8) and steps 0.4 m *
// (cos 0.7 i, sin 0.7 i) per observation; its goal is half a step. The placeholder is keyed by
// (seed 0, window 0, agent, forward 0), as there.
struct BenchScene {
  Scene<64> scene{};
  ForwardConditions<64> conditions{};
};

BenchScene bench_scene(int n) {
  BenchScene b;
  b.scene.num_agents = n;
  for (int i = 0; i < n; ++i) {
    const float fi = static_cast<float>(i);
    const float x0 = 1.5f * static_cast<float>(i % 8), y0 = 1.5f * static_cast<float>(i / 8);
    const float vx = 0.4f * std::cos(0.7f * fi), vy = 0.4f * std::sin(0.7f * fi);
    for (int t = 0; t < kObsLen; ++t) {
      const float ft = static_cast<float>(t);
      b.scene.positions[i][t] = Point{x0 + vx * ft, y0 + vy * ft};
    }
    b.scene.observed_mask[i] = Scene<64>::kAllObserved;
    b.scene.agent_ids[i] = i;
    b.scene.class_ids[i] = kNoClass;
    b.conditions.goals[i] = Point{0.5f * vx, 0.5f * vy};
  }
  b.conditions.key = SampleKey{0, 0};
  b.conditions.forward = 0;
  return b;
}

void set_counters(benchmark::State& state, int n, double forwards = 1.0) {
  const double flops = fast64::forward_flops(n) * forwards;
  state.counters["n"] = n;
  state.counters["MFLOP"] = flops / 1e6;
  state.counters["FLOP/s"] = benchmark::Counter(flops, benchmark::Counter::kIsIterationInvariantRate);
}

template <typename Workspace,
          Status (*Predict)(const Scene<64>&, const ForwardConditions<64>&, Prediction<64, 1>&, Workspace&)>
void generated(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto b = std::make_unique<BenchScene>(bench_scene(n));
  auto ws = std::make_unique<Workspace>();
  auto out = std::make_unique<Prediction<64, 1>>();
  if (Predict(b->scene, b->conditions, *out, *ws) != Status::kOk) {
    state.SkipWithError("predict_given refused the scene");
    return;
  }
  const unsigned long long tsc_begin = __rdtsc();
  for (auto _ : state) {
    const Status s = Predict(b->scene, b->conditions, *out, *ws);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out->head[0][0]);
  }
  // Time-stamp-counter ticks per forward (host cycles at the TSC's nominal rate).
  state.counters["tsc_cycles"] = static_cast<double>(__rdtsc() - tsc_begin) / static_cast<double>(state.iterations());
  set_counters(state, n);
}

void BM_GeneratedFast(benchmark::State& state) { generated<fast64::Workspace, &fast64::predict_given<1>>(state); }
void BM_GeneratedReferenceKernels(benchmark::State& state) {
  generated<ref64::Workspace, &ref64::predict_given<1>>(state);
}

// The fast forward with each op timed: per op its milliseconds per forward ("op<k>_ms") and its
// FLOP rate ("op<k>_FLOP/s", from the generator's per-op counts).
void BM_GeneratedOps(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto b = std::make_unique<BenchScene>(bench_scene(n));
  auto ws = std::make_unique<ops64::Workspace>();
  auto out = std::make_unique<Prediction<64, 1>>();
  static_assert(ops64::kOps <= bench::kMaxTimedOps, "op_hooks.hpp times this many ops");
  bench::OpTimes& times = bench::op_times();
  times = bench::OpTimes{};
  times.on = true;
  for (auto _ : state) {
    const Status s = ops64::predict_given<1>(b->scene, b->conditions, *out, *ws);
    if (s != Status::kOk) {
      state.SkipWithError("predict_given refused the scene");
      break;
    }
    benchmark::DoNotOptimize(out->head[0][0]);
  }
  times.on = false;
  const double forwards = static_cast<double>(state.iterations());
  for (int op = 0; op < ops64::kOps; ++op) {
    const std::string name = "op" + std::to_string(op);
    state.counters[name + "_ms"] = 1e3 * times.seconds[op] / forwards;
    state.counters[name + "_FLOP/s"] =
        times.seconds[op] > 0.0 ? ops64::op_flops(op, n) * forwards / times.seconds[op] : 0.0;
  }
  set_counters(state, n);
}

void BM_FloatReference(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto spec = host::UniEdgeSpec::load(TRAJMICRO_UNIEDGE_SPEC);
  const host::UniEdgeReference model(host::load_uniedge_weights(spec, host::SafetensorsFile::load(spec.weights)));
  const auto b = std::make_unique<BenchScene>(bench_scene(n));
  host::UniEdgeInput in;
  in.agents = n;
  in.placeholder.resize(static_cast<std::size_t>(n) * kUniEdgeWidth);
  for (int i = 0; i < n; ++i) {
    for (int t = 0; t < kObsLen; ++t) {
      in.xy.push_back(b->scene.positions[i][t].x);
      in.xy.push_back(b->scene.positions[i][t].y);
    }
    in.goals.push_back(b->conditions.goals[i].x);
    in.goals.push_back(b->conditions.goals[i].y);
    uniedge_placeholder(0, 0, static_cast<std::uint32_t>(i), 0,
                        in.placeholder.data() + static_cast<std::size_t>(i) * kUniEdgeWidth);
  }
  for (auto _ : state) {
    auto out = model.forward(in);
    benchmark::DoNotOptimize(out.data());
  }
  set_counters(state, n);
}

// The deployable protocol, fast kernels: predict (retrieval + the largest cluster's forward).
void BM_DeployablePredict(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto b = std::make_unique<BenchScene>(bench_scene(n));
  auto ws = std::make_unique<fast64::Workspace>();
  auto out = std::make_unique<Prediction<64, 1>>();
  for (auto _ : state) {
    const Status s = fast64::predict(b->scene, *out, *ws);
    if (s != Status::kOk) {
      state.SkipWithError("predict refused the scene");
      return;
    }
    benchmark::DoNotOptimize(out->head[0][0]);
  }
  set_counters(state, n);
}

// The deployable protocol's K hypotheses with the released sampler: retrieval, K forwards, K draws.
void BM_DeployableSample(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int k = static_cast<int>(state.range(1));
  const auto b = std::make_unique<BenchScene>(bench_scene(n));
  auto ws = std::make_unique<fast64::Workspace>();
  auto out = std::make_unique<Prediction<64, 20>>();
  for (auto _ : state) {
    const Status s = fast64::sample(b->scene, *out, k, SampleKey{1, 0}, *ws, Sampler::kReleased);
    if (s != Status::kOk) {
      state.SkipWithError("sample refused the scene");
      return;
    }
    benchmark::DoNotOptimize(out->samples[0][0][0]);
  }
  set_counters(state, n, k);
  state.counters["K"] = k;
}

void BM_Footprint(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(state.iterations());
  state.counters["arena64_B"] = static_cast<double>(fast64::kArenaBytes);
  state.counters["workspace64_B"] = static_cast<double>(sizeof(fast64::Workspace));
  state.counters["weights_B"] = static_cast<double>(fast64::kWeightBytes);
  state.counters["goal_database_B"] = static_cast<double>(fast64::kGoalDatabaseBytes);
}

const std::vector<std::int64_t> kAgents = {2, 4, 8, 16, 32, 64};

BENCHMARK(BM_GeneratedFast)->ArgsProduct({kAgents});
BENCHMARK(BM_GeneratedReferenceKernels)->ArgsProduct({kAgents});
BENCHMARK(BM_GeneratedOps)->ArgsProduct({kAgents});
BENCHMARK(BM_FloatReference)->ArgsProduct({kAgents});
BENCHMARK(BM_DeployablePredict)->ArgsProduct({kAgents});
BENCHMARK(BM_DeployableSample)->ArgsProduct({{4, 32}, {1, 5, 10, 20}});
BENCHMARK(BM_Footprint)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();

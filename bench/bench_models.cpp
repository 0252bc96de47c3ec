// Google Benchmark: the generated Multiclass-SGCN (official SDD checkpoint, MaxAgents 64) with the
// hand-tuned kernels and with the reference kernels, against the C++ float reference, on the same
// pseudo-random scenes, for n = 2 .. 64 live agents; plus this core's peak FLOP rate (so the
// forward's FLOP/s can be read as a fraction of it: peak_flops.cpp) and the generated footprints (arena, weights,
// measured stack).
//
// Read ratios measured in one run (shared machines drift); scripts/bench-models.sh prints them next
// to PyTorch's times from training/trajmicro_train/timing.py run in the same session.
#include <benchmark/benchmark.h>

#include <immintrin.h>
#include <pthread.h>

#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "../tests/support/scene_builders.hpp"
#include "bench_mcsgcn_16.hpp"
#include "bench_mcsgcn_32.hpp"
#include "bench_mcsgcn_64.hpp"
#include "bench_mcsgcn_64_ref.hpp"
#include "trajmicro/host/safetensors.hpp"
#include "trajmicro/models/sgcn/reference.hpp"
#include "trajmicro/sampling.hpp"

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

template <typename Workspace, Status (*Predict)(const Scene<64>&, Prediction<64, 1>&, Workspace&)>
void generated(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto scene = std::make_unique<Scene<64>>(scene_of<64>(n));
  auto ws = std::make_unique<Workspace>();
  auto out = std::make_unique<Prediction<64, 1>>();
  const unsigned long long tsc_begin = __rdtsc();
  for (auto _ : state) {
    const Status s = Predict(*scene, *out, *ws);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out->head[0][0]);
  }
  // Time-stamp-counter ticks per forward: host cycles at the TSC's constant rate (the nominal
  // clock), beside the emulated instruction counts of the firmware targets.
  state.counters["tsc_cycles"] = static_cast<double>(__rdtsc() - tsc_begin) / static_cast<double>(state.iterations());
  set_counters(state, n);
}

void BM_GeneratedFast(benchmark::State& state) { generated<fast64::Workspace, &fast64::predict<1>>(state); }
void BM_GeneratedReferenceKernels(benchmark::State& state) { generated<ref64::Workspace, &ref64::predict<1>>(state); }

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

// Bytes of a thread's stack that fn(arg) touched: the stack is painted first, then scanned from
// its low end for the first byte the thread wrote.
std::size_t painted_stack_use(void* (*fn)(void*), void* arg) {
  constexpr std::size_t kStackBytes = 1u << 20;
  constexpr unsigned char kPaint = 0xa5;
  auto* stack = static_cast<unsigned char*>(std::aligned_alloc(4096, kStackBytes));
  if (stack == nullptr) return 0;
  std::memset(stack, kPaint, kStackBytes);
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstack(&attr, stack, kStackBytes);
  pthread_t thread;
  std::size_t used = 0;
  if (pthread_create(&thread, &attr, fn, arg) == 0) {
    pthread_join(thread, nullptr);
    std::size_t untouched = 0;
    while (untouched < kStackBytes && stack[untouched] == kPaint) ++untouched;
    used = kStackBytes - untouched;
  }
  pthread_attr_destroy(&attr);
  std::free(stack);
  return used;
}

void* do_nothing(void*) { return nullptr; }

// Deepest stack use of body() beyond what an empty thread uses (thread start-up, and glibc's TLS
// and thread descriptor, which live at the top of a caller-supplied stack).
template <typename Body>
std::size_t stack_bytes_of(Body body) {
  auto call = [](void* b) -> void* {
    (*static_cast<Body*>(b))();
    return nullptr;
  };
  const std::size_t with_body = painted_stack_use(call, &body);
  const std::size_t baseline = painted_stack_use(&do_nothing, nullptr);
  return with_body > baseline ? with_body - baseline : 0;
}

// Forward at n = MaxAgents and 20 samples, the model state on the heap (firmware keeps it static).
template <int M, typename Workspace, Status (*Predict)(const Scene<M>&, Prediction<M, 20>&, Workspace&)>
std::size_t model_stack_bytes() {
  auto ws = std::make_unique<Workspace>();
  auto prediction = std::make_unique<Prediction<M, 20>>();
  const auto scene = std::make_unique<Scene<M>>(scene_of<M>(M));
  Status status = Status::kOk;
  const std::size_t bytes = stack_bytes_of([&] {
    status = Predict(*scene, *prediction, *ws);
    if (status == Status::kOk) status = sample_futures(*scene, *prediction, 20, SampleKey{1, 0});
  });
  return status == Status::kOk ? bytes : 0;
}

void BM_Footprint(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(state.iterations());
  namespace m16 = models::bench_mcsgcn_16;
  namespace m32 = models::bench_mcsgcn_32;
  // Measured, forward + sampling at n = MaxAgents (0 would mean the run failed).
  state.counters["stack16_B"] = static_cast<double>(model_stack_bytes<16, m16::Workspace, &m16::predict<20>>());
  state.counters["stack32_B"] = static_cast<double>(model_stack_bytes<32, m32::Workspace, &m32::predict<20>>());
  state.counters["stack64_B"] = static_cast<double>(model_stack_bytes<64, fast64::Workspace, &fast64::predict<20>>());
  state.counters["arena16_B"] = static_cast<double>(models::bench_mcsgcn_16::kArenaBytes);
  state.counters["arena32_B"] = static_cast<double>(models::bench_mcsgcn_32::kArenaBytes);
  state.counters["arena64_B"] = static_cast<double>(fast64::kArenaBytes);
  state.counters["weights_B"] = static_cast<double>(fast64::kWeightBytes);
  state.counters["workspace64_B"] = static_cast<double>(sizeof(fast64::Workspace));
}

const std::vector<std::int64_t> kAgents = {2, 4, 8, 16, 32, 64};

BENCHMARK(BM_GeneratedFast)->ArgsProduct({kAgents});
BENCHMARK(BM_GeneratedReferenceKernels)->ArgsProduct({kAgents});
BENCHMARK(BM_FloatReference)->ArgsProduct({kAgents});
BENCHMARK(BM_Footprint)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();

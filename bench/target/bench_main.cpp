// Instructions per call on a bare-metal target (run under QEMU with `-icount shift=0`, see
// instruction_counter.hpp): the deterministic math, validation and the sampler. First a
// calibration loop of known length checks the counter itself; the exit status is nonzero if it
// is off by more than 1%. Then the hand-tuned kernels one by one, and (with the generated model
// linked) whole forward passes.
#include <cstdint>
#include <cstdio>

#include "instruction_counter.hpp"
#include "trajmicro/constant_velocity.hpp"
#include "trajmicro/kernels/det_math.hpp"
#include "trajmicro/kernels/fast.hpp"
#include "trajmicro/sampling.hpp"
#include "trajmicro/validate.hpp"
#ifdef TRAJMICRO_BENCH_MCSGCN
#include "../../tests/support/scene_builders.hpp"
#include "target_bench_mcsgcn_32.hpp"
#endif

namespace {

using namespace trajmicro;

volatile float g_sink;  // keeps results alive without letting the compiler drop the calls

// Instructions per repetition of `body`, loop included (main subtracts an empty body's cost).
template <typename Body>
double instructions_per_call(int reps, Body body) {
  target::counter_start();
  const std::uint64_t begin = target::counter_ticks();
  for (int i = 0; i < reps; ++i) body(i);
  const std::uint64_t ticks = target::counter_ticks() - begin;
  return static_cast<double>(ticks) * target::kInstructionsPerTick / reps;
}

bool calibrate() {
  constexpr std::uint32_t kIterations = 1000000;  // 2 instructions each: subs + branch
  target::counter_start();
  const std::uint64_t begin = target::counter_ticks();
  std::uint32_t n = kIterations;
#if defined(__aarch64__)
  __asm volatile("1: subs %w0, %w0, #1\n\tb.ne 1b" : "+r"(n) : : "cc");
#else
  __asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
#endif
  const double counted = static_cast<double>(target::counter_ticks() - begin) * target::kInstructionsPerTick;
  const double expected = 2.0 * kIterations;
  const double error = (counted - expected) / expected;
  const bool ok = error < 0.01 && error > -0.01;
  std::printf("calibration %s: %.0f instructions counted for %.0f executed\n", ok ? "ok" : "FAIL", counted, expected);
  return ok;
}

constexpr int kCap = 32;
constexpr int kSamples = 20;
Scene<kCap> g_scene;
Prediction<kCap, kSamples> g_prediction;
#ifdef TRAJMICRO_BENCH_MCSGCN
namespace mcsgcn = models::target_bench_mcsgcn_32;
static_assert(mcsgcn::kMaxAgents == kCap, "the benchmark scene and the model share a capacity");
mcsgcn::Workspace g_mcsgcn_workspace;
#endif

void make_scene(int n) {
  g_scene = Scene<kCap>{};
  g_scene.num_agents = n;
  for (int i = 0; i < n; ++i) {
    for (int t = 0; t < kObsLen; ++t) {
      g_scene.positions[i][t] =
          Point{0.3f * static_cast<float>(i) + 0.4f * static_cast<float>(t), 1.0f - 0.1f * static_cast<float>(i * t)};
    }
    g_scene.observed_mask[i] = Scene<kCap>::kAllObserved;
    g_scene.agent_ids[i] = i;
    g_scene.class_ids[i] = kNoClass;
  }
}

float input(int i) { return -4.0f + 0.0078125f * static_cast<float>(i % 1024); }  // [-4, 4)

// Operands of the kernel measurements: pseudo-random values in [-1, 1), a third of the adjacency
// entries exact zeros (as the sparse masks leave them).
float g_x[4 * 32 * 32], g_y[4 * 32 * 32], g_w[64 * 64], g_b[64], g_z[32 * 32];
void fill_kernel_operands() {
  std::uint32_t state = 12345u;
  auto next = [&state] {
    state = state * 1664525u + 1013904223u;
    return static_cast<float>(state >> 8) * (2.0f / 16777216.0f) - 1.0f;
  };
  for (float& v : g_x) v = next();
  for (float& v : g_w) v = next();
  for (float& v : g_b) v = next();
  for (float& v : g_z) v = next() < -0.33f ? 0.0f : next() * 0.5f + 0.5f;
}

}  // namespace

int main() {
  if (!calibrate()) return 1;
  constexpr int kReps = 4096;
  const double loop = instructions_per_call(kReps, [](int i) { g_sink = input(i); });
  std::printf("%-28s %10s\n", "operation", "instr/call");
  auto report = [loop](const char* name, double per_call) { std::printf("%-28s %10.1f\n", name, per_call - loop); };
  report("det::exp", instructions_per_call(kReps, [](int i) { g_sink = det::exp(input(i)); }));
  report("det::expm1", instructions_per_call(kReps, [](int i) { g_sink = det::expm1(input(i)); }));
  report("det::log", instructions_per_call(kReps, [](int i) { g_sink = det::log(input(i) + 4.5f); }));
  report("det::tanh", instructions_per_call(kReps, [](int i) { g_sink = det::tanh(input(i)); }));
  report("det::sincos_turns", instructions_per_call(kReps, [](int i) {
           float s, c;
           det::sincos_turns(input(i), &s, &c);
           g_sink = s + c;
         }));
  // The hand-tuned kernels at the shapes the generated SGCN family runs (MaxAgents 32 scenes):
  // instructions per call and per FLOP (multiply and add counted separately).
  fill_kernel_operands();
  namespace k = kernels::fast;
  auto report_kernel = [loop](const char* name, double per_call, double flops) {
    std::printf("%-28s %10.0f  (%.2f instr/FLOP)\n", name, per_call - loop, (per_call - loop) / flops);
  };
  report_kernel("linear 32x64->64",
                instructions_per_call(4, [](int) { k::linear(g_x, 32, 64, 64, g_w, g_b, 64, g_y); }),
                2.0 * 32 * 64 * 64);
  report_kernel("linear 48x16->5", instructions_per_call(16, [](int) { k::linear(g_x, 48, 16, 16, g_w, g_b, 5, g_y); }),
                2.0 * 48 * 16 * 5);
  report_kernel("attention_scores n=32",
                instructions_per_call(4, [](int) { k::attention_scores(g_x, g_x + 2048, 32, 4, 16, 8.0f, g_y); }),
                2.0 * 4 * 32 * 32 * 16);
  report_kernel(
      "asymmetric_conv 4x32x32",
      instructions_per_call(4, [](int) { k::asymmetric_conv(g_x, 4, 32, 32, g_w, g_w + 48, g_b, 0.25f, g_y); }),
      4.0 * 32 * 32 * 4 * 2 * 6);
  report_kernel("aggregate 32x32, 8 features",
                instructions_per_call(16, [](int) { k::aggregate(g_z, 32, 32, g_x, 9, 8, g_y); }), 2.0 * 32 * 32 * 8);
  report_kernel(
      "conv3x3_prelu 12x4x16->12",
      instructions_per_call(16, [](int) { k::conv3x3_prelu(g_x, 12, 4, 16, g_w, g_b, 12, 0.25f, true, g_y); }),
      2.0 * 12 * 64 * 12 * 9);
  report_kernel("sigmoid 4096", instructions_per_call(4, [](int) { k::sigmoid(g_y, 4096); }), 4096.0);
  float log_sigma[kPredLen];
  for (float& v : log_sigma) v = -1.0f;
  const ConstantVelocity model(log_sigma);
  constexpr int kAgentCounts[] = {2, 8, 16, 32};
  for (const int n : kAgentCounts) {
    make_scene(n);
    char name[40];
    std::snprintf(name, sizeof name, "validate_scene n=%d", n);
    report(name, instructions_per_call(64, [](int) { g_sink = static_cast<float>(validate_scene(g_scene)); }));
    if (model.predict(g_scene, g_prediction) != Status::kOk) return 2;
    std::snprintf(name, sizeof name, "sample_futures n=%d K=%d", n, kSamples);
    report(name, instructions_per_call(8, [](int i) {
             g_sink = static_cast<float>(
                 sample_futures(g_scene, g_prediction, kSamples, SampleKey{7, static_cast<std::uint32_t>(i)}));
           }));
  }
#ifdef TRAJMICRO_BENCH_MCSGCN
  // One forward pass of the generated model per count (tens of millions of instructions each), on
  // the pseudo-random scenes the host benchmarks use; FLOPs from the op graph for scale.
  for (const int n : kAgentCounts) {
    std::uint32_t state = 2026u;
    g_scene = test::make_pseudo_random_scene<kCap>(n, &state);
    char name[40];
    std::snprintf(name, sizeof name, "mcsgcn forward n=%d", n);
    Status status = Status::kOk;
    const double per_call = instructions_per_call(
        1, [&status](int) { status = mcsgcn::predict(g_scene, g_prediction, g_mcsgcn_workspace); });
    if (status != Status::kOk) return 3;
    std::printf("%-28s %10.0f  (%.2f MFLOP, %.2f instr/FLOP)\n", name, per_call - loop, mcsgcn::forward_flops(n) / 1e6,
                (per_call - loop) / mcsgcn::forward_flops(n));
  }
#endif
  std::printf("done\n");
  return 0;
}

// Google Benchmark: every kernel of the case list (tests/support/kernel_cases.hpp), hand-tuned
// variant against its scalar reference, at the shape the generated SGCN family spends most time
// in (the case's kHotShape) for n = 8 and 32 agents, in one binary, so the ratio reference / fast
// is read from one run. Benchmarks are named <kernel>/<variant>/<n>; operands come from the
// list's generator (the sparse masks' share of exact zeros where a kernel skips them).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "../tests/support/kernel_cases.hpp"
#include "trajmicro/kernels/fast.hpp"

namespace {

using trajmicro::test::CaseRng;
using trajmicro::test::KernelOperands;
using trajmicro::test::ReferenceKernels;

TRAJMICRO_TUNED_KERNELS(FastKernels, trajmicro::kernels::fast);

struct Buffers {
  std::vector<float> x, x2, w, w_packed, w2, bias, y;
  explicit Buffers(const trajmicro::test::KernelExtents& e)
      : x(floats(e.x)),
        x2(floats(e.x2)),
        w(floats(e.w)),
        w_packed(floats(e.w)),
        w2(floats(e.w2)),
        bias(floats(e.bias)),
        y(floats(e.y)) {}
  KernelOperands operands() { return {x.data(), x2.data(), w.data(), w_packed.data(), w2.data(), bias.data()}; }
  static std::vector<float> floats(int count) { return std::vector<float>(static_cast<std::size_t>(count + 1)); }
};

template <class Case, class Variant>
void register_benchmark(int n) {
  const std::string name = std::string(Case::kName) + "/" + Variant::name() + "/" + std::to_string(n);
  benchmark::RegisterBenchmark(name.c_str(), [n](benchmark::State& state) {
    const Case c = Case::model(n, Case::kHotShape);
    Buffers buffers(c.extents());
    const KernelOperands operands = buffers.operands();
    CaseRng rng;
    c.fill(rng, operands);
    for (auto _ : state) {
      c.template run<Variant>(operands, buffers.y.data());
      benchmark::ClobberMemory();
    }
    state.counters["FLOP/s"] = benchmark::Counter(c.flops(), benchmark::Counter::kIsIterationInvariantRate);
    char shape[96];
    c.describe(shape, sizeof shape);
    state.SetLabel(shape);
  });
}

}  // namespace

int main(int argc, char** argv) {
  for (int n : {8, 32}) {
#define TRAJMICRO_REGISTER_CASE(Case)                             \
  register_benchmark<trajmicro::test::Case, ReferenceKernels>(n); \
  register_benchmark<trajmicro::test::Case, FastKernels>(n);
    TRAJMICRO_KERNEL_CASES(TRAJMICRO_REGISTER_CASE)
#undef TRAJMICRO_REGISTER_CASE
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

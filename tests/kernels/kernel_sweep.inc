// The body of the kernel tests over the case list (tests/support/kernel_cases.hpp), included by
// kernel_sweep_fast_test.cpp (namespace fast: this machine's code paths) and
// kernel_sweep_scalar_blocks_test.cpp (namespace scalar_blocks: the Cortex-M code paths, built on
// the host). Every listed kernel against its reference, bit for bit, with the first mismatching
// index printed:
//  - Sweep: every model shape at n agents for n straddling every block and tile (1, 2, around 4,
//    8, 16 and 32, and 64 = the largest MaxAgents the tests generate);
//  - Random: random shapes and values (exact zeros, negative zeros, values 1e4 times larger mixed
//    in), larger than the target check's.
// Before including: fast.hpp with TRAJMICRO_FAST_NAMESPACE set, and SWEEP_SUITE.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "../support/kernel_cases.hpp"

namespace trajmicro {
namespace {

using test::CaseRng;
using test::KernelOperands;

TRAJMICRO_TUNED_KERNELS(Variant, kernels::TRAJMICRO_FAST_NAMESPACE);

const int kSweep[] = {1, 2, 3, 4, 5, 7, 8, 9, 15, 16, 17, 31, 32, 33, 63, 64};
constexpr int kRandomTrials = 60;
constexpr int kRandomMaxSide = 70;

::testing::AssertionResult same_bits(const std::vector<float>& want, const std::vector<float>& got) {
  for (std::size_t i = 0; i < want.size(); ++i) {
    std::uint32_t a, b;
    std::memcpy(&a, &want[i], sizeof a);
    std::memcpy(&b, &got[i], sizeof b);
    if (a != b) {
      char text[160];
      std::snprintf(text, sizeof text,
                    "first mismatch at index %zu of %zu: reference %.9g (0x%08x), variant %.9g (0x%08x)", i,
                    want.size(), static_cast<double>(want[i]), a, static_cast<double>(got[i]), b);
      return ::testing::AssertionFailure() << text;
    }
  }
  return ::testing::AssertionSuccess();
}

// Operand buffers of the case's extents (at least one float each, so no pointer is null).
struct Buffers {
  std::vector<float> x, x2, w, w_packed, w2, bias;
  explicit Buffers(const test::KernelExtents& e)
      : x(floats(e.x)),
        x2(floats(e.x2)),
        w(floats(e.w)),
        w_packed(floats(e.w)),
        w2(floats(e.w2)),
        bias(floats(e.bias)) {}
  KernelOperands operands() { return {x.data(), x2.data(), w.data(), w_packed.data(), w2.data(), bias.data()}; }
  static std::vector<float> floats(int count) { return std::vector<float>(static_cast<std::size_t>(count + 1)); }
};

template <class Case>
::testing::AssertionResult check(const Case& c, CaseRng& rng) {
  Buffers buffers(c.extents());
  const KernelOperands operands = buffers.operands();
  c.fill(rng, operands);
  // Outputs start as different NaNs, so an output a variant never writes is a mismatch.
  std::vector<float> want(static_cast<std::size_t>(c.output_count()), -__builtin_nanf("1")),
      got(want.size(), __builtin_nanf("2"));
  c.template run<test::ReferenceKernels>(operands, want.data());
  c.template run<Variant>(operands, got.data());
  char text[96];
  c.describe(text, sizeof text);
  return same_bits(want, got) << " in " << text << ", " << Variant::name();
}

template <class Case>
void sweep() {
  CaseRng rng(1);
  for (int n : kSweep) {
    for (int k = 0; k < Case::kModelShapes; ++k) EXPECT_TRUE(check(Case::model(n, k), rng));
  }
}

template <class Case>
void random_shapes() {
  CaseRng rng(2);
  for (int trial = 0; trial < kRandomTrials; ++trial) EXPECT_TRUE(check(Case::random(rng, kRandomMaxSide), rng));
}

#define TRAJMICRO_SWEEP_TESTS(Case)                             \
  TEST(SWEEP_SUITE, Case##ModelShapes) { sweep<test::Case>(); } \
  TEST(SWEEP_SUITE, Case##RandomShapes) { random_shapes<test::Case>(); }
TRAJMICRO_KERNEL_CASES(TRAJMICRO_SWEEP_TESTS)
TRAJMICRO_ELEMENTWISE_CASES(TRAJMICRO_SWEEP_TESTS)
#undef TRAJMICRO_SWEEP_TESTS

}  // namespace
}  // namespace trajmicro

#include "kernel_checks.hpp"

#include <cstring>

#include "../support/fnv1a.hpp"
#include "../support/kernel_cases.hpp"
#include "trajmicro/kernels/fast.hpp"

namespace trajmicro::target {
namespace {

using test::CaseRng;
using test::Fnv1a;
using test::KernelExtents;
using test::KernelOperands;

TRAJMICRO_TUNED_KERNELS(FastKernels, kernels::fast);

constexpr int kMaxSide = 33;  // agent sets and images up to 33 (random shapes of the case list)
constexpr int kTrials = 12;

// Static: far too large for a firmware stack. Sized for the case list's random shapes at
// kMaxSide; a case that would not fit fails the check.
// UniEdge's cases bound the sizes: layer norms of 99 x 160 nodes, GATv2 over 24 agents' patch
// graphs (11,520 node floats), in-place linears up to 256 wide (a 256 x 256 weight).
constexpr int kMaxInput = 16384, kMaxSecond = 12288, kMaxWeights = 256 * 256, kMaxBias = 256;
constexpr int kMaxOutput = 16384;
float g_x[kMaxInput], g_x2[kMaxSecond], g_w[kMaxWeights], g_w_packed[kMaxWeights], g_w2[kMaxWeights], g_bias[kMaxBias];
float g_want[kMaxOutput], g_got[kMaxOutput];

bool fits(const KernelExtents& e) {
  return e.x <= kMaxInput && e.x2 <= kMaxSecond && e.w <= kMaxWeights && e.w2 <= kMaxWeights && e.bias <= kMaxBias &&
         e.y <= kMaxOutput;
}

// Folds the fast output into the digest and counts bit differences from the reference's.
class Compare {
 public:
  void add(const float* want, const float* got, int count) {
    for (int i = 0; i < count; ++i) {
      std::uint32_t a, b;
      std::memcpy(&a, &want[i], sizeof a);
      std::memcpy(&b, &got[i], sizeof b);
      mismatches_ += a != b;
      hash_.add_float(got[i]);
    }
  }
  void fail() { ++mismatches_; }
  std::uint32_t digest() const { return mismatches_ == 0 ? hash_.value() : 0u; }

 private:
  Fnv1a hash_;
  int mismatches_ = 0;
};

template <class Case>
void check(CaseRng& rng, Compare& cmp) {
  const Case c = Case::random(rng, kMaxSide);
  if (!fits(c.extents())) {
    cmp.fail();
    return;
  }
  const KernelOperands operands{g_x, g_x2, g_w, g_w_packed, g_w2, g_bias};
  c.fill(rng, operands);
  c.template run<test::ReferenceKernels>(operands, g_want);
  c.template run<FastKernels>(operands, g_got);
  cmp.add(g_want, g_got, c.output_count());
}

// How much of each case's first input goes into the subnormal range (scaled by 2^-140; every
// case's first input is plain data, index arrays are elsewhere): products and sums then underflow
// too. Where a fast kernel computes with instructions that flush subnormals (Helium on
// Cortex-M55), these are the cases that must detect the flush and recompute
// (kernels/src/helium/helium.hpp).
enum class Subnormals {
  kEveryOther,  // every other value: many sums also take normal terms
  // All of it, and the bias zero, so that most outputs are subnormal too: there a unit that
  // flushed and stored the block anyway gives zeros, where with kEveryOther a flushed term often
  // leaves a normal sum with the same bits.
  kAllZeroBias,
};

template <class Case>
void check_subnormal(const Case& c, Subnormals subnormals, CaseRng& rng, Compare& cmp) {
  if (!fits(c.extents())) {
    cmp.fail();
    return;
  }
  const KernelOperands operands{g_x, g_x2, g_w, g_w_packed, g_w2, g_bias};
  c.fill(rng, operands);
  const float scale = 0x1p-140f;
  const int step = subnormals == Subnormals::kEveryOther ? 2 : 1;
  for (int i = 0; i < c.extents().x; i += step) g_x[i] *= scale;
  if (subnormals == Subnormals::kAllZeroBias) {
    for (int i = 0; i < c.extents().bias; ++i) g_bias[i] = 0.0f;
  }
  c.template run<test::ReferenceKernels>(operands, g_want);
  c.template run<FastKernels>(operands, g_got);
  cmp.add(g_want, g_got, c.output_count());
}

// Each kernel's model shape at n = 8 (the tuned paths' shapes) and one random shape.
std::uint32_t subnormal_digest(Subnormals subnormals) {
  CaseRng rng;
  Compare cmp;
#define TRAJMICRO_CHECK_CASE(Case)                                                    \
  check_subnormal(test::Case::model(8, test::Case::kHotShape), subnormals, rng, cmp); \
  check_subnormal(test::Case::random(rng, kMaxSide), subnormals, rng, cmp);
  TRAJMICRO_KERNEL_CASES(TRAJMICRO_CHECK_CASE)
#undef TRAJMICRO_CHECK_CASE
  return cmp.digest();
}

}  // namespace

std::uint32_t fast_kernels_subnormal_digest() { return subnormal_digest(Subnormals::kEveryOther); }

std::uint32_t fast_kernels_subnormal_outputs_digest() { return subnormal_digest(Subnormals::kAllZeroBias); }

std::uint32_t fast_kernels_digest() {
  CaseRng rng;
  Compare cmp;
  for (int trial = 0; trial < kTrials; ++trial) {
#define TRAJMICRO_CHECK_CASE(Case) check<test::Case>(rng, cmp);
    TRAJMICRO_KERNEL_CASES(TRAJMICRO_CHECK_CASE)
#undef TRAJMICRO_CHECK_CASE
  }
  return cmp.digest();
}

// The element-wise kernels (their own list, see kernel_cases.hpp), random shapes and the same
// with subnormal inputs.
std::uint32_t fast_elementwise_digest() {
  CaseRng rng;
  Compare cmp;
  for (int trial = 0; trial < kTrials; ++trial) {
#define TRAJMICRO_CHECK_CASE(Case) \
  check<test::Case>(rng, cmp);     \
  check_subnormal(test::Case::random(rng, kMaxSide), Subnormals::kEveryOther, rng, cmp);
    TRAJMICRO_ELEMENTWISE_CASES(TRAJMICRO_CHECK_CASE)
#undef TRAJMICRO_CHECK_CASE
  }
  return cmp.digest();
}

}  // namespace trajmicro::target

// Helium exp_n (helium.hpp): det::exp's common path four lanes at a time, each block checked on its
// own, so an in-place call (x == y) stays exact: a block is stored only when all four lanes lie in
// [-87, 88] (exp's result normal, no special case) and the block raised no flush; any other block,
// and the last count % 4 values, take det::exp value by value (det::exp is compiled without
// Helium; calling it emits no Helium instruction here).
//
// The lanes run det::exp's operations in its order (det_math.cpp, exp and exp_reduced): kf = x log2e,
// k = int(kf +- 0.5) truncated (VCVT rounds toward zero, as static_cast<int>), r = (x - k ln2_hi) -
// k ln2_lo, the degree-7 Taylor polynomial by VMUL then VADD (never VFMA), times 2^k built from its
// bits. A subnormal input raises IDC and a subnormal intermediate UFC; either sends the block to
// det::exp. For lanes in [-87, 88] a flush cannot change the result (a subnormal x gives exactly
// 1.0 either way, r is never subnormal for a normal x, and k >= -126 keeps p * 2^k normal), so
// the check is Helium's general rule kept here as a guard: the target checks pass with it
// disabled too (docs/results.md).
#include <arm_mve.h>

#include "../exp_constants.hpp"
#include "helium.hpp"
#include "trajmicro/kernels/det_math.hpp"

namespace trajmicro::kernels::helium {
namespace {

using det::exp_constants::kLn2Hi;
using det::exp_constants::kLn2Lo;
using det::exp_constants::kLog2e;

// FPSCR once the block's result and range test exist: they are the asm's inputs, so the compiler
// cannot move their instructions after the read. The "memory" clobber keeps the next block's load,
// and so all its work, after it.
std::uint32_t fpscr_after(float32x4_t result, mve_pred16_t range) {
  std::uint32_t v;
  __asm__ volatile("vmrs %0, fpscr" : "=r"(v) : "w"(result), "r"(range) : "memory");
  return v;
}
void write_fpscr(std::uint32_t v) { __asm__ volatile("vmsr fpscr, %0" : : "r"(v) : "memory"); }

float32x4_t times_plus(float32x4_t p, float32x4_t r, float c) { return vaddq_n_f32(vmulq_f32(p, r), c); }

float32x4_t exp_normal_range(float32x4_t x) {
  const float32x4_t kf = vmulq_n_f32(x, kLog2e);
  // det::exp's kf >= 0 ? 0.5 : -0.5 as 0.5 with kf's sign bit (two bitwise operations where the
  // compare and select took six): they differ only at kf = -0, where both round to k = 0.
  const uint32x4_t sign = vandq_u32(vreinterpretq_u32_f32(kf), vdupq_n_u32(0x80000000u));
  const float32x4_t rounding = vreinterpretq_f32_u32(vorrq_u32(sign, vdupq_n_u32(0x3f000000u)));
  const int32x4_t k = vcvtq_s32_f32(vaddq_f32(kf, rounding));
  const float32x4_t kk = vcvtq_f32_s32(k);
  const float32x4_t r = vsubq_f32(vsubq_f32(x, vmulq_n_f32(kk, kLn2Hi)), vmulq_n_f32(kk, kLn2Lo));
  using det::exp_constants::kTaylor;
  float32x4_t p = vdupq_n_f32(kTaylor[0]);
  for (int t = 1; t < det::exp_constants::kTaylorTerms; ++t) p = times_plus(p, r, kTaylor[t]);
  const float32x4_t scale = vreinterpretq_f32_s32(vshlq_n_s32(vaddq_n_s32(k, 127), 23));
  return vmulq_f32(p, scale);
}

}  // namespace

void exp_n(const float* x, float* y, int count) {
  const FlushCheck check;
  int i = 0;
  for (; i + 4 <= count; i += 4) {
    const float32x4_t v = vld1q_f32(x + i);
    const mve_pred16_t in_range = vcmpleq_m_n_f32(v, 88.0f, vcmpgeq_n_f32(v, -87.0f));  // both, one predicate
    const float32x4_t e = exp_normal_range(v);
    const std::uint32_t flags = fpscr_after(e, in_range);
    if (in_range == 0xffff && (flags & kFlushFlags) == 0) {
      vst1q_f32(y + i, e);
      continue;
    }
    write_fpscr(flags & ~kFlushFlags);
    for (int l = 0; l < 4; ++l) y[i + l] = det::exp(x[i + l]);  // x[i + l] not yet overwritten
  }
  for (; i < count; ++i) y[i] = det::exp(x[i]);
}

}  // namespace trajmicro::kernels::helium

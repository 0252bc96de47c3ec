// Helium exp_n (helium.hpp): det::exp's common path four lanes at a time, each block checked on its
// own, so an in-place call (x == y) stays exact: a block is stored only when all four lanes lie in
// [-87, 87] (exp's result normal, no special case) and the block raised no flush; any other block,
// and the last count % 4 values, take det::exp value by value (det::exp is compiled without
// Helium; calling it emits no Helium instruction here).
//
// The lanes run det::exp's operations in its order (det_math.cpp, exp and exp_reduced): kf = x log2e,
// k = int(kf +- 0.5) truncated (VCVT rounds toward zero, as static_cast<int>), r = (x - k ln2_hi) -
// k ln2_lo, the degree-7 Taylor polynomial by VMUL then VADD (never VFMA), times 2^k built from its
// bits. A subnormal input raises IDC and a subnormal intermediate UFC; either sends the block to
// det::exp. For lanes in [-87, 87] a flush cannot change the result (a subnormal x gives exactly
// 1.0 either way, r is never subnormal for a normal x, and k >= -126 keeps p * 2^k normal), so
// the check is Helium's general rule kept here as a guard: the target checks pass with it
// disabled too (docs/results.md).
//
// The softmax steps (softmax_exp4, zero_softmax_terms, sigmoid_terms) run the element-wise
// operations around the exponential in the same block, so each value is loaded and stored once;
// a block whose lanes leave exp's common path takes det::exp lane by lane from its Helium
// operand, which raised no flush and so is exact. row_sums4 sums four rows side by side.
#include "../exp_constants.hpp"
#include "blocks.hpp"
#include "trajmicro/kernels/det_math.hpp"

namespace trajmicro::kernels::helium {
namespace {

using det::exp_constants::kLn2Hi;
using det::exp_constants::kLn2Lo;
using det::exp_constants::kLog2e;

float32x4_t times_plus(float32x4_t p, float32x4_t r, float c) { return vaddq_n_f32(vmulq_f32(p, r), c); }

float32x4_t exp_normal_range(float32x4_t x) {
  const float32x4_t kf = vmulq_n_f32(x, kLog2e);
  // det::exp's kf >= 0 ? 0.5 : -0.5 as 0.5 with kf's sign bit (two bitwise operations where the
  // compare and select took six): they differ only at kf = -0, where both round to k = 0.
  const uint32x4_t sign = vandq_u32(vreinterpretq_u32_f32(kf), vdupq_n_u32(0x80000000u));
  const float32x4_t rounding = vreinterpretq_f32_u32(vorrq_n_u32(sign, 0x3f000000u));  // VORR immediate
  const int32x4_t k = vcvtq_s32_f32(vaddq_f32(kf, rounding));
  const float32x4_t kk = vcvtq_f32_s32(k);
  const float32x4_t r = vsubq_f32(vsubq_f32(x, vmulq_n_f32(kk, kLn2Hi)), vmulq_n_f32(kk, kLn2Lo));
  using det::exp_constants::kTaylor;
  float32x4_t p = vdupq_n_f32(kTaylor[0]);
  for (int t = 1; t < det::exp_constants::kTaylorTerms; ++t) p = times_plus(p, r, kTaylor[t]);
  const float32x4_t scale = vreinterpretq_f32_s32(vshlq_n_s32(vaddq_n_s32(k, 127), 23));
  return vmulq_f32(p, scale);
}

// Whether det::exp's common path holds for all four lanes: each |t| <= 87, from the lanes' largest
// magnitude bits (a NaN's exceed 87's; integer instructions, so no predicate moves through a core
// register as a float compare's does).
bool in_exp_range(float32x4_t v) {
  const uint32x4_t magnitude = vbicq_u32(vreinterpretq_u32_f32(v), vdupq_n_u32(0x80000000u));
  return vmaxvq_u32(0u, magnitude) <= 0x42ae0000u;  // the bits of 87.0f
}

// f(exp(t)) for the four lanes of t: Helium's common path where it holds, else lane by lane
// through the scalar exact (det::exp, then Scalar); false, nothing stored, if the block flushed.
// The range decides first, so a block off the common path never runs the vector exponential,
// whose flags from lanes that would be discarded (t in (-88, -87) underflows) would otherwise
// read as a flush and send the rest of the call to the scalar path.
template <class Vector, class Scalar>
bool store_exp_block(float32x4_t t, float* y, Vector vector, Scalar scalar) {
  if (__builtin_expect(!in_exp_range(t), 0)) {
    if (flushed_after(t)) return false;
    float lanes[4];
    vst1q_f32(lanes, t);  // t itself raised no flush: exact
    for (int l = 0; l < 4; ++l) y[l] = scalar(det::exp(lanes[l]));
    return true;
  }
  const float32x4_t r = vector(exp_normal_range(t));
  if (flushed_after(r)) return false;
  vst1q_f32(y, r);
  return true;
}

}  // namespace

void exp_n(const float* x, float* y, int count) {
  const FlushCheck check;
  const auto same = [](auto e) { return e; };
  int i = 0;
  for (; i + 4 <= count; i += 4) {
    if (store_exp_block(vld1q_f32(x + i), y + i, same, same)) continue;
    clear_flush();
    for (int l = 0; l < 4; ++l) y[i + l] = det::exp(x[i + l]);  // x[i + l] not yet overwritten
  }
  for (; i < count; ++i) y[i] = det::exp(x[i]);
}

// The four rows' maxima by gathers (lane q is row q, its addresses moving on by one float), the
// reference's m = x > m ? x : m from x[0]; then each row's x - m and its exponential, in place.
int softmax_exp4(float* block, int len, float* maxima) {
  const FlushCheck check;
  const auto same = [](auto e) { return e; };
  const std::uint32_t base = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(block));
  uint32x4_t addresses = vaddq_n_u32(vmulq_n_u32(vidupq_n_u32(0u, 1), static_cast<std::uint32_t>(len) * 4u), base);
  float32x4_t m = vldrwq_gather_base_f32(addresses, 0);
  for (int j = 1; j < len; ++j) {
    const float32x4_t v = gather_next_float(addresses);
    m = vpselq_f32(v, m, vcmpgtq_f32(v, m));
  }
  if (flushed_after(m)) return -1;
  vst1q_f32(maxima, m);
  for (int q = 0; q < 4; ++q) {
    const float mq = maxima[q];
    float* row = block + q * len;
    int j = 0;
    for (; j + 4 <= len; j += 4) {
      const float32x4_t t = vsubq_n_f32(vld1q_f32(row + j), mq);
      if (!store_exp_block(t, row + j, same, same)) return q * len + j;
    }
    for (; j < len; ++j) row[j] = det::exp(row[j] - mq);
  }
  return 4 * len;
}

// t = a * m, then (exp(t) - 1)^2, four at a time.
int zero_softmax_terms(const float* a, const float* m, int count, float* z) {
  const FlushCheck check;
  const auto square_less_one = [](float32x4_t e) {
    const float32x4_t t = vsubq_n_f32(e, 1.0f);
    return vmulq_f32(t, t);
  };
  const auto square_less_one_scalar = [](float e) {
    const float t = e - 1.0f;
    return t * t;
  };
  int i = 0;
  for (; i + 4 <= count; i += 4) {
    const float32x4_t t = vmulq_f32(vld1q_f32(a + i), vld1q_f32(m + i));
    if (!store_exp_block(t, z + i, square_less_one, square_less_one_scalar)) return i;
  }
  return i;
}

// 1 + exp(-v), four at a time: the sign flipped with an integer XOR (-v bit for bit).
int sigmoid_terms(float* v, int count) {
  const FlushCheck check;
  const uint32x4_t sign = vdupq_n_u32(0x80000000u);
  int i = 0;
  for (; i + 4 <= count; i += 4) {
    const float32x4_t t =
        vreinterpretq_f32_u32(veorq_u32(vld1q_u32(reinterpret_cast<const std::uint32_t*>(v + i)), sign));
    if (!store_exp_block(
            t, v + i, [](float32x4_t e) { return vaddq_n_f32(e, 1.0f); }, [](float e) { return 1.0f + e; }))
      return i;
  }
  return i;
}

// Lane q is row q: a gather of x[q][j] for the four rows (its addresses move on by one float),
// then VADD, so each row's sum runs over j ascending from +0 as the reference's.
bool row_sums4(const float* block, int len, float* sums) {
  const FlushCheck check;
  const std::uint32_t base = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(block));
  const std::uint32_t row_bytes = static_cast<std::uint32_t>(len) * 4u;
  // Writeback gathers add the offset before loading, so start one float before each row.
  uint32x4_t addresses = vaddq_n_u32(vmulq_n_u32(vidupq_n_u32(0u, 1), row_bytes), base - 4u);
  float32x4_t s = vdupq_n_f32(0.0f);
  for (int j = 0; j < len; ++j) s = vaddq_f32(s, gather_next_float(addresses));
  if (flushed_after(s)) return false;
  vst1q_f32(sums, s);
  return true;
}

}  // namespace trajmicro::kernels::helium

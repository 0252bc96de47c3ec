// Hand-tuned softmax, sigmoid and ZeroSoftmax (fast.hpp): the exponentials through det::exp_n,
// four rows' sums side by side, each in the reference's order.
#include "trajmicro/kernels/fast.hpp"

#include "../simd.hpp"
#include "trajmicro/kernels/det_math.hpp"
#if defined(TRAJMICRO_HELIUM)
#include "../helium/helium.hpp"
#endif

namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE {

using namespace ::trajmicro::kernels::simd;  // NOLINT: the vector helpers every fast kernel uses

// The exponential kernels below run the reference's element-wise steps as separate passes so the
// exponentials go through det::exp_n (four or eight lanes at a time), and take four rows at a
// time so the rows' sums, each still over j ascending, run as four independent chains.
namespace {

constexpr int kSumRows = 4;

// s[q] = sum over j ascending of block[q * len + j] for the block's count <= kSumRows rows; a full
// block's four sums run side by side.
inline void block_row_sums(const float* block, int count, int len, float (&s)[kSumRows]) {
#if defined(TRAJMICRO_HELIUM)
  if (count == kSumRows && helium::row_sums4(block, len, s)) return;  // false after a flush
#endif
  if (count == kSumRows) {
    const float *r0 = block, *r1 = block + len, *r2 = block + 2 * len, *r3 = block + 3 * len;
    float s0 = 0.0f, s1 = 0.0f, s2 = 0.0f, s3 = 0.0f;
    for (int j = 0; j < len; ++j) {
      s0 += r0[j];
      s1 += r1[j];
      s2 += r2[j];
      s3 += r3[j];
    }
    s[0] = s0;
    s[1] = s1;
    s[2] = s2;
    s[3] = s3;
    return;
  }
  for (int q = 0; q < count; ++q) {
    s[q] = 0.0f;
    for (int j = 0; j < len; ++j) s[q] += block[q * len + j];
  }
}

// The reference's running maximum (m = x[j] > m ? x[j] : m from m = x[0]). With SIMD each lane
// keeps its own running maximum from x[0]: the same value (a NaN x[0] stays NaN in every lane,
// a later NaN is never taken), except that equal +0 and -0 may trade places — harmless to the
// softmax, whose x - m then differ only in the sign of a zero, and exp(+-0) = 1.
inline float row_max(const float* x, int len) {
  float m = x[0];
  int j = 1;
#if defined(TRAJMICRO_FLOAT_SIMD)
  if (len >= kLanes) {
    VF lanes = splat<VF>(x[0]);
    for (j = 0; j + kLanes <= len; j += kLanes) {
      const VF v = load<VF>(x + j);
      lanes = select(v > lanes, v, lanes);
    }
    for (int l = 0; l < kLanes; ++l) m = lanes[l] > m ? lanes[l] : m;
  }
#endif
  for (; j < len; ++j) m = x[j] > m ? x[j] : m;
  return m;
}

// Helium's exp(x - row maximum) for a block of 4 rows, finished by the scalar FPU where Helium
// stopped (at a block that flushed a subnormal); false, nothing changed, where Helium did not
// start (another target, a shorter block, or maxima that flushed).
inline bool helium_exponentials(float* block, int count, int len) {
#if defined(TRAJMICRO_HELIUM)
  float maxima[kSumRows];
  if (count != kSumRows) return false;
  const int done = helium::softmax_exp4(block, len, maxima);
  if (done < 0) return false;
  for (int i = done; i < kSumRows * len; ++i) block[i] = det::exp(block[i] - maxima[i / len]);
  return true;
#else
  (void)block, (void)count, (void)len;
  return false;
#endif
}

// v[i] = v[i] / d (divide_by) or 1 / v[i] (reciprocals), four values per step: on the Cortex-M
// scalar FPU one VDIV each, the four loads and stores as one VLDM and one VSTM (s8-s11, which
// the calling convention lets a function clobber), where the loop spent a load, a store and a
// test per value. The same divisions, each rounded once.
#if defined(__arm__) && defined(__ARM_FP) && !defined(TRAJMICRO_FLOAT_SIMD)
inline void divide4(float* v, float d) {
  __asm__ volatile(
      "vldmia %[v], {s8-s11}\n\t"
      "vdiv.f32 s8, s8, %[d]\n\t"
      "vdiv.f32 s9, s9, %[d]\n\t"
      "vdiv.f32 s10, s10, %[d]\n\t"
      "vdiv.f32 s11, s11, %[d]\n\t"
      "vstmia %[v], {s8-s11}"
      :
      : [v] "r"(v), [d] "t"(d)
      : "s8", "s9", "s10", "s11", "memory");
}
inline void reciprocal4(float* v) {
  __asm__ volatile(
      "vldmia %[v], {s8-s11}\n\t"
      "vdiv.f32 s8, %[one], s8\n\t"
      "vdiv.f32 s9, %[one], s9\n\t"
      "vdiv.f32 s10, %[one], s10\n\t"
      "vdiv.f32 s11, %[one], s11\n\t"
      "vstmia %[v], {s8-s11}"
      :
      : [v] "r"(v), [one] "t"(1.0f)
      : "s8", "s9", "s10", "s11", "memory");
}
inline void divide_by(float* v, int count, float d) {
  int i = 0;
  for (; i + 4 <= count; i += 4) divide4(v + i, d);
  for (; i < count; ++i) v[i] = v[i] / d;
}
[[maybe_unused]] inline void reciprocals(float* v, int count) {  // sigmoid's, on Helium only
  int i = 0;
  for (; i + 4 <= count; i += 4) reciprocal4(v + i);
  for (; i < count; ++i) v[i] = 1.0f / v[i];
}
#else  // elsewhere the plain loops, which the SIMD targets' compilers vectorise themselves
inline void divide_by(float* v, int count, float d) {
  for (int i = 0; i < count; ++i) v[i] = v[i] / d;
}
[[maybe_unused]] inline void reciprocals(float* v, int count) {  // sigmoid's, on Helium only
  for (int i = 0; i < count; ++i) v[i] = 1.0f / v[i];
}
#endif

}  // namespace

void softmax_rows(float* x, int rows, int len) {
  for (int r0 = 0; r0 < rows; r0 += kSumRows) {
    const int count = min_int(kSumRows, rows - r0);
    float* block = x + r0 * len;
    if (!helium_exponentials(block, count, len)) {
      for (int q = 0; q < count; ++q) {
        float* row = block + q * len;
        const float m = row_max(row, len);
        for (int j = 0; j < len; ++j) row[j] = row[j] - m;
      }
      det::exp_n(block, block, count * len);
    }
    float s[kSumRows];
    block_row_sums(block, count, len, s);
    for (int q = 0; q < count; ++q) {
      float* row = block + q * len;
      divide_by(row, len, s[q]);
    }
  }
}

void softmax_row(float* x, int len) { softmax_rows(x, 1, len); }

void sigmoid(float* v, int count) {
#if defined(TRAJMICRO_HELIUM)
  // v = 1 + exp(-v) up to where Helium stopped (at a block that flushed a subnormal), then the rest.
  const int done = helium::sigmoid_terms(v, count);
  for (int i = done; i < count; ++i) v[i] = -v[i];
  det::exp_n(v + done, v + done, count - done);
  for (int i = done; i < count; ++i) v[i] = 1.0f + v[i];
  reciprocals(v, count);
#else
  for (int i = 0; i < count; ++i) v[i] = -v[i];
  det::exp_n(v, v, count);
  for (int i = 0; i < count; ++i) v[i] = 1.0f / (1.0f + v[i]);
#endif
}

void zero_softmax(const float* a, const float* m, int rows, int len, float* z) {
  for (int r0 = 0; r0 < rows; r0 += kSumRows) {
    const int count = min_int(kSumRows, rows - r0);
    const int items = count * len;
    float* zb = z + r0 * len;
    const float* ab = a + r0 * len;
    const float* mb = m + r0 * len;
    int done = 0;
#if defined(TRAJMICRO_HELIUM)
    // (exp(a * m) - 1)^2 where Helium stopped (at a block that flushed a subnormal), then the rest.
    done = helium::zero_softmax_terms(ab, mb, items, zb);
#endif
    for (int i = done; i < items; ++i) zb[i] = ab[i] * mb[i];  // z may be a: same index
    det::exp_n(zb + done, zb + done, items - done);
    for (int i = done; i < items; ++i) {
      const float t = zb[i] - 1.0f;
      zb[i] = t * t;
    }
    float s[kSumRows];
    block_row_sums(zb, count, len, s);
    for (int q = 0; q < count; ++q) {
      const float denominator = s[q] + 1e-5f;
      float* zr = zb + q * len;
      divide_by(zr, len, denominator);
    }
  }
}

}  // namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE

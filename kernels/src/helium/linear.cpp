// Helium linear and aggregate (helium.hpp): weights packed (in, out) as fast::linear takes them. Blocks of 3 rows
// x 8 outputs (six Q accumulators, one weight vector, one product) or 2 rows x 8 (four, two, two),
// each row's input as a core register (VMUL's vector-by-scalar form), within Helium's eight Q
// registers. Each sum starts from +0 and
// adds x[r][k] * w[k][o] for k ascending, then the bias: the reference's order, product rounded
// before the sum (VMUL then VADD; Helium's VFMA would fuse them).
#include "blocks.hpp"

namespace trajmicro::kernels::helium {
namespace {

// One step k, k + 1 of a 2-row x 8-output block: acc[q][j] += x_q[k] * w[k][j] then x_q[k + 1] *
// w[k + 1][j], in that order, VMUL by a core register then VADD. x0 and x1 move on by two inputs,
// w by two weight rows. Inline assembly because GCC 12 spends two more instructions per k on this
// block (14 for 32 FLOP) and spills it when the k loop is unrolled.
inline void linear_2x8_pair(const float*& x0, const float*& x1, const float*& w, int w_row_bytes, float32x4_t& a00,
                            float32x4_t& a01, float32x4_t& a10, float32x4_t& a11) {
  float32x4_t w0, w1, p0, p1;
  float s0, s1, t0, t1;
  __asm__ volatile(
      "ldrd %[s0], %[s1], [%[x0]], #8\n\t"
      "ldrd %[t0], %[t1], [%[x1]], #8\n\t"
      "vldrw.u32 %q[w0], [%[w]]\n\t"
      "vldrw.u32 %q[w1], [%[w], #16]\n\t"
      "add %[w], %[w], %[stride]\n\t"
      "vmul.f32 %q[p0], %q[w0], %[s0]\n\t"
      "vmul.f32 %q[p1], %q[w1], %[s0]\n\t"
      "vadd.f32 %q[a00], %q[a00], %q[p0]\n\t"
      "vadd.f32 %q[a01], %q[a01], %q[p1]\n\t"
      "vmul.f32 %q[p0], %q[w0], %[t0]\n\t"
      "vmul.f32 %q[p1], %q[w1], %[t0]\n\t"
      "vadd.f32 %q[a10], %q[a10], %q[p0]\n\t"
      "vadd.f32 %q[a11], %q[a11], %q[p1]\n\t"
      "vldrw.u32 %q[w0], [%[w]]\n\t"
      "vldrw.u32 %q[w1], [%[w], #16]\n\t"
      "add %[w], %[w], %[stride]\n\t"
      "vmul.f32 %q[p0], %q[w0], %[s1]\n\t"
      "vmul.f32 %q[p1], %q[w1], %[s1]\n\t"
      "vadd.f32 %q[a00], %q[a00], %q[p0]\n\t"
      "vadd.f32 %q[a01], %q[a01], %q[p1]\n\t"
      "vmul.f32 %q[p0], %q[w0], %[t1]\n\t"
      "vmul.f32 %q[p1], %q[w1], %[t1]\n\t"
      "vadd.f32 %q[a10], %q[a10], %q[p0]\n\t"
      "vadd.f32 %q[a11], %q[a11], %q[p1]"
      : [a00] "+w"(a00), [a01] "+w"(a01), [a10] "+w"(a10), [a11] "+w"(a11), [w0] "=&w"(w0), [w1] "=&w"(w1),
        [p0] "=&w"(p0), [p1] "=&w"(p1), [s0] "=&r"(s0), [s1] "=&r"(s1), [t0] "=&r"(t0), [t1] "=&r"(t1), [x0] "+r"(x0),
        [x1] "+r"(x1), [w] "+r"(w)
      : [stride] "r"(w_row_bytes)
      : "memory");
}

// One step k, k + 1 of a 3-row x 8-output block: six Q accumulators, then one weight vector and
// one product at a time, which fills Helium's eight Q registers; 33 instructions for 96 FLOP where
// the 2-row block takes 25 for 64. Same order and rounding as linear_2x8_pair.
inline void linear_3x8_pair(const float*& x0, const float*& x1, const float*& x2, const float*& w, int w_row_bytes,
                            float32x4_t& a00, float32x4_t& a01, float32x4_t& a10, float32x4_t& a11, float32x4_t& a20,
                            float32x4_t& a21) {
  float32x4_t wv, p;
  float s0, s1, t0, t1, u0, u1;
// clang-format off
#define TRAJMICRO_LINEAR_3X8_VECTOR(offset, a0, a1, a2, x_0, x_1, x_2) \
  "vldrw.u32 %q[wv], [%[w]" offset "]\n\t"                            \
  "vmul.f32 %q[p], %q[wv], %[" x_0 "]\n\t"                            \
  "vadd.f32 %q[" a0 "], %q[" a0 "], %q[p]\n\t"                        \
  "vmul.f32 %q[p], %q[wv], %[" x_1 "]\n\t"                            \
  "vadd.f32 %q[" a1 "], %q[" a1 "], %q[p]\n\t"                        \
  "vmul.f32 %q[p], %q[wv], %[" x_2 "]\n\t"                            \
  "vadd.f32 %q[" a2 "], %q[" a2 "], %q[p]\n\t"
  __asm__ volatile(
      "ldrd %[s0], %[s1], [%[x0]], #8\n\t"
      "ldrd %[t0], %[t1], [%[x1]], #8\n\t"
      "ldrd %[u0], %[u1], [%[x2]], #8\n\t"
      TRAJMICRO_LINEAR_3X8_VECTOR("", "a00", "a10", "a20", "s0", "t0", "u0")
      TRAJMICRO_LINEAR_3X8_VECTOR(", #16", "a01", "a11", "a21", "s0", "t0", "u0")
      "add %[w], %[w], %[stride]\n\t"
      TRAJMICRO_LINEAR_3X8_VECTOR("", "a00", "a10", "a20", "s1", "t1", "u1")
      TRAJMICRO_LINEAR_3X8_VECTOR(", #16", "a01", "a11", "a21", "s1", "t1", "u1")
      "add %[w], %[w], %[stride]"
      // clang-format on
      : [a00] "+w"(a00), [a01] "+w"(a01), [a10] "+w"(a10), [a11] "+w"(a11), [a20] "+w"(a20), [a21] "+w"(a21),
        [wv] "=&w"(wv), [p] "=&w"(p), [s0] "=&r"(s0), [s1] "=&r"(s1), [t0] "=&r"(t0), [t1] "=&r"(t1), [u0] "=&r"(u0),
        [u1] "=&r"(u1), [x0] "+r"(x0), [x1] "+r"(x1), [x2] "+r"(x2), [w] "+r"(w)
      : [stride] "r"(w_row_bytes)
      : "memory");
#undef TRAJMICRO_LINEAR_3X8_VECTOR
}

// 3 rows x 8 outputs at o: the pairs of k through linear_3x8_pair, an odd last k with intrinsics.
// Written out like linear_block_2x8, not as one template over rows: with the accumulators and row
// pointers in arrays GCC 12 spent 43,000 more instructions on the Cortex-M55's Multiclass-SGCN
// forward at n = 16.
template <bool kPrelu>
__attribute__((always_inline)) inline void linear_block_3x8(const float* __restrict x, int in, int x_row_stride,
                                                            const float* __restrict w_io, int w_row_stride,
                                                            const float* __restrict b, float slope, int y_row_stride,
                                                            int o, float* __restrict y) {
  float32x4_t a00 = vdupq_n_f32(0.0f), a01 = a00, a10 = a00, a11 = a00, a20 = a00, a21 = a00;
  const float* x0 = x;
  const float* x1 = x + x_row_stride;
  const float* x2 = x + 2 * x_row_stride;
  const float* w = w_io + o;
  for (int pair = 0; pair < in / 2; ++pair)
    linear_3x8_pair(x0, x1, x2, w, w_row_stride * 4, a00, a01, a10, a11, a20, a21);
  if (in % 2 != 0) {
    const float32x4_t w0 = vld1q_f32(w), w1 = vld1q_f32(w + 4);
    a00 = vaddq_f32(a00, vmulq_n_f32(w0, *x0));
    a01 = vaddq_f32(a01, vmulq_n_f32(w1, *x0));
    a10 = vaddq_f32(a10, vmulq_n_f32(w0, *x1));
    a11 = vaddq_f32(a11, vmulq_n_f32(w1, *x1));
    a20 = vaddq_f32(a20, vmulq_n_f32(w0, *x2));
    a21 = vaddq_f32(a21, vmulq_n_f32(w1, *x2));
  }
  if (b != nullptr) {
    const float32x4_t b0 = vld1q_f32(b + o), b1 = vld1q_f32(b + o + 4);
    a00 = vaddq_f32(a00, b0);
    a01 = vaddq_f32(a01, b1);
    a10 = vaddq_f32(a10, b0);
    a11 = vaddq_f32(a11, b1);
    a20 = vaddq_f32(a20, b0);
    a21 = vaddq_f32(a21, b1);
  }
  if constexpr (kPrelu) max_form_prelu_all(slope, a00, a01, a10, a11, a20, a21);
  vst1q_f32(y + o, a00);
  vst1q_f32(y + o + 4, a01);
  vst1q_f32(y + y_row_stride + o, a10);
  vst1q_f32(y + y_row_stride + o + 4, a11);
  vst1q_f32(y + 2 * y_row_stride + o, a20);
  vst1q_f32(y + 2 * y_row_stride + o + 4, a21);
}

// 2 rows x 8 outputs at o: the pairs of k through linear_2x8_pair, an odd last k with intrinsics.
template <bool kPrelu>
__attribute__((always_inline)) inline void linear_block_2x8(const float* __restrict x, int in, int x_row_stride,
                                                            const float* __restrict w_io, int w_row_stride,
                                                            const float* __restrict b, float slope, int y_row_stride,
                                                            int o, float* __restrict y) {
  float32x4_t a00 = vdupq_n_f32(0.0f), a01 = a00, a10 = a00, a11 = a00;
  const float* x0 = x;
  const float* x1 = x + x_row_stride;
  const float* w = w_io + o;
  for (int pair = 0; pair < in / 2; ++pair) linear_2x8_pair(x0, x1, w, w_row_stride * 4, a00, a01, a10, a11);
  if (in % 2 != 0) {
    const float32x4_t w0 = vld1q_f32(w), w1 = vld1q_f32(w + 4);
    a00 = vaddq_f32(a00, vmulq_n_f32(w0, *x0));
    a01 = vaddq_f32(a01, vmulq_n_f32(w1, *x0));
    a10 = vaddq_f32(a10, vmulq_n_f32(w0, *x1));
    a11 = vaddq_f32(a11, vmulq_n_f32(w1, *x1));
  }
  if (b != nullptr) {
    const float32x4_t b0 = vld1q_f32(b + o), b1 = vld1q_f32(b + o + 4);
    a00 = vaddq_f32(a00, b0);
    a01 = vaddq_f32(a01, b1);
    a10 = vaddq_f32(a10, b0);
    a11 = vaddq_f32(a11, b1);
  }
  if constexpr (kPrelu) max_form_prelu_all(slope, a00, a01, a10, a11);
  vst1q_f32(y + o, a00);
  vst1q_f32(y + o + 4, a01);
  vst1q_f32(y + y_row_stride + o, a10);
  vst1q_f32(y + y_row_stride + o + 4, a11);
}

// rows x (4 * kVec) outputs at o; kRows 1 to 3, kVec 1 or 2.
template <int kRows, int kVec, bool kPrelu>
void linear_block(const float* __restrict x, int in, int x_row_stride, const float* __restrict w_io, int w_row_stride,
                  const float* __restrict b, float slope, int y_row_stride, int o, float* __restrict y) {
  float32x4_t acc[kRows][kVec];
  for (int q = 0; q < kRows; ++q) {
    for (int j = 0; j < kVec; ++j) acc[q][j] = vdupq_n_f32(0.0f);
  }
  const float* w = w_io + o;
  for (int k = 0; k < in; ++k, w += w_row_stride) {
    float32x4_t wv[kVec];
    for (int j = 0; j < kVec; ++j) wv[j] = vld1q_f32(w + 4 * j);
    for (int q = 0; q < kRows; ++q) {
      const float s = x[q * x_row_stride + k];
      for (int j = 0; j < kVec; ++j) acc[q][j] = vaddq_f32(acc[q][j], vmulq_n_f32(wv[j], s));
    }
  }
  for (int q = 0; q < kRows; ++q) {
    for (int j = 0; j < kVec; ++j) {
      float32x4_t v = acc[q][j];
      if (b != nullptr) v = vaddq_f32(v, vld1q_f32(b + o + 4 * j));
      if constexpr (kPrelu) v = max_form_prelu(v, slope);
      vst1q_f32(y + q * y_row_stride + o + 4 * j, v);
    }
  }
}

template <int kRows, bool kPrelu>
void linear_rows(const float* x, int in, int x_row_stride, const float* w_io, int w_row_stride, const float* b,
                 float slope, int out, float* y, int y_row_stride) {
  int o = 0;
  for (; o + 8 <= out; o += 8) {
    if constexpr (kRows == 3) {
      linear_block_3x8<kPrelu>(x, in, x_row_stride, w_io, w_row_stride, b, slope, y_row_stride, o, y);
    } else if constexpr (kRows == 2) {
      linear_block_2x8<kPrelu>(x, in, x_row_stride, w_io, w_row_stride, b, slope, y_row_stride, o, y);
    } else {
      linear_block<kRows, 2, kPrelu>(x, in, x_row_stride, w_io, w_row_stride, b, slope, y_row_stride, o, y);
    }
  }
  if (o < out) linear_block<kRows, 1, kPrelu>(x, in, x_row_stride, w_io, w_row_stride, b, slope, y_row_stride, o, y);
}

// y (rows x out, rows y_row_stride apart) = x (rows x in) times w (in x out, rows w_row_stride apart) [+ b], then
// PReLU with kPrelu (its maximum form: 0 < slope <= 1), by blocks of 3 rows, the last 4 or 2 rows by blocks
// of 2 (the 1-row block costs 0.5 instructions per FLOP); takes out % 4 == 0.
template <bool kPrelu = false>
bool product(const float* x, int rows, int in, int x_row_stride, const float* w_io, int w_row_stride, const float* b,
             float slope, int out, float* y, int y_row_stride) {
  if (out % 4 != 0) return false;
  const FlushCheck check;
  const int two_row_blocks = rows % 3 == 1 && rows > 1 ? 2 : rows % 3 == 2 ? 1 : 0;
  int r = 0;
  for (; r + 3 <= rows - 2 * two_row_blocks; r += 3)
    linear_rows<3, kPrelu>(x + r * x_row_stride, in, x_row_stride, w_io, w_row_stride, b, slope, out,
                           y + r * y_row_stride, y_row_stride);
  for (; r + 2 <= rows; r += 2)
    linear_rows<2, kPrelu>(x + r * x_row_stride, in, x_row_stride, w_io, w_row_stride, b, slope, out,
                           y + r * y_row_stride, y_row_stride);
  if (r < rows)
    linear_rows<1, kPrelu>(x + r * x_row_stride, in, x_row_stride, w_io, w_row_stride, b, slope, out,
                           y + r * y_row_stride, y_row_stride);
  return !check.flushed();
}

}  // namespace

bool linear(const float* x, int rows, int in, int x_row_stride, const float* w_io, const float* b, int out, float* y) {
  return product(x, rows, in, x_row_stride, w_io, out, b, 0.0f, out, y, out);
}

bool linear_prelu(const float* x, int rows, int in, const float* w_io, const float* b, int out, float slope, float* y) {
  if (!(slope > 0.0f && slope <= 1.0f)) return false;  // the maximum form's slopes (helium::Prelu)
  return product<true>(x, rows, in, in, w_io, out, b, slope, out, y, out);
}

// The reference's sum over j of z[i][j] * x[j][f] is the linear's sum with z as the input and x as
// the weights (a product rounds the same in either order). Every column is summed: on this target
// the aggregation's cost does not depend on the mask.
bool aggregate(const float* z, int rows, int len, const float* x, int x_row_stride, int features, float* y) {
  return product(z, rows, len, len, x, x_row_stride, nullptr, 0.0f, features, y, features);
}

// The reference's dot / scale is dot * (1 / scale) bit for bit when scale is a power of two whose
// inverse is normal too: both round the same exact quotient.
bool exact_inverse(float scale, float* inverse) {
  std::uint32_t bits;
  __builtin_memcpy(&bits, &scale, sizeof bits);
  const std::uint32_t exponent = (bits >> 23) & 0xffu;
  if ((bits & 0x807fffffu) != 0 || exponent < 2 || exponent > 252) return false;
  const std::uint32_t inverse_bits = (254u - exponent) << 23;
  __builtin_memcpy(inverse, &inverse_bits, sizeof inverse_bits);
  return true;
}

// Per head and block of 16 keys (8 for a block of at most 8): the block's keys transposed into kt
// (the caller's scratch, kMaxHeadDim x kKeyBlock)
// by gathers (kt[c * 16 + jj] = key j0 + jj's component c; lanes past the last key repeat it and
// are never stored), the queries times kt through product (the linear's blocks), straight into the
// scores' rows when the block is whole, else 3 rows at a time through a tile; then each row's dots
// times 1 / scale.
bool attention_dots(const float* q, const float* k, int len, int heads, int head_dim, float scale, float* kt,
                    float* scores) {
  float inverse;
  if (head_dim > kMaxHeadDim || !exact_inverse(scale, &inverse)) return false;
  const FlushCheck check;
  const int width = heads * head_dim;
  float tile[3 * kKeyBlock];
  for (int h = 0; h < heads; ++h) {
    const float* qh = q + h * head_dim;
    float* sh = scores + h * len * len;
    for (int j0 = 0; j0 < len; j0 += kKeyBlock) {
      const int nj = len - j0 < kKeyBlock ? len - j0 : kKeyBlock;
      const int block_keys = nj <= kKeyBlock / 2 ? kKeyBlock / 2 : kKeyBlock;
      const float* kh = k + j0 * width + h * head_dim;
      for (int jj = 0; jj < block_keys; jj += 4) {
        std::uint32_t rows[4];
        for (int t = 0; t < 4; ++t) rows[t] = static_cast<std::uint32_t>((jj + t < nj ? jj + t : nj - 1) * width);
        const uint32x4_t offsets = vld1q_u32(rows);
        for (int c = 0; c < head_dim; ++c)
          vst1q_f32(kt + c * kKeyBlock + jj, vldrwq_gather_shifted_offset_f32(kh + c, offsets));
      }
      if (nj == block_keys) {
        if (!product(qh, len, head_dim, width, kt, kKeyBlock, nullptr, 0.0f, block_keys, sh + j0, len)) return false;
      } else {
        for (int i0 = 0; i0 < len; i0 += 3) {
          const int rows = len - i0 < 3 ? len - i0 : 3;
          if (!product(qh + i0 * width, rows, head_dim, width, kt, kKeyBlock, nullptr, 0.0f, block_keys, tile,
                       block_keys))
            return false;
          for (int r = 0; r < rows; ++r) {
            for (int jj = 0; jj < nj; ++jj) sh[(i0 + r) * len + j0 + jj] = tile[r * block_keys + jj];
          }
        }
      }
    }
    for (int i = 0; i < len; ++i) {
      float* row = sh + i * len;
      int j = 0;
      for (; j + 4 <= len; j += 4) vst1q_f32(row + j, vmulq_n_f32(vld1q_f32(row + j), inverse));
      for (; j < len; ++j) row[j] = row[j] * inverse;
    }
  }
  return !check.flushed();
}

}  // namespace trajmicro::kernels::helium

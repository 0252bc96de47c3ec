// Hand-tuned kernels (fast.hpp). Every loop nest is the reference's with the reduction loop moved
// outside the loop over independent outputs; the accumulators live in small fixed-size arrays or
// in the output itself, so the compiler vectorises the innermost loop without touching any sum's
// order. The comments name the reference loop each one reorders.
#include "trajmicro/kernels/fast.hpp"

#include "trajmicro/kernels/det_math.hpp"

namespace trajmicro::kernels::fast {
namespace {

inline float prelu(float v, float slope) { return v > 0.0f ? v : slope * v; }
inline int max_int(int a, int b) { return a > b ? a : b; }
inline int min_int(int a, int b) { return a < b ? a : b; }

// Float vectors (GCC/Clang vector extensions): element-wise IEEE operations, so a lane computes
// exactly what the scalar code computes. V4 has 4 lanes (SSE2 on x86-64, NEON on Arm, plain
// scalar code where the target has no float SIMD: Cortex-M4F/M7); VF is the widest vector the
// build enables: 8 lanes when AVX2 is on (x86-64-v3 builds), else V4. Lane count never changes a
// result, only how many independent outputs run side by side.
typedef float V4 __attribute__((vector_size(16)));
#if defined(__AVX2__)
typedef float V8 __attribute__((vector_size(32)));
typedef V8 VF;
#else
typedef V4 VF;
#endif
constexpr int kLanes = static_cast<int>(sizeof(VF) / sizeof(float));
// Without float SIMD (Cortex-M4F/M7) a vector is four scalar registers, and blocks sized for
// vector registers spill: there attention_scores and asymmetric_conv keep their scalar-friendly
// loop nests (TRAJMICRO_FLOAT_SIMD unset; chosen by bench/target's instruction counts).
#if defined(__SSE2__) || defined(__ARM_NEON)
#define TRAJMICRO_FLOAT_SIMD 1
#endif

template <typename V>
inline V load(const float* p) {
  V v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
template <typename V>
inline void store(float* p, V v) {
  __builtin_memcpy(p, &v, sizeof v);
}
// All lanes = s (a broadcast).
template <typename V>
inline V splat(float s);
template <>
inline V4 splat<V4>(float s) {
  return V4{s, s, s, s};
}
#if defined(__AVX2__)
template <>
inline V8 splat<V8>(float s) {
  return V8{s, s, s, s, s, s, s, s};
}
#endif
// Lane-wise mask ? a : b for a comparison result (all-ones or all-zero lanes): exact, bitwise.
template <typename V, typename Mask>
inline V select(Mask mask, V a, V b) {
  Mask ai, bi;
  __builtin_memcpy(&ai, &a, sizeof a);
  __builtin_memcpy(&bi, &b, sizeof b);
  const Mask bits = (mask & ai) | (~mask & bi);
  V out;
  __builtin_memcpy(&out, &bits, sizeof out);
  return out;
}
// prelu(v) = v > 0 ? v : slope * v, lane by lane (a bitwise select on SIMD targets; on scalar
// ones the bits would have to move through integer registers).
template <typename V>
inline V prelu_lanes(V v, V slope) {
#if defined(TRAJMICRO_FLOAT_SIMD)
  return select(v > V{}, v, slope * v);
#else
  V out;
  for (int l = 0; l < static_cast<int>(sizeof(V) / sizeof(float)); ++l) out[l] = prelu(v[l], slope[l]);
  return out;
#endif
}

// 3x3 convolution on rows of 16, a block of output channels at a time with 12 vector accumulators
// (3 channels x 4 vectors with 4 lanes, 6 x 2 with 8): each input vector feeds every channel of
// the block, each broadcast weight every vector of the row. The input is first copied into
// zero-bordered rows of 18 (at most kMaxPaddedRows of them, 4.6 KiB of stack), so all three column
// taps run over the full row: a border tap adds w * 0 = +-0, which leaves the sum unchanged (it
// starts at +0 and never becomes -0; the weights are finite), exactly like the reference's skipped
// tap.
// The `rows` rows of 16 of x, each between two zeros.
inline void pad_rows16(const float* __restrict x, int rows, float (*__restrict padded)[kTcnWidth + 2]) {
  for (int row = 0; row < rows; ++row) {
    padded[row][0] = 0.0f;
    __builtin_memcpy(&padded[row][1], x + row * kTcnWidth, kTcnWidth * sizeof(float));
    padded[row][kTcnWidth + 1] = 0.0f;
  }
}
#if defined(TRAJMICRO_FLOAT_SIMD)
void conv3x3_prelu_rows16(const float* __restrict x, int in_channels, int height, const float* __restrict w,
                          const float* __restrict b, int out_channels, float slope, bool residual,
                          float* __restrict y) {
  constexpr int kW = kTcnWidth;
  constexpr int kVecPerRow = kW / kLanes;
  constexpr int kBlock = 12 / kVecPerRow;
  const int plane = height * kW;
  float padded[kMaxPaddedRows][kW + 2];
  static_assert(sizeof padded <= kConv3x3PreluScratchBytes, "declared scratch");
  pad_rows16(x, in_channels * height, padded);
  const VF slope_v = splat<VF>(slope);
  for (int co = 0; co < out_channels; co += kBlock) {
    const int count = min_int(kBlock, out_channels - co);
    const float* wc[kBlock];
    for (int k = 0; k < kBlock; ++k) wc[k] = w + (co + min_int(k, count - 1)) * in_channels * 9;
    for (int r = 0; r < height; ++r) {
      VF acc[kBlock][kVecPerRow] = {};
      for (int ci = 0; ci < in_channels; ++ci) {
        for (int kr = 0; kr < 3; ++kr) {
          const int rr = r + kr - 1;
          if (rr < 0 || rr >= height) continue;
          const float* row = padded[ci * height + rr];
          const int tap = (ci * 3 + kr) * 3;
          for (int kc = 0; kc < 3; ++kc) {
            if (kLanes == 4) {  // 3 broadcasts, then each input vector feeds the block's 3 sums
              VF s[kBlock];
              for (int k = 0; k < kBlock; ++k) s[k] = splat<VF>(wc[k][tap + kc]);
              for (int j = 0; j < kVecPerRow; ++j) {
                const VF xv = load<VF>(row + kc + kLanes * j);
                for (int k = 0; k < kBlock; ++k) acc[k][j] = acc[k][j] + s[k] * xv;
              }
            } else {  // 8 lanes: the row's 2 input vectors, then each broadcast feeds both
              VF xv[kVecPerRow];
              for (int j = 0; j < kVecPerRow; ++j) xv[j] = load<VF>(row + kc + kLanes * j);
              for (int k = 0; k < kBlock; ++k) {
                const VF s = splat<VF>(wc[k][tap + kc]);
                for (int j = 0; j < kVecPerRow; ++j) acc[k][j] = acc[k][j] + s * xv[j];
              }
            }
          }
        }
      }
      for (int k = 0; k < count; ++k) {
        const int channel = co + k;
        float* out = y + channel * plane + r * kW;
        const float* skip = x + channel * plane + r * kW;
        const VF bias = splat<VF>(b[channel]);
        for (int j = 0; j < kVecPerRow; ++j) {
          const VF v = prelu_lanes(acc[k][j] + bias, slope_v);
          store(out + kLanes * j, residual ? v + load<VF>(skip + kLanes * j) : v);
        }
      }
    }
  }
}

#else
// Scalar targets (32 single-precision registers, no float SIMD): the vector blocks above need 48
// accumulator floats and spill; here 2 output channels x 8 columns of sums stay in registers, and
// the 10 inputs a row of 8 columns needs are loaded once per (ci, kr) for all three column taps
// of both channels. Same zero-bordered rows, same sum order (ci, kr, kc).
void conv3x3_prelu_rows16_scalar(const float* __restrict x, int in_channels, int height, const float* __restrict w,
                                 const float* __restrict b, int out_channels, float slope, bool residual,
                                 float* __restrict y) {
  constexpr int kW = kTcnWidth;
  constexpr int kCols = 8;
  constexpr int kBlock = 2;
  const int plane = height * kW;
  float padded[kMaxPaddedRows][kW + 2];
  static_assert(sizeof padded <= kConv3x3PreluScratchBytes, "declared scratch");
  pad_rows16(x, in_channels * height, padded);
  for (int co = 0; co < out_channels; co += kBlock) {
    const int count = min_int(kBlock, out_channels - co);
    const float* w0 = w + co * in_channels * 9;
    const float* w1 = w + (co + count - 1) * in_channels * 9;  // repeats the last channel when alone
    for (int r = 0; r < height; ++r) {
      for (int c0 = 0; c0 < kW; c0 += kCols) {
        float acc0[kCols] = {}, acc1[kCols] = {};
        for (int ci = 0; ci < in_channels; ++ci) {
          for (int kr = 0; kr < 3; ++kr) {
            const int rr = r + kr - 1;
            if (rr < 0 || rr >= height) continue;
            const float* row = &padded[ci * height + rr][c0];
            float xv[kCols + 2];
            for (int q = 0; q < kCols + 2; ++q) xv[q] = row[q];
            const int tap = (ci * 3 + kr) * 3;
            for (int kc = 0; kc < 3; ++kc) {
              const float a = w0[tap + kc], c = w1[tap + kc];
              for (int j = 0; j < kCols; ++j) {
                acc0[j] += a * xv[j + kc];
                acc1[j] += c * xv[j + kc];
              }
            }
          }
        }
        for (int k = 0; k < count; ++k) {
          const int channel = co + k;
          const float* acc = k == 0 ? acc0 : acc1;
          float* out = y + channel * plane + r * kW + c0;
          const float* skip = x + channel * plane + r * kW + c0;
          for (int j = 0; j < kCols; ++j) {
            const float v = prelu(acc[j] + b[channel], slope);
            out[j] = residual ? v + skip[j] : v;
          }
        }
      }
    }
  }
}
#endif

// Any width: the reference's loop nest with the columns innermost and the border taps skipped.
void conv3x3_prelu_any(const float* __restrict x, int in_channels, int height, int width, const float* __restrict w,
                       const float* __restrict b, int out_channels, float slope, bool residual, float* __restrict y) {
  const int plane = height * width;
  float acc[kMaxRowLength];
  static_assert(sizeof acc <= kConv3x3PreluScratchBytes, "declared scratch");
  for (int co = 0; co < out_channels; ++co) {
    for (int r = 0; r < height; ++r) {
      for (int c = 0; c < width; ++c) acc[c] = 0.0f;
      for (int ci = 0; ci < in_channels; ++ci) {
        for (int kr = 0; kr < 3; ++kr) {
          const int rr = r + kr - 1;
          if (rr < 0 || rr >= height) continue;
          const float* row = x + ci * plane + rr * width;
          for (int kc = 0; kc < 3; ++kc) {
            const float wv = w[((co * in_channels + ci) * 3 + kr) * 3 + kc];
            const int lo = max_int(0, 1 - kc), hi = min_int(width, width + 1 - kc);
            for (int c = lo; c < hi; ++c) acc[c] += wv * row[c + kc - 1];
          }
        }
      }
      float* out = y + co * plane + r * width;
      const float* skip = x + co * plane + r * width;
      for (int c = 0; c < width; ++c) {
        const float v = prelu(acc[c] + b[co], slope);
        out[c] = residual ? v + skip[c] : v;
      }
    }
  }
}

}  // namespace

// linear for out < 16 (the 5-number output head): the weights are first copied into rows padded
// to kVecOut vectors (zero lanes past out, whose sums are never stored), then 4 rows at a time:
// for k: for the rows: for the vectors, every sum in a register.
namespace {
// The sums of a linear block: acc[q][j] = sum over k ascending of xr[q][k] * w[k][kLanes j ..],
// w's rows w_stride apart. Loop order by lane count: with 4 lanes the rows' broadcasts first, then
// each weight vector feeds every row; with 8 the weight vectors first, then each row's broadcast
// feeds them all (the order that keeps both within the registers).
template <int kRows, int kVec>
inline void linear_block_sums(const float* const (&xr)[kRows], int in, const float* __restrict w, int w_stride,
                              VF (&acc)[kRows][kVec]) {
  for (int k = 0; k < in; ++k) {
    const float* wk = w + k * w_stride;
    if (kLanes == 4) {
      VF s[kRows];
      for (int q = 0; q < kRows; ++q) s[q] = splat<VF>(xr[q][k]);
      for (int j = 0; j < kVec; ++j) {
        const VF wv = load<VF>(wk + kLanes * j);
        for (int q = 0; q < kRows; ++q) acc[q][j] = acc[q][j] + s[q] * wv;
      }
    } else {
      VF wv[kVec];
      for (int j = 0; j < kVec; ++j) wv[j] = load<VF>(wk + kLanes * j);
      for (int q = 0; q < kRows; ++q) {
        const VF s = splat<VF>(xr[q][k]);
        for (int j = 0; j < kVec; ++j) acc[q][j] = acc[q][j] + s * wv[j];
      }
    }
  }
}

#if defined(TRAJMICRO_FLOAT_SIMD)
constexpr bool kNarrowPath = true;
#else
constexpr bool kNarrowPath = false;  // more instructions than the plain loop on scalar targets
#endif
template <int kVecOut>
void linear_narrow(const float* __restrict x, int rows, int in, int x_row_stride, const float* __restrict w_io,
                   const float* __restrict b, int out, float* __restrict y) {
  constexpr int kWidth = kVecOut * kLanes;
  constexpr int kRows = 4;
  float w_padded[kMaxNarrowIn][kWidth];
  float b_padded[kWidth];
  static_assert(sizeof w_padded + sizeof b_padded + sizeof(float) * kWidth <= kLinearScratchBytes, "declared scratch");
  for (int k = 0; k < in; ++k) {
    for (int o = 0; o < kWidth; ++o) w_padded[k][o] = o < out ? w_io[k * out + o] : 0.0f;
  }
  for (int o = 0; o < kWidth; ++o) b_padded[o] = b != nullptr && o < out ? b[o] : 0.0f;
  for (int r = 0; r < rows; r += kRows) {
    const int count = min_int(kRows, rows - r);
    const float* xr[kRows];  // rows past the end repeat the last one; their sums are not stored
    for (int q = 0; q < kRows; ++q) xr[q] = x + (r + min_int(q, count - 1)) * x_row_stride;
    VF acc[kRows][kVecOut] = {};
    linear_block_sums(xr, in, &w_padded[0][0], kWidth, acc);
    for (int q = 0; q < count; ++q) {
      float sums[kWidth];
      for (int v = 0; v < kVecOut; ++v) {
        const VF sum = b != nullptr ? acc[q][v] + load<VF>(b_padded + kLanes * v) : acc[q][v];
        store(sums + kLanes * v, sum);
      }
      for (int o = 0; o < out; ++o) y[(r + q) * out + o] = sums[o];
    }
  }
}
}  // namespace

// Reference: for r, o: sum over k. Here, when out is a multiple of 16: blocks of 16 outputs for
// kRows rows at a time (8 vector accumulators: 2 rows x 4 vectors with 4 lanes, 4 x 2 with 8), so
// each packed weight vector feeds every row of the block; out < 16: linear_narrow; otherwise for
// r: for k: for o (outputs side by side).
// With SIMD, linear_prelu applies the PReLU as the 16-wide blocks are stored (else a pass over y).
namespace {
template <bool kPrelu>
void linear_blocks(const float* x, int rows, int in, int x_row_stride, const float* w_io, const float* b, int out,
                   float slope, float* y) {
  constexpr int kVec = 16 / kLanes;
  constexpr int kRows = 8 / kVec;
  const VF slope_v = splat<VF>(slope);
  if (out % 16 == 0) {
    for (int o0 = 0; o0 < out; o0 += 16) {
      for (int r = 0; r < rows; r += kRows) {
        const int count = min_int(kRows, rows - r);
        const float* xr[kRows];  // rows past the end repeat the last one; their sums are not stored
        for (int q = 0; q < kRows; ++q) xr[q] = x + (r + min_int(q, count - 1)) * x_row_stride;
        VF acc[kRows][kVec] = {};
        linear_block_sums(xr, in, w_io + o0, out, acc);
        for (int q = 0; q < count; ++q) {
          for (int j = 0; j < kVec; ++j) {
            const VF sum = b != nullptr ? acc[q][j] + load<VF>(b + o0 + kLanes * j) : acc[q][j];
            store(y + (r + q) * out + o0 + kLanes * j, kPrelu ? prelu_lanes(sum, slope_v) : sum);
          }
        }
      }
    }
    return;
  }
  if (kPrelu) {
    linear(x, rows, in, x_row_stride, w_io, b, out, y);
    for (int i = 0; i < rows * out; ++i) y[i] = prelu(y[i], slope);
    return;
  }
  if (kNarrowPath && out < 16 && in <= kMaxNarrowIn) {
    if (out <= kLanes) return linear_narrow<1>(x, rows, in, x_row_stride, w_io, b, out, y);
    if (out <= 2 * kLanes) return linear_narrow<2>(x, rows, in, x_row_stride, w_io, b, out, y);
    return linear_narrow<4>(x, rows, in, x_row_stride, w_io, b, out, y);  // 4 lanes, out 9..15
  }
  for (int r = 0; r < rows; ++r) {
    float* __restrict acc = y + r * out;
    for (int o = 0; o < out; ++o) acc[o] = 0.0f;
    for (int k = 0; k < in; ++k) {
      const float xv = x[r * x_row_stride + k];
      const float* __restrict wk = w_io + k * out;
      for (int o = 0; o < out; ++o) acc[o] += xv * wk[o];
    }
    if (b != nullptr) {
      for (int o = 0; o < out; ++o) acc[o] = acc[o] + b[o];
    }
  }
}
}  // namespace

#if !defined(TRAJMICRO_FLOAT_SIMD)
namespace {
// Scalar targets, out a multiple of 8: 2 rows x 8 outputs of sums in registers (the vector blocks'
// 2 x 16 spill 32 single-precision registers); each weight loaded once for both rows.
void linear_scalar_blocks(const float* __restrict x, int rows, int in, int x_row_stride, const float* __restrict w_io,
                          const float* __restrict b, int out, float* __restrict y) {
  constexpr int kOut = 8;
  for (int o0 = 0; o0 < out; o0 += kOut) {
    for (int r = 0; r < rows; r += 2) {
      const bool pair = r + 1 < rows;
      const float* x0 = x + r * x_row_stride;
      const float* x1 = pair ? x0 + x_row_stride : x0;  // a lone last row runs twice, stored once
      float acc0[kOut] = {}, acc1[kOut] = {};
      for (int k = 0; k < in; ++k) {
        const float a = x0[k], c = x1[k];
        const float* wk = w_io + k * out + o0;
        for (int o = 0; o < kOut; ++o) {
          acc0[o] += a * wk[o];
          acc1[o] += c * wk[o];
        }
      }
      for (int o = 0; o < kOut; ++o) {
        y[r * out + o0 + o] = b != nullptr ? acc0[o] + b[o0 + o] : acc0[o];
        if (pair) y[(r + 1) * out + o0 + o] = b != nullptr ? acc1[o] + b[o0 + o] : acc1[o];
      }
    }
  }
}
}  // namespace
#endif

void linear(const float* x, int rows, int in, int x_row_stride, const float* w_io, const float* b, int out, float* y) {
#if !defined(TRAJMICRO_FLOAT_SIMD)
  if (out % 8 == 0) return linear_scalar_blocks(x, rows, in, x_row_stride, w_io, b, out, y);
#endif
  linear_blocks<false>(x, rows, in, x_row_stride, w_io, b, out, 0.0f, y);
}

void linear_prelu(const float* x, int rows, int in, const float* w_io, const float* b, int out, float slope, float* y) {
#if defined(TRAJMICRO_FLOAT_SIMD)
  linear_blocks<true>(x, rows, in, in, w_io, b, out, slope, y);
#else  // one copy of the block code on scalar targets (flash), the PReLU as a pass
  linear(x, rows, in, in, w_io, b, out, y);
  for (int i = 0; i < rows * out; ++i) y[i] = prelu(y[i], slope);
#endif
}

// Reference: for h, i, j: dot over c. Here: for h, blocks of 16 keys (transposed into a 4 KiB
// tile, so a key block's c-th components are one run of 16 floats), kQueries queries at a time:
// for c: for the block's vectors (8 vector sums side by side: 2 queries x 4 vectors with 4
// lanes, 4 x 2 with 8); then the softmax of each row as in the reference.
#if defined(TRAJMICRO_FLOAT_SIMD)
void attention_scores(const float* q, const float* k, int len, int heads, int head_dim, float scale, float* scores) {
  constexpr int kKeys = kAttentionKeyBlock;
  constexpr int kVec = kKeys / kLanes;
  constexpr int kQueries = 8 / kVec;
  const int width = heads * head_dim;
  const VF scale_v = splat<VF>(scale);
  float kt[kMaxHeadDim * kKeys];
  static_assert(sizeof kt + sizeof(float) * kKeys <= kAttentionScoresScratchBytes, "declared scratch");
  for (int h = 0; h < heads; ++h) {
    for (int j0 = 0; j0 < len; j0 += kKeys) {
      const int nj = min_int(kKeys, len - j0);
      for (int jj = 0; jj < kKeys; ++jj) {
        const int j = j0 + min_int(jj, nj - 1);  // lanes past the last key repeat it, never stored
        for (int c = 0; c < head_dim; ++c) kt[c * kKeys + jj] = k[j * width + h * head_dim + c];
      }
      for (int i0 = 0; i0 < len; i0 += kQueries) {
        const int ni = min_int(kQueries, len - i0);
        const float* qi[kQueries];
        for (int t = 0; t < kQueries; ++t) qi[t] = q + (i0 + min_int(t, ni - 1)) * width + h * head_dim;
        VF acc[kQueries][kVec] = {};
        for (int c = 0; c < head_dim; ++c) {
          VF kv[kVec];
          for (int v = 0; v < kVec; ++v) kv[v] = load<VF>(kt + c * kKeys + kLanes * v);
          for (int t = 0; t < kQueries; ++t) {
            const VF s = splat<VF>(qi[t][c]);
            for (int v = 0; v < kVec; ++v) acc[t][v] = acc[t][v] + s * kv[v];
          }
        }
        for (int t = 0; t < ni; ++t) {
          float dots[kKeys];
          for (int v = 0; v < kVec; ++v) store(dots + kLanes * v, acc[t][v] / scale_v);
          float* row = scores + (h * len + i0 + t) * len + j0;
          for (int jj = 0; jj < nj; ++jj) row[jj] = dots[jj];
        }
      }
    }
    softmax_rows(scores + h * len * len, len, len);
  }
}
#else
// Scalar targets: one query at a time, its 16 sums in registers.
void attention_scores(const float* q, const float* k, int len, int heads, int head_dim, float scale, float* scores) {
  constexpr int kBlock = kAttentionKeyBlock;
  const int width = heads * head_dim;
  float kt[kMaxHeadDim * kBlock];
  float acc[kBlock];
  static_assert(sizeof kt + sizeof acc <= kAttentionScoresScratchBytes, "declared scratch");
  for (int h = 0; h < heads; ++h) {
    for (int j0 = 0; j0 < len; j0 += kBlock) {
      const int nj = min_int(kBlock, len - j0);
      for (int jj = 0; jj < nj; ++jj) {
        for (int c = 0; c < head_dim; ++c) kt[c * kBlock + jj] = k[(j0 + jj) * width + h * head_dim + c];
      }
      for (int i = 0; i < len; ++i) {
        for (int jj = 0; jj < kBlock; ++jj) acc[jj] = 0.0f;
        const float* qi = q + i * width + h * head_dim;
        for (int c = 0; c < head_dim; ++c) {
          const float qv = qi[c];
          for (int jj = 0; jj < kBlock; ++jj) acc[jj] += qv * kt[c * kBlock + jj];
        }
        float* row = scores + (h * len + i) * len + j0;
        for (int jj = 0; jj < nj; ++jj) row[jj] = acc[jj] / scale;
      }
    }
    for (int i = 0; i < len; ++i) ref::softmax_row(scores + (h * len + i) * len, len);
  }
}
#endif

// Reference: for co, p: sum over ci. Here: for co, chunks of 64 positions: for ci: for p.
void conv1x1(const float* x, int in_channels, int x_channel_stride, int plane, const float* w, const float* b,
             int out_channels, int y_channel_stride, float* y) {
  constexpr int kChunk = kConv1x1Chunk;
  float acc[kChunk];
  static_assert(sizeof acc <= kConv1x1ScratchBytes, "declared scratch");
  for (int co = 0; co < out_channels; ++co) {
    for (int p0 = 0; p0 < plane; p0 += kChunk) {
      const int np = min_int(kChunk, plane - p0);
      for (int p = 0; p < kChunk; ++p) acc[p] = 0.0f;
      for (int ci = 0; ci < in_channels; ++ci) {
        const float wv = w[co * in_channels + ci];
        const float* xs = x + ci * x_channel_stride + p0;
        for (int p = 0; p < np; ++p) acc[p] += wv * xs[p];
      }
      float* out = y + co * y_channel_stride + p0;
      if (b != nullptr) {
        for (int p = 0; p < np; ++p) out[p] = acc[p] + b[co];
      } else {
        for (int p = 0; p < np; ++p) out[p] = acc[p];
      }
    }
  }
}

// With SIMD: blocks of 4 vectors of positions, their sums over the input channels in registers,
// then prelu(sum + b) + own as the reference; the last positions through conv1x1.
void fusion_channel(const float* x, int channels, int x_channel_stride, int plane, const float* w, const float* b,
                    float slope, int c, float* y) {
  const float* wc = w + c * channels;
  const float* own = x + c * x_channel_stride;
  int p0 = 0;
#if defined(TRAJMICRO_FLOAT_SIMD)
  constexpr int kVec = 4;
  const VF bias = splat<VF>(b[c]), slope_v = splat<VF>(slope);
  for (; p0 + kVec * kLanes <= plane; p0 += kVec * kLanes) {
    VF acc[kVec] = {};
    for (int ci = 0; ci < channels; ++ci) {
      const VF s = splat<VF>(wc[ci]);
      const float* xs = x + ci * x_channel_stride + p0;
      for (int j = 0; j < kVec; ++j) acc[j] = acc[j] + s * load<VF>(xs + kLanes * j);
    }
    for (int j = 0; j < kVec; ++j) {
      store(y + p0 + kLanes * j, prelu_lanes(acc[j] + bias, slope_v) + load<VF>(own + p0 + kLanes * j));
    }
  }
#endif
  if (p0 == plane) return;
  conv1x1(x + p0, channels, x_channel_stride, plane - p0, wc, b + c, 1, plane - p0, y + p0);
  for (int p = p0; p < plane; ++p) y[p] = prelu(y[p], slope) + own[p];
}

// Reference: for co, r, c: the 1x3 sum over (ci, kc), the 3x1 sum over (ci, kr). Here, for the
// 4-channel interaction-mask images: per row, blocks of columns for a group of output channels,
// the two sums of every (channel, vector) pair advancing together over ci so eight independent
// chains are in flight (blocks of 4 vectors x 1 channel, then 2 x 2, then single vectors x 4
// channels, then the reference's per-position path for the last columns). Each block's input columns are first
// copied into zero-bordered strips (a column outside the image reads 0), and a row outside the
// image is read from a zero row, so every tap runs: a border tap adds w * 0 = +-0, which leaves
// the sum unchanged like the TCN's (see conv3x3_prelu_rows16).
namespace {

constexpr int kMaxBlockColumns = 32;
alignas(32) constexpr float kZeroRow[kMaxBlockColumns] = {};

// Output row r, columns [c0, c0 + kVec lanes(V)), every output channel in groups of kCo: the sums
// in the reference's order, then prelu((c13 + b) + c31) + x lane by lane.
template <typename V, int kVec, int kCo>
inline void asymmetric_conv_block(const float* __restrict x, int height, int width, int r, int c0,
                                  const float* __restrict w31, const float* __restrict w13, const float* __restrict b13,
                                  float slope, float* __restrict y) {
  constexpr int kC = kMaskChannels;
  constexpr int kL = static_cast<int>(sizeof(V) / sizeof(float));
  constexpr int kCols = kL * kVec;
  static_assert(kCols <= kMaxBlockColumns, "the zero row covers one block");
  const int plane = height * width;
  float strip[kC][kCols + 2];  // columns c0 - 1 .. c0 + kCols of row r
  const float* taps[kC][3];    // rows r - 1, r, r + 1 from column c0 (or the zero row)
  for (int ci = 0; ci < kC; ++ci) {
    const float* row = x + ci * plane + r * width;
    strip[ci][0] = c0 > 0 ? row[c0 - 1] : 0.0f;
    __builtin_memcpy(&strip[ci][1], row + c0, kCols * sizeof(float));
    strip[ci][kCols + 1] = c0 + kCols < width ? row[c0 + kCols] : 0.0f;
    for (int kr = 0; kr < 3; ++kr) {
      const int rr = r + kr - 1;
      taps[ci][kr] = rr >= 0 && rr < height ? x + ci * plane + rr * width + c0 : kZeroRow;
    }
  }
  const V slope_v = splat<V>(slope);
  for (int co0 = 0; co0 < kC; co0 += kCo) {
    V h[kCo][kVec] = {}, v[kCo][kVec] = {};
    for (int ci = 0; ci < kC; ++ci) {
      for (int k = 0; k < 3; ++k) {  // the k-th 1x3 tap and the k-th 3x1 tap of every sum
        V across[kVec], down[kVec];
        for (int j = 0; j < kVec; ++j) {
          across[j] = load<V>(&strip[ci][k + kL * j]);
          down[j] = load<V>(taps[ci][k] + kL * j);
        }
        for (int g = 0; g < kCo; ++g) {
          const V s13 = splat<V>(w13[((co0 + g) * kC + ci) * 3 + k]);
          for (int j = 0; j < kVec; ++j) h[g][j] = h[g][j] + s13 * across[j];
          const V s31 = splat<V>(w31[((co0 + g) * kC + ci) * 3 + k]);
          for (int j = 0; j < kVec; ++j) v[g][j] = v[g][j] + s31 * down[j];
        }
      }
    }
    for (int g = 0; g < kCo; ++g) {
      const int co = co0 + g;
      const V bias = splat<V>(b13[co]);
      const float* own = x + co * plane + r * width + c0;
      float* out = y + co * plane + r * width + c0;
      for (int j = 0; j < kVec; ++j) {
        store(out + kL * j, prelu_lanes((h[g][j] + bias) + v[g][j], slope_v) + load<V>(own + kL * j));
      }
    }
  }
}

}  // namespace

#if defined(TRAJMICRO_FLOAT_SIMD)
void asymmetric_conv(const float* x, int channels, int height, int width, const float* w31, const float* w13,
                     const float* b13, float slope, float* y) {
  constexpr int kC = kMaskChannels;
  if (channels != kC) {
    ref::asymmetric_conv(x, channels, height, width, w31, w13, b13, slope, y);  // any channel count
    return;
  }
  const int plane = height * width;
  for (int r = 0; r < height; ++r) {
    int c0 = 0;
    for (; c0 + 4 * kLanes <= width; c0 += 4 * kLanes) {
      asymmetric_conv_block<VF, 4, 1>(x, height, width, r, c0, w31, w13, b13, slope, y);
    }
    for (; c0 + 2 * kLanes <= width; c0 += 2 * kLanes) {
      asymmetric_conv_block<VF, 2, 2>(x, height, width, r, c0, w31, w13, b13, slope, y);
    }
    for (; c0 + kLanes <= width; c0 += kLanes)
      asymmetric_conv_block<VF, 1, 4>(x, height, width, r, c0, w31, w13, b13, slope, y);
    if (kLanes > 4 && c0 + 4 <= width) {
      asymmetric_conv_block<V4, 1, 4>(x, height, width, r, c0, w31, w13, b13, slope, y);
      c0 += 4;
    }
    for (int co = 0; co < kC; ++co) {
      for (int c = c0; c < width; ++c) {
        y[co * plane + r * width + c] = ref::asymmetric_conv_at(x, kC, height, width, w31, w13, b13, slope, co, r, c);
      }
    }
  }
}
#else
// Scalar targets (32 single-precision registers): one output channel and kCols columns at a time,
// its two sums (2 x kCols floats) in registers; the zero-bordered row's kCols + 2 inputs are
// loaded once per input channel for all three column taps. Blocks of 8 columns, then 4, then the
// reference's per-position path.
namespace {
template <int kCols>
inline void asymmetric_conv_columns(const float* __restrict x, const float (*__restrict padded)[kMaxRowLength + 2],
                                    int height, int width, int r, int c0, const float* __restrict w31,
                                    const float* __restrict w13, const float* __restrict b13, float slope,
                                    float* __restrict y) {
  constexpr int kC = kMaskChannels;
  const int plane = height * width;
  for (int co = 0; co < kC; ++co) {
    float h[kCols] = {}, v[kCols] = {};
    for (int ci = 0; ci < kC; ++ci) {
      float xv[kCols + 2];
      for (int q = 0; q < kCols + 2; ++q) xv[q] = padded[ci][c0 + q];
      for (int kc = 0; kc < 3; ++kc) {
        const float wv = w13[(co * kC + ci) * 3 + kc];
        for (int j = 0; j < kCols; ++j) h[j] += wv * xv[j + kc];
      }
    }
    for (int ci = 0; ci < kC; ++ci) {
      for (int kr = 0; kr < 3; ++kr) {
        const int rr = r + kr - 1;
        if (rr < 0 || rr >= height) continue;
        const float wv = w31[(co * kC + ci) * 3 + kr];
        const float* row = x + ci * plane + rr * width + c0;
        for (int j = 0; j < kCols; ++j) v[j] += wv * row[j];
      }
    }
    const float* own = x + co * plane + r * width + c0;
    float* out = y + co * plane + r * width + c0;
    for (int j = 0; j < kCols; ++j) out[j] = prelu((h[j] + b13[co]) + v[j], slope) + own[j];
  }
}
}  // namespace

void asymmetric_conv(const float* x, int channels, int height, int width, const float* w31, const float* w13,
                     const float* b13, float slope, float* y) {
  constexpr int kC = kMaskChannels;
  if (channels != kC || width > kMaxRowLength) {
    ref::asymmetric_conv(x, channels, height, width, w31, w13, b13, slope, y);  // any channel count
    return;
  }
  const int plane = height * width;
  float padded[kC][kMaxRowLength + 2];
  static_assert(sizeof padded <= kAsymmetricConvScratchBytes, "declared scratch");
  for (int r = 0; r < height; ++r) {
    for (int ci = 0; ci < kC; ++ci) {
      padded[ci][0] = 0.0f;
      __builtin_memcpy(&padded[ci][1], x + ci * plane + r * width, static_cast<unsigned>(width) * sizeof(float));
      padded[ci][width + 1] = 0.0f;
    }
    int c0 = 0;
    for (; c0 + 8 <= width; c0 += 8)
      asymmetric_conv_columns<8>(x, padded, height, width, r, c0, w31, w13, b13, slope, y);
    for (; c0 + 4 <= width; c0 += 4)
      asymmetric_conv_columns<4>(x, padded, height, width, r, c0, w31, w13, b13, slope, y);
    for (int co = 0; co < kC; ++co) {
      for (int c = c0; c < width; ++c) {
        y[co * plane + r * width + c] = ref::asymmetric_conv_at(x, kC, height, width, w31, w13, b13, slope, co, r, c);
      }
    }
  }
}
#endif

// The exponential kernels below run the reference's element-wise steps as separate passes so the
// exponentials go through det::exp_n (four or eight lanes at a time), and take four rows at a
// time so the rows' sums, each still over j ascending, run as four independent chains.
namespace {

constexpr int kSumRows = 4;

// s[q] = sum over j ascending of block[q * len + j] for the block's count <= kSumRows rows; a full
// block's four sums run side by side.
inline void block_row_sums(const float* block, int count, int len, float (&s)[kSumRows]) {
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

}  // namespace

void softmax_rows(float* x, int rows, int len) {
  for (int r0 = 0; r0 < rows; r0 += kSumRows) {
    const int count = min_int(kSumRows, rows - r0);
    float* block = x + r0 * len;
    for (int q = 0; q < count; ++q) {
      float* row = block + q * len;
      const float m = row_max(row, len);
      for (int j = 0; j < len; ++j) row[j] = row[j] - m;
    }
    det::exp_n(block, block, count * len);
    float s[kSumRows];
    block_row_sums(block, count, len, s);
    for (int q = 0; q < count; ++q) {
      float* row = block + q * len;
      for (int j = 0; j < len; ++j) row[j] = row[j] / s[q];
    }
  }
}

void softmax_row(float* x, int len) { softmax_rows(x, 1, len); }

void sigmoid(float* v, int count) {
  for (int i = 0; i < count; ++i) v[i] = -v[i];
  det::exp_n(v, v, count);
  for (int i = 0; i < count; ++i) v[i] = 1.0f / (1.0f + v[i]);
}

void zero_softmax(const float* a, const float* m, int rows, int len, float* z) {
  for (int r0 = 0; r0 < rows; r0 += kSumRows) {
    const int count = min_int(kSumRows, rows - r0);
    const int items = count * len;
    float* zb = z + r0 * len;
    const float* ab = a + r0 * len;
    const float* mb = m + r0 * len;
    for (int i = 0; i < items; ++i) zb[i] = ab[i] * mb[i];  // z may be a: same index
    det::exp_n(zb, zb, items);
    for (int i = 0; i < items; ++i) {
      const float t = zb[i] - 1.0f;
      zb[i] = t * t;
    }
    float s[kSumRows];
    block_row_sums(zb, count, len, s);
    for (int q = 0; q < count; ++q) {
      const float denominator = s[q] + 1e-5f;
      float* zr = zb + q * len;
      for (int j = 0; j < len; ++j) zr[j] = zr[j] / denominator;
    }
  }
}

// Reference: for p: the mean over the heads, then each head's threshold. Here, for 4 heads, 4 or 8
// positions at a time (the mean as ((m0 + m1) + m2) + m3 then / 4, as the reference sums).
void mask_adaptive(float* m, int heads, int rows, int cols) {
#if defined(TRAJMICRO_FLOAT_SIMD)
  if (heads == 4) {
    const int map = rows * cols;
    float* m0 = m;
    float* m1 = m + map;
    float* m2 = m + 2 * map;
    float* m3 = m + 3 * map;
    const VF four = splat<VF>(4.0f);
    int p = 0;
    for (; p + kLanes <= map; p += kLanes) {
      const VF a = load<VF>(m0 + p), b = load<VF>(m1 + p), c = load<VF>(m2 + p), d = load<VF>(m3 + p);
      const VF threshold = (((a + b) + c) + d) / four;
      store(m0 + p, select(a > threshold, a, VF{}));
      store(m1 + p, select(b > threshold, b, VF{}));
      store(m2 + p, select(c > threshold, c, VF{}));
      store(m3 + p, select(d > threshold, d, VF{}));
    }
    for (; p < map; ++p) {
      const float threshold = (((m0[p] + m1[p]) + m2[p]) + m3[p]) / 4.0f;
      m0[p] = m0[p] > threshold ? m0[p] : 0.0f;
      m1[p] = m1[p] > threshold ? m1[p] : 0.0f;
      m2[p] = m2[p] > threshold ? m2[p] : 0.0f;
      m3[p] = m3[p] > threshold ? m3[p] : 0.0f;
    }
    for (int h = 0; h < heads; ++h) {  // the identity, as the reference adds it
      for (int i = 0; i < rows && i < cols; ++i) m[(h * rows + i) * cols + i] += 1.0f;
    }
    return;
  }
#endif
  ref::mask_adaptive(m, heads, rows, cols);
}

// Reference: for i, f: sum over j. Here, when features is 1, 2 or 4 vectors: 4 rows at a time,
// for j: for the rows: for the feature vectors (4 x kVecF independent vector sums); a column j
// whose four z are all exact zeros is skipped, and a zero z inside a column that is not skipped
// adds 0 * x = +-0 (both leave the sum's bits unchanged: reference.hpp, aggregate). Otherwise for i: for j with
// z != 0: for f.
namespace {
template <int kVecF>
void aggregate_rows4(const float* __restrict z, int rows, int len, const float* __restrict x, int x_row_stride,
                     float* __restrict y) {
  constexpr int kRows = 4;
  constexpr int kFeatures = kVecF * kLanes;
  for (int i0 = 0; i0 < rows; i0 += kRows) {
    const int ni = min_int(kRows, rows - i0);
    const float* zr[kRows];  // rows past the end repeat the last one; their sums are not stored
    for (int t = 0; t < kRows; ++t) zr[t] = z + (i0 + min_int(t, ni - 1)) * len;
    VF acc[kRows][kVecF] = {};
    for (int j = 0; j < len; ++j) {
      const float z0 = zr[0][j], z1 = zr[1][j], z2 = zr[2][j], z3 = zr[3][j];
      if (z0 == 0.0f && z1 == 0.0f && z2 == 0.0f && z3 == 0.0f) continue;
      const float* xj = x + j * x_row_stride;
      VF xv[kVecF];
      for (int v = 0; v < kVecF; ++v) xv[v] = load<VF>(xj + kLanes * v);
      const float zs[kRows] = {z0, z1, z2, z3};
      for (int t = 0; t < kRows; ++t) {
        const VF s = splat<VF>(zs[t]);
        for (int v = 0; v < kVecF; ++v) acc[t][v] = acc[t][v] + s * xv[v];
      }
    }
    for (int t = 0; t < ni; ++t) {
      for (int v = 0; v < kVecF; ++v) store(y + (i0 + t) * kFeatures + kLanes * v, acc[t][v]);
    }
  }
}

#if !defined(TRAJMICRO_FLOAT_SIMD)
// Scalar targets: 2 rows x 8 features of sums in registers (the vector blocks' 4 rows x 8 or 16
// features spill), a column skipped when both z are exact zeros.
void aggregate_rows2_scalar(const float* __restrict z, int rows, int len, const float* __restrict x, int x_row_stride,
                            int features, float* __restrict y) {
  constexpr int kF = 8;
  for (int i = 0; i < rows; i += 2) {
    const bool pair = i + 1 < rows;
    const float* z0 = z + i * len;
    const float* z1 = pair ? z0 + len : z0;  // a lone last row runs twice, stored once
    for (int f0 = 0; f0 < features; f0 += kF) {
      float acc0[kF] = {}, acc1[kF] = {};
      for (int j = 0; j < len; ++j) {
        const float a = z0[j], c = z1[j];
        if (a == 0.0f && c == 0.0f) continue;
        const float* xj = x + j * x_row_stride + f0;
        for (int f = 0; f < kF; ++f) {
          acc0[f] += a * xj[f];
          acc1[f] += c * xj[f];
        }
      }
      for (int f = 0; f < kF; ++f) {
        y[i * features + f0 + f] = acc0[f];
        if (pair) y[(i + 1) * features + f0 + f] = acc1[f];
      }
    }
  }
}
#endif
}  // namespace

void aggregate(const float* z, int rows, int len, const float* x, int x_row_stride, int features, float* y) {
#if !defined(TRAJMICRO_FLOAT_SIMD)
  if (features % 8 == 0) return aggregate_rows2_scalar(z, rows, len, x, x_row_stride, features, y);
#endif
  if (features == kLanes) return aggregate_rows4<1>(z, rows, len, x, x_row_stride, y);
  if (features == 2 * kLanes) return aggregate_rows4<2>(z, rows, len, x, x_row_stride, y);
  if (features == 4 * kLanes) return aggregate_rows4<4>(z, rows, len, x, x_row_stride, y);
  for (int i = 0; i < rows; ++i) {
    float* __restrict acc = y + i * features;
    for (int f = 0; f < features; ++f) acc[f] = 0.0f;
    for (int j = 0; j < len; ++j) {
      const float zv = z[i * len + j];
      if (zv == 0.0f) continue;  // exact zero of the sparse mask: adds nothing (see reference.hpp)
      const float* __restrict xj = x + j * x_row_stride;
      for (int f = 0; f < features; ++f) acc[f] += zv * xj[f];
    }
  }
}

void conv3x3_prelu(const float* x, int in_channels, int height, int width, const float* w, const float* b,
                   int out_channels, float slope, bool residual, float* y) {
  if (width == 16 && in_channels * height <= kMaxPaddedRows) {
#if defined(TRAJMICRO_FLOAT_SIMD)
    conv3x3_prelu_rows16(x, in_channels, height, w, b, out_channels, slope, residual, y);
#else
    conv3x3_prelu_rows16_scalar(x, in_channels, height, w, b, out_channels, slope, residual, y);
#endif
  } else {
    conv3x3_prelu_any(x, in_channels, height, width, w, b, out_channels, slope, residual, y);
  }
}

}  // namespace trajmicro::kernels::fast

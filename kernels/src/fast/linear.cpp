// Hand-tuned Linear layers (fast.hpp): weights packed (in, out), blocks of outputs for several
// rows at a time, every sum in the reference's order.
#include "trajmicro/kernels/fast.hpp"

#include "../neon_blocks.hpp"
#include "../simd.hpp"
#if defined(TRAJMICRO_HELIUM)
#include "../helium/helium.hpp"
#endif

namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE {

using namespace ::trajmicro::kernels::simd;  // NOLINT: the vector helpers every fast kernel uses

// linear for out < 16 (the 5-number output head): the weights are first copied into rows padded
// to kVecOut vectors (zero lanes past out, whose sums are never stored), then 4 rows at a time:
// for k: for the rows: for the vectors, every sum in a register.
namespace {
// The sums of a linear block: acc[q][j] = sum over k ascending of xr[q][k] * w[k][kLanes j ..],
// w's rows w_stride apart. Loop order by lane count: with 4 lanes the rows' broadcasts first, then
// each weight vector feeds every row; with 8 the weight vectors first, then each row's broadcast
// feeds them all (the order that keeps both within the registers); on aarch64 the NEON blocks of
// neon_blocks.hpp.
template <int kRows, int kVec>
__attribute__((always_inline)) inline void linear_block_sums(const float* const (&xr)[kRows], int in,
                                                             const float* __restrict w, int w_stride,
                                                             VF (&acc)[kRows][kVec]) {
#if defined(TRAJMICRO_NEON_BLOCKS)
  if constexpr ((kVec == 4 || kVec == 2) && kRows % 2 == 0) {
    row_block_sums(xr, in, w, w_stride, acc);  // neon_blocks.hpp
    return;
  }
#endif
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
void linear_4xnarrow_vec(const float* __restrict x, int rows, int in, int x_row_stride, const float* __restrict w_io,
                         const float* __restrict b, int out, float* __restrict y) {
  constexpr int kWidth = kVecOut * kLanes;
#if defined(TRAJMICRO_NEON_BLOCKS)
  constexpr int kRows = kVecOut == 2 ? 8 : 4;  // 16 sums of aarch64's 32 registers
#else
  constexpr int kRows = 4;
#endif
  float w_padded[kMaxNarrowIn][kWidth];
  float b_padded[kWidth];
  static_assert(sizeof w_padded + sizeof b_padded + sizeof(float) * kWidth <= kLinearScratchBytes, "declared scratch");
  for (int k = 0; k < in; ++k) {
    for (int v = 0; v < kVecOut; ++v) store(&w_padded[k][kLanes * v], VF{});
    for (int o = 0; o < out; ++o) w_padded[k][o] = w_io[k * out + o];
  }
  for (int o = 0; o < kWidth; ++o) b_padded[o] = b != nullptr && o < out ? b[o] : 0.0f;
  for (int r = 0; r < rows; r += kRows) {
    const int count = min_int(kRows, rows - r);
    const float* xr[kRows];
    block_rows(x, r, count, x_row_stride, xr);
    VF acc[kRows][kVecOut] = {};
    linear_block_sums(xr, in, &w_padded[0][0], kWidth, acc);
    for (int q = 0; q < kRows; ++q) {
      if (q >= count) break;  // q to the constant kRows: acc indexed by constants stays in registers
      // The vectors that lie inside the row stored whole, the lanes of the next one up to out
      // copied (no store past the row: the next row, or the end of y, may still be input).
      float* yr = y + (r + q) * out;
      for (int v = 0; v < kVecOut; ++v) {
        const VF sum = b != nullptr ? acc[q][v] + load<VF>(b_padded + kLanes * v) : acc[q][v];
        if (kLanes * (v + 1) <= out) {
          store(yr + kLanes * v, sum);
        } else if (kLanes * v < out) {
          float last[kLanes];
          store(last, sum);
          for (int o = kLanes * v; o < out; ++o) yr[o] = last[o - kLanes * v];
        }
      }
    }
  }
}
}  // namespace

// Reference: for r, o: sum over k. Here, when out is a multiple of 16: blocks of 16 or 32 outputs
// for kRows rows at a time, so each packed weight vector feeds every row of the block; out < 16:
// linear_4xnarrow_vec; otherwise for r: for k: for o (outputs side by side).
// With SIMD, linear_prelu applies the PReLU as the wide blocks are stored (else a pass over y).
namespace {
// Rows [first, rows) and outputs [o_first, o_end) in blocks of kVec vectors of outputs for kRows
// rows at a time (o_end - o_first a multiple of kVec * kLanes).
template <bool kPrelu, int kRows, int kVec>
void linear_blocks(const float* x, int first, int rows, int in, int x_row_stride, const float* w_io, const float* b,
                   int out, int o_first, int o_end, float slope, float* y) {
  const VF slope_v = splat<VF>(slope);
  for (int o0 = o_first; o0 < o_end; o0 += kVec * kLanes) {
    for (int r = first; r < rows; r += kRows) {
      const int count = min_int(kRows, rows - r);
      const float* xr[kRows];
      block_rows(x, r, count, x_row_stride, xr);
      VF acc[kRows][kVec] = {};
      linear_block_sums(xr, in, w_io + o0, out, acc);
      // q runs to the constant kRows so that acc is indexed by constants and stays in registers
      // (with q < count, GCC kept it in memory, zeroed by a rep stos for every block).
      for (int q = 0; q < kRows; ++q) {
        if (q >= count) break;
        for (int j = 0; j < kVec; ++j) {
          const VF sum = b != nullptr ? acc[q][j] + load<VF>(b + o0 + kLanes * j) : acc[q][j];
          store(y + (r + q) * out + o0 + kLanes * j, kPrelu ? prelu_lanes(sum, slope_v) : sum);
        }
      }
    }
  }
}

// Rows in blocks of 6, the last rows % 6 in blocks of 4 (their padding rows cost less than 6's),
// each block kVec vectors wide. 8 lanes: 16 outputs (12 accumulators for 6 rows: each packed
// weight vector feeds 6 rows, so the loads no longer bound the sums). 16 lanes: 32 outputs where
// out allows (12 of AVX-512's 32 registers; with one 16-lane vector a block of 8 rows needed 9
// loads for 16 products, and UniEdge's 18 tokens made it 24 rows), the rest 16 at a time.
template <bool kPrelu, int kVec>
void linear_rows_6_then_4(const float* x, int rows, int in, int x_row_stride, const float* w_io, const float* b,
                          int out, int o_first, int o_end, float slope, float* y) {
  const int wide = rows - rows % 6;
  if (wide > 0) linear_blocks<kPrelu, 6, kVec>(x, 0, wide, in, x_row_stride, w_io, b, out, o_first, o_end, slope, y);
  linear_blocks<kPrelu, 4, kVec>(x, wide, rows, in, x_row_stride, w_io, b, out, o_first, o_end, slope, y);
}

// With 4 lanes blocks of 2 rows by 16 outputs (8 accumulators, all that 16 vector registers allow;
// 4 rows, 16 accumulators, with aarch64's 32: 0.29 instead of 0.34 instructions per FLOP in the
// inner loop). With 16
// lanes a row count that 8 divides (Multiclass-SGCN's 8 time steps, n = 8, 16, ..) goes in blocks of
// 8 rows x 32 outputs (16 accumulators), with no padding rows.
template <bool kPrelu>
void linear_x16_vec(const float* x, int rows, int in, int x_row_stride, const float* w_io, const float* b, int out,
                    float slope, float* y) {
  if (out % 16 == 0) {
    if constexpr (kLanes == 4 && kVectorRegisters >= 32) {
      const int wide = rows - rows % 4;  // the last rows % 4 by 2-row blocks: fewer padding rows
      if (wide > 0) linear_blocks<kPrelu, 4, 4>(x, 0, wide, in, x_row_stride, w_io, b, out, 0, out, slope, y);
      linear_blocks<kPrelu, 2, 4>(x, wide, rows, in, x_row_stride, w_io, b, out, 0, out, slope, y);
    } else if constexpr (kLanes == 4) {
      linear_blocks<kPrelu, 2, 4>(x, 0, rows, in, x_row_stride, w_io, b, out, 0, out, slope, y);
    } else if constexpr (kLanes == 8) {
      linear_rows_6_then_4<kPrelu, 2>(x, rows, in, x_row_stride, w_io, b, out, 0, out, slope, y);
    } else {
      const int wide_out = out - out % 32;
      if (wide_out > 0 && rows % 8 == 0) {
        linear_blocks<kPrelu, 8, 2>(x, 0, rows, in, x_row_stride, w_io, b, out, 0, wide_out, slope, y);
      } else if (wide_out > 0) {
        linear_rows_6_then_4<kPrelu, 2>(x, rows, in, x_row_stride, w_io, b, out, 0, wide_out, slope, y);
      }
      if (wide_out < out)
        linear_rows_6_then_4<kPrelu, 1>(x, rows, in, x_row_stride, w_io, b, out, wide_out, out, slope, y);
    }
    return;
  }
  if (kPrelu) {
    linear(x, rows, in, x_row_stride, w_io, b, out, y);
    for (int i = 0; i < rows * out; ++i) y[i] = prelu(y[i], slope);
    return;
  }
  if (kNarrowPath && out < 16 && in <= kMaxNarrowIn) {
    if constexpr (kLanes >= 16) {
      return linear_4xnarrow_vec<1>(x, rows, in, x_row_stride, w_io, b, out, y);
    } else {
      if (out <= kLanes) return linear_4xnarrow_vec<1>(x, rows, in, x_row_stride, w_io, b, out, y);
      if (out <= 2 * kLanes) return linear_4xnarrow_vec<2>(x, rows, in, x_row_stride, w_io, b, out, y);
      return linear_4xnarrow_vec<4>(x, rows, in, x_row_stride, w_io, b, out, y);  // 4 lanes, out 9..15
    }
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
void linear_2x8_scalar(const float* __restrict x, int rows, int in, int x_row_stride, const float* __restrict w_io,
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
        float wk[kOut];
        load8(w_io + k * out + o0, wk);
        for (int o = 0; o < kOut; ++o) {
          acc0[o] = add_product(acc0[o], a, wk[o]);
          acc1[o] = add_product(acc1[o], c, wk[o]);
        }
      }
      for (int o = 0; o < kOut; ++o) {
        y[r * out + o0 + o] = b != nullptr ? acc0[o] + b[o0 + o] : acc0[o];
        if (pair) y[(r + 1) * out + o0 + o] = b != nullptr ? acc1[o] + b[o0 + o] : acc1[o];
      }
    }
  }
}

// Scalar targets, out = kOut < 8 (the output heads' 5 numbers): 4 rows x kOut sums in registers,
// each row of weights loaded once for the 4 rows.
template <int kOut>
void linear_4xnarrow_scalar(const float* __restrict x, int rows, int in, int x_row_stride, const float* __restrict w_io,
                            const float* __restrict b, float* __restrict y) {
  constexpr int kRows = 4;
  for (int r = 0; r < rows; r += kRows) {
    const int count = min_int(kRows, rows - r);
    const float* xr[kRows];
    block_rows(x, r, count, x_row_stride, xr);
    float acc[kRows][kOut] = {};
    for (int k = 0; k < in; ++k) {
      float wk[kOut];
      for (int o = 0; o < kOut; ++o) wk[o] = w_io[k * kOut + o];
      for (int q = 0; q < kRows; ++q) {
        const float xv = xr[q][k];
        for (int o = 0; o < kOut; ++o) acc[q][o] = add_product(acc[q][o], xv, wk[o]);
      }
    }
    for (int q = 0; q < count; ++q) {
      for (int o = 0; o < kOut; ++o) y[(r + q) * kOut + o] = b != nullptr ? acc[q][o] + b[o] : acc[q][o];
    }
  }
}
}  // namespace
#endif

namespace {
void linear_without_helium(const float* x, int rows, int in, int x_row_stride, const float* w_io, const float* b,
                           int out, float* y) {
#if !defined(TRAJMICRO_FLOAT_SIMD)
  if (out % 8 == 0) return linear_2x8_scalar(x, rows, in, x_row_stride, w_io, b, out, y);
  if (out == 5) return linear_4xnarrow_scalar<5>(x, rows, in, x_row_stride, w_io, b, y);
#endif
  linear_x16_vec<false>(x, rows, in, x_row_stride, w_io, b, out, 0.0f, y);
}

#if defined(TRAJMICRO_HELIUM)
// Helium for out < 16 that 4 does not divide (the output head's 5 numbers), which helium::linear
// declines: the weights and bias padded with zero columns to a multiple of 4 (those sums are never
// stored), kChunk rows at a time into a padded block whose first out columns are then copied. A
// chunk that Helium flushed goes through the scalar code.
constexpr int kNarrowHeliumChunk = 16;
void linear_narrow_helium(const float* x, int rows, int in, int x_row_stride, const float* w_io, const float* b,
                          int out, float* y) {
  const int padded = (out + 3) / 4 * 4;
  float w_padded[kMaxNarrowIn * 16], b_padded[16], block[kNarrowHeliumChunk * 16];
  static_assert(sizeof w_padded + sizeof b_padded + sizeof block <= kLinearScratchBytes, "declared scratch");
  // Integer moves (helium.hpp's copy_rows and zero): GCC made the element loops memset and a
  // memcpy call per row.
  helium::zero(w_padded, in * padded);
  helium::copy_rows(w_io, in, out, out, w_padded, padded);
  for (int o = 0; o < padded; ++o) b_padded[o] = b != nullptr && o < out ? b[o] : 0.0f;
  for (int r0 = 0; r0 < rows; r0 += kNarrowHeliumChunk) {
    const int count = min_int(kNarrowHeliumChunk, rows - r0);
    const float* xc = x + r0 * x_row_stride;
    float* yc = y + r0 * out;
    if (!helium::linear(xc, count, in, x_row_stride, w_padded, b != nullptr ? b_padded : nullptr, padded, block)) {
      linear_without_helium(xc, count, in, x_row_stride, w_io, b, out, yc);
      continue;
    }
    helium::copy_rows(block, count, out, padded, yc, out);
  }
}
#endif
}  // namespace

void linear(const float* x, int rows, int in, int x_row_stride, const float* w_io, const float* b, int out, float* y) {
#if defined(TRAJMICRO_HELIUM)
  // False when Helium declined the shape or flushed a subnormal: then the scalar code below.
  if (helium::linear(x, rows, in, x_row_stride, w_io, b, out, y)) return;
  if (out % 4 != 0 && out < 16 && in <= kMaxNarrowIn)
    return linear_narrow_helium(x, rows, in, x_row_stride, w_io, b, out, y);
#endif
  linear_without_helium(x, rows, in, x_row_stride, w_io, b, out, y);
}

void linear_prelu(const float* x, int rows, int in, const float* w_io, const float* b, int out, float slope, float* y) {
#if defined(TRAJMICRO_FLOAT_SIMD)
  linear_x16_vec<true>(x, rows, in, in, w_io, b, out, slope, y);
#else  // one copy of the block code on scalar targets (flash), the PReLU as a pass
#if defined(TRAJMICRO_HELIUM)
  // False when Helium declined the shape or slope or flushed a subnormal: then the code below.
  if (helium::linear_prelu(x, rows, in, w_io, b, out, slope, y)) return;
#endif
  linear(x, rows, in, in, w_io, b, out, y);
  int i = 0;
#if defined(TRAJMICRO_HELIUM)
  i = helium::prelu_in_place(y, rows * out, slope);  // up to a flushed block (helium.hpp)
#endif
  for (; i < rows * out; ++i) y[i] = prelu(y[i], slope);
#endif
}

// Rows are copied aside kInPlaceRows at a time, then the out-of-place kernel writes them back.
void linear_in_place(float* x, int rows, int width, const float* w_io, const float* b) {
  float block[kInPlaceRows * ref::kMaxInPlaceWidth];
  static_assert(sizeof block == kLinearInPlaceScratchBytes, "fast.hpp declares this block");
  for (int r0 = 0; r0 < rows; r0 += kInPlaceRows) {
    const int count = min_int(kInPlaceRows, rows - r0);
    for (int i = 0; i < count * width; ++i) block[i] = x[r0 * width + i];
    linear(block, count, width, width, w_io, b, width, x + r0 * width);
  }
}

#define TRAJMICRO_NAME_OF(ns) #ns
#define TRAJMICRO_NAME(ns) TRAJMICRO_NAME_OF(ns)
const char* variant_name() { return TRAJMICRO_NAME(TRAJMICRO_FAST_NAMESPACE) "__" TRAJMICRO_VARIANT_ISA; }

}  // namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE

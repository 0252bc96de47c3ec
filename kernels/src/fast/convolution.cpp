// Hand-tuned convolutions (fast.hpp): the TCN's 3x3 (rows of 16, any width), the 1x1 and the
// fusion channel, the interaction mask's asymmetric convolution. Every loop nest is the
// reference's with the reduction loop moved outside the loop over independent outputs, so no
// sum's order changes; the comments name the reference loop each one reorders.
#include "trajmicro/kernels/fast.hpp"

#include "../simd.hpp"
#if defined(TRAJMICRO_HELIUM)
#include "../helium/helium.hpp"
#endif

namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE {

using namespace ::trajmicro::kernels::simd;  // NOLINT: the vector helpers every fast kernel uses

namespace {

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
// v = the run at p: its first 8 floats with one load8 (VLDM), the rest one by one.
template <int kLength>
inline void load_run(const float* __restrict p, float (&v)[kLength]) {
  int i = 0;
  if (kLength >= 8) {
    float first[8];
    load8(p, first);
    for (; i < 8; ++i) v[i] = first[i];
  }
  for (; i < kLength; ++i) v[i] = p[i];
}

#if defined(TRAJMICRO_16_LANES)
// With 16 lanes a row of 16 is one vector: conv3x3_prelu_w16_vec's block would be 12 channels x 1
// vector, a broadcast weight for every product, and its loads bound it. Here 2 output rows x 6
// channels, so each broadcast feeds both rows (tried: 2 x 12 and 4 x 6 spill or run out of address
// registers, and the taps as shifted rows instead of the padded copy; all slower; one template
// for this and conv3x3_prelu_w16_vec cost aarch64 4% more instructions there). A row above or
// below the image is read from a zero row: that tap adds w * 0 = +-0, which leaves the sum
// unchanged, as the zero columns do; an odd height's last block computes its second row on zeros
// and does not store it.
void conv3x3_prelu_w16_row_pairs(const float* __restrict x, int in_channels, int height, const float* __restrict w,
                                 const float* __restrict b, int out_channels, float slope, bool residual,
                                 float* __restrict y) {
  constexpr int kW = kTcnWidth;
  constexpr int kBlock = 6;
  constexpr int kRowsOut = 2;
  alignas(64) static constexpr float kZeroPaddedRow[kW + 2] = {};
  const int plane = height * kW;
  float padded[kMaxPaddedRows][kW + 2];
  static_assert(sizeof padded <= kConv3x3PreluScratchBytes, "declared scratch");
  pad_rows16(x, in_channels * height, padded);
  const VF slope_v = splat<VF>(slope);
  for (int co = 0; co < out_channels; co += kBlock) {
    const int count = min_int(kBlock, out_channels - co);
    const float* wc[kBlock];
    for (int k = 0; k < kBlock; ++k) wc[k] = w + (co + min_int(k, count - 1)) * in_channels * 9;
    for (int r = 0; r < height; r += kRowsOut) {
      VF acc[kRowsOut][kBlock] = {};
      for (int ci = 0; ci < in_channels; ++ci) {
        const float* rows[kRowsOut + 2];  // input rows r - 1 .. r + kRowsOut
        for (int q = 0; q < kRowsOut + 2; ++q) {
          const int rr = r + q - 1;
          rows[q] = rr >= 0 && rr < height ? padded[ci * height + rr] : kZeroPaddedRow;
        }
        for (int kr = 0; kr < 3; ++kr) {
          const int tap = (ci * 3 + kr) * 3;
          for (int kc = 0; kc < 3; ++kc) {
            VF xv[kRowsOut];
            for (int q = 0; q < kRowsOut; ++q) xv[q] = load<VF>(rows[kr + q] + kc);
            for (int k = 0; k < kBlock; ++k) {
              const VF s = splat<VF>(wc[k][tap + kc]);
              for (int q = 0; q < kRowsOut; ++q) acc[q][k] = acc[q][k] + s * xv[q];
            }
          }
        }
      }
      const int out_rows = min_int(kRowsOut, height - r);
      for (int q = 0; q < out_rows; ++q) {
        for (int k = 0; k < count; ++k) {
          const int channel = co + k;
          const int at = channel * plane + (r + q) * kW;
          const VF v = prelu_lanes(acc[q][k] + splat<VF>(b[channel]), slope_v);
          store(y + at, residual ? v + load<VF>(x + at) : v);
        }
      }
    }
  }
}
#elif defined(TRAJMICRO_FLOAT_SIMD) && !defined(__aarch64__)
void conv3x3_prelu_w16_vec(const float* __restrict x, int in_channels, int height, const float* __restrict w,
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

#elif defined(TRAJMICRO_FLOAT_SIMD)
// aarch64 has 32 vector registers: blocks of 4 output channels x the row's 16 columns, 16 sums in
// registers. Each (ci, kr) loads each channel's 3 weights as one vector and multiplies by lane
// (FMUL by element), then adds (FADD): the product rounded, then the sum, in the reference's order.
// 112 instructions per 384 FLOP where conv3x3_prelu_w16_vec's 3-channel block takes 93 per 288 and
// GCC 12 spills it (it hoists a tap's products above their sums). One tap is an asm statement so
// that each product is added as soon as it exists.
template <int kColumn, int kLane>
inline void conv3x3_tap_neon(const float* row, VF w0, VF w1, VF w2, VF w3, VF (&a)[4][4]) {
  VF x0, x1, x2, x3, p0, p1;
// clang-format off
#define TRAJMICRO_NEON_PRODUCTS(w, k)                   \
  "fmul %[p0].4s, %[x0].4s, %[" w "].s[%c[lane]]\n\t"   \
  "fmul %[p1].4s, %[x1].4s, %[" w "].s[%c[lane]]\n\t"   \
  "fadd %[a" #k "0].4s, %[a" #k "0].4s, %[p0].4s\n\t"   \
  "fadd %[a" #k "1].4s, %[a" #k "1].4s, %[p1].4s\n\t"   \
  "fmul %[p0].4s, %[x2].4s, %[" w "].s[%c[lane]]\n\t"   \
  "fmul %[p1].4s, %[x3].4s, %[" w "].s[%c[lane]]\n\t"   \
  "fadd %[a" #k "2].4s, %[a" #k "2].4s, %[p0].4s\n\t"   \
  "fadd %[a" #k "3].4s, %[a" #k "3].4s, %[p1].4s\n\t"
  // Two statements (channels 0-1, then 2-3): one would need more than asm's 30 operands.
  __asm__(
      "ldur %q[x0], [%[row], #%c[o]]\n\t"
      "ldur %q[x1], [%[row], #%c[o] + 16]\n\t"
      "ldur %q[x2], [%[row], #%c[o] + 32]\n\t"
      "ldur %q[x3], [%[row], #%c[o] + 48]\n\t"
      TRAJMICRO_NEON_PRODUCTS("wa", 0)
      TRAJMICRO_NEON_PRODUCTS("wb", 1)
      // clang-format on
      : [a00] "+w"(a[0][0]), [a01] "+w"(a[0][1]), [a02] "+w"(a[0][2]), [a03] "+w"(a[0][3]), [a10] "+w"(a[1][0]),
        [a11] "+w"(a[1][1]), [a12] "+w"(a[1][2]), [a13] "+w"(a[1][3]), [x0] "=&w"(x0), [x1] "=&w"(x1), [x2] "=&w"(x2),
        [x3] "=&w"(x3), [p0] "=&w"(p0), [p1] "=&w"(p1)
      : [row] "r"(row), [wa] "w"(w0), [wb] "w"(w1), [lane] "n"(kLane), [o] "n"(kColumn * 4)
      : "memory");
  __asm__(TRAJMICRO_NEON_PRODUCTS("wa", 0) TRAJMICRO_NEON_PRODUCTS("wb", 1)
          : [a00] "+w"(a[2][0]), [a01] "+w"(a[2][1]), [a02] "+w"(a[2][2]), [a03] "+w"(a[2][3]), [a10] "+w"(a[3][0]),
            [a11] "+w"(a[3][1]), [a12] "+w"(a[3][2]), [a13] "+w"(a[3][3]), [p0] "=&w"(p0), [p1] "=&w"(p1)
          : [x0] "w"(x0), [x1] "w"(x1), [x2] "w"(x2), [x3] "w"(x3), [wa] "w"(w2), [wb] "w"(w3), [lane] "n"(kLane));
#undef TRAJMICRO_NEON_PRODUCTS
}

// Kernel row kKr of input channel ci for the block's 4 channels (their weights at wc[k]): the
// three taps kc, the weights loaded from tap 0 (lanes 0-2) or, for the last kernel row, from one
// float before it (lanes 1-3), so that no load reads past a channel's last weight.
template <int kKr>
inline void conv3x3_kernel_row_neon(const float* row, const float* const (&wc)[4], int ci, VF (&a)[4][4]) {
  constexpr int kFirst = kKr == 2 ? -1 : 0;
  const int at = (ci * 3 + kKr) * 3 + kFirst;
  const VF w0 = load<VF>(wc[0] + at), w1 = load<VF>(wc[1] + at), w2 = load<VF>(wc[2] + at), w3 = load<VF>(wc[3] + at);
  conv3x3_tap_neon<0, -kFirst>(row, w0, w1, w2, w3, a);
  conv3x3_tap_neon<1, 1 - kFirst>(row, w0, w1, w2, w3, a);
  conv3x3_tap_neon<2, 2 - kFirst>(row, w0, w1, w2, w3, a);
}

// Output row r of the block, kernel rows kKrFirst..kKrEnd - 1 (the others lie outside the image).
template <int kKrFirst, int kKrEnd>
inline void conv3x3_row_neon(const float (*padded)[kTcnWidth + 2], int in_channels, int height, int r,
                             const float* const (&wc)[4], VF (&a)[4][4]) {
  for (int ci = 0; ci < in_channels; ++ci) {
    const float(*rows)[kTcnWidth + 2] = padded + ci * height + r - 1;
    if constexpr (kKrFirst == 0) conv3x3_kernel_row_neon<0>(rows[0], wc, ci, a);
    conv3x3_kernel_row_neon<1>(rows[1], wc, ci, a);
    if constexpr (kKrEnd == 3) conv3x3_kernel_row_neon<2>(rows[2], wc, ci, a);
  }
}

void conv3x3_prelu_w16_neon(const float* __restrict x, int in_channels, int height, const float* __restrict w,
                            const float* __restrict b, int out_channels, float slope, bool residual,
                            float* __restrict y) {
  static_assert(kLanes == 4 && kTcnWidth == 16, "a block row is 4 vectors");
  constexpr int kW = kTcnWidth;
  constexpr int kBlock = 4;
  const int plane = height * kW;
  float padded[kMaxPaddedRows][kW + 2];
  static_assert(sizeof padded <= kConv3x3PreluScratchBytes, "declared scratch");
  pad_rows16(x, in_channels * height, padded);
  const VF slope_v = splat<VF>(slope);
  for (int co = 0; co < out_channels; co += kBlock) {
    const int count = min_int(kBlock, out_channels - co);
    const float* wc[kBlock];  // the last channel repeated when fewer than 4 are left
    for (int k = 0; k < kBlock; ++k) wc[k] = w + (co + min_int(k, count - 1)) * in_channels * 9;
    for (int r = 0; r < height; ++r) {
      VF a[kBlock][4] = {};
      if (r == 0) {
        conv3x3_row_neon<1, 3>(padded, in_channels, height, r, wc, a);
      } else if (r == height - 1) {
        conv3x3_row_neon<0, 2>(padded, in_channels, height, r, wc, a);
      } else {
        conv3x3_row_neon<0, 3>(padded, in_channels, height, r, wc, a);
      }
      // Constant indices only: an access to `a` by a variable index would keep all 16 sums in
      // memory, loaded and stored around every tap.
      const auto finish = [&](int k, VF s0, VF s1, VF s2, VF s3) {
        const int channel = co + k;
        float* out = y + channel * plane + r * kW;
        const float* skip = x + channel * plane + r * kW;
        const VF bias = splat<VF>(b[channel]);
        const VF sums[4] = {s0, s1, s2, s3};
        for (int j = 0; j < 4; ++j) {
          const VF v = prelu_lanes(sums[j] + bias, slope_v);
          store(out + kLanes * j, residual ? v + load<VF>(skip + kLanes * j) : v);
        }
      };
      finish(0, a[0][0], a[0][1], a[0][2], a[0][3]);
      if (count > 1) finish(1, a[1][0], a[1][1], a[1][2], a[1][3]);
      if (count > 2) finish(2, a[2][0], a[2][1], a[2][2], a[2][3]);
      if (count > 3) finish(3, a[3][0], a[3][1], a[3][2], a[3][3]);
    }
  }
}

#else
// Scalar targets (32 single-precision registers, no float SIMD): the vector blocks above need 48
// accumulator floats and spill; here 2 output channels x 8 columns of sums stay in registers, and
// the 10 inputs a row of 8 columns needs are loaded once per (ci, kr) for all three column taps
// of both channels. Same zero-bordered rows, same sum order (ci, kr, kc).
void conv3x3_prelu_w16_scalar(const float* __restrict x, int in_channels, int height, const float* __restrict w,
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
            load_run(row, xv);
            const int tap = (ci * 3 + kr) * 3;
            const float a0 = w0[tap], a1 = w0[tap + 1], a2 = w0[tap + 2];
            const float c0w = w1[tap], c1 = w1[tap + 1], c2 = w1[tap + 2];
            // The three column taps of each sum in order inside one loop over the columns: so
            // written, GCC keeps the sums in registers beside the VLDM's pinned inputs.
            for (int j = 0; j < kCols; ++j) {
              acc0[j] = add_product(acc0[j], a0, xv[j]);
              acc1[j] = add_product(acc1[j], c0w, xv[j]);
              acc0[j] = add_product(acc0[j], a1, xv[j + 1]);
              acc1[j] = add_product(acc1[j], c1, xv[j + 1]);
              acc0[j] = add_product(acc0[j], a2, xv[j + 2]);
              acc1[j] = add_product(acc1[j], c2, xv[j + 2]);
            }
          }
        }
        // Each channel's sums by name: a pointer choosing between the two arrays would keep
        // them in memory through the loop above.
        const float b0 = b[co];
        float* out = y + co * plane + r * kW + c0;
        const float* skip = x + co * plane + r * kW + c0;
        for (int j = 0; j < kCols; ++j) {
          const float v = prelu(acc0[j] + b0, slope);
          out[j] = residual ? v + skip[j] : v;
        }
        if (count == 2) {
          const float b1 = b[co + 1];
          for (int j = 0; j < kCols; ++j) {
            const float v = prelu(acc1[j] + b1, slope);
            out[plane + j] = residual ? v + skip[plane + j] : v;
          }
        }
      }
    }
  }
}
#endif

// Any width: the reference's loop nest with the columns innermost and the border taps skipped.
void conv3x3_prelu_any_scalar(const float* __restrict x, int in_channels, int height, int width,
                              const float* __restrict w, const float* __restrict b, int out_channels, float slope,
                              bool residual, float* __restrict y) {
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
#else
#if defined(TRAJMICRO_HELIUM)
  // Helium stops at the first block that flushed a subnormal: the scalar code below does the rest.
  p0 = helium::fusion_channel(x, channels, x_channel_stride, plane, w, b, slope, c, y);
#endif
  // Scalar targets: blocks of 16 positions, their sums in registers, each channel's run loaded 8
  // at a time (load8) and multiply-accumulated (add_product).
  constexpr int kBlock = 16;
  for (; p0 + kBlock <= plane; p0 += kBlock) {
    float lo[8] = {}, hi[8] = {};  // positions 0-7 and 8-15 of the block (two arrays stay in registers)
    for (int ci = 0; ci < channels; ++ci) {
      const float wv = wc[ci];
      float xs[8];
      load8(x + ci * x_channel_stride + p0, xs);
      for (int j = 0; j < 8; ++j) lo[j] = add_product(lo[j], wv, xs[j]);
      load8(x + ci * x_channel_stride + p0 + 8, xs);
      for (int j = 0; j < 8; ++j) hi[j] = add_product(hi[j], wv, xs[j]);
    }
    const float bias = b[c];  // once: y's stores could alias b
    for (int j = 0; j < 8; ++j) {
      y[p0 + j] = prelu(lo[j] + bias, slope) + own[p0 + j];
      y[p0 + 8 + j] = prelu(hi[j] + bias, slope) + own[p0 + 8 + j];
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
// the sum unchanged like the TCN's (see conv3x3_prelu_w16_vec).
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

#if defined(TRAJMICRO_16_LANES)
// [edge lane, cur lanes 0..L-2] and [cur lanes 1..L-1, edge lane]: a row's first and last
// column with a zero beside them, by one permute.
typedef int V8i __attribute__((vector_size(32)));
inline V16 shifted_in_left(V16 edge, V16 cur) {
#if defined(__clang__)
  return __builtin_shufflevector(edge, cur, 0, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30);
#else
  return __builtin_shuffle(edge, cur, VFi{0, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30});
#endif
}
inline V16 shifted_in_right(V16 cur, V16 edge) {
#if defined(__clang__)
  return __builtin_shufflevector(cur, edge, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16);
#else
  return __builtin_shuffle(cur, edge, VFi{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16});
#endif
}
inline V8 shifted_in_left(V8 edge, V8 cur) {
#if defined(__clang__)
  return __builtin_shufflevector(edge, cur, 0, 8, 9, 10, 11, 12, 13, 14);
#else
  return __builtin_shuffle(edge, cur, V8i{0, 8, 9, 10, 11, 12, 13, 14});
#endif
}
inline V8 shifted_in_right(V8 cur, V8 edge) {
#if defined(__clang__)
  return __builtin_shufflevector(cur, edge, 1, 2, 3, 4, 5, 6, 7, 8);
#else
  return __builtin_shuffle(cur, edge, V8i{1, 2, 3, 4, 5, 6, 7, 8});
#endif
}

// asymmetric_conv_block for the 16-lane build, kVec vectors of V x all 4 output channels (with
// V16 and kVec 2, 16 accumulators of AVX-512's 32 registers), the 1x3 taps' inputs read from the
// image itself instead of a strip (whose stores the block's first loads wait on): columns
// c0 - 1 + k .. are an unaligned load inside the row, except the left tap of the row's first
// column and the right tap of its last, which take a zero (kAtLeft, kAtRight). The same inputs as
// the strip's, so the same sums.
template <typename V, int kVec, bool kAtLeft, bool kAtRight>
inline void asymmetric_conv_block_direct(const float* __restrict x, int height, int width, int r, int c0,
                                         const float* __restrict w31, const float* __restrict w13,
                                         const float* __restrict b13, float slope, float* __restrict y) {
  constexpr int kC = kMaskChannels;
  constexpr int kL = static_cast<int>(sizeof(V) / sizeof(float));
  const int plane = height * width;
  const float* taps[kC][3];  // rows r - 1, r, r + 1 from column c0 (or the zero row)
  for (int ci = 0; ci < kC; ++ci) {
    for (int kr = 0; kr < 3; ++kr) {
      const int rr = r + kr - 1;
      taps[ci][kr] = rr >= 0 && rr < height ? x + ci * plane + rr * width + c0 : kZeroRow;
    }
  }
  V h[kC][kVec] = {}, v[kC][kVec] = {};
  for (int ci = 0; ci < kC; ++ci) {
    const float* row = taps[ci][1];
    for (int k = 0; k < 3; ++k) {  // the k-th 1x3 tap and the k-th 3x1 tap of every sum
      V across[kVec], down[kVec];
      for (int j = 0; j < kVec; ++j) {
        if (kAtLeft && k == 0 && j == 0) {
          across[j] = shifted_in_left(V{}, load<V>(row));
        } else if (kAtRight && k == 2 && j == kVec - 1) {
          across[j] = shifted_in_right(load<V>(row + kL * j), V{});
        } else {
          across[j] = load<V>(row + kL * j + k - 1);
        }
        down[j] = load<V>(taps[ci][k] + kL * j);
      }
      for (int co = 0; co < kC; ++co) {
        const V s13 = splat<V>(w13[(co * kC + ci) * 3 + k]);
        for (int j = 0; j < kVec; ++j) h[co][j] = h[co][j] + s13 * across[j];
        const V s31 = splat<V>(w31[(co * kC + ci) * 3 + k]);
        for (int j = 0; j < kVec; ++j) v[co][j] = v[co][j] + s31 * down[j];
      }
    }
  }
  const V slope_v = splat<V>(slope);
  for (int co = 0; co < kC; ++co) {
    const V bias = splat<V>(b13[co]);
    const float* own = x + co * plane + r * width + c0;
    float* out = y + co * plane + r * width + c0;
    for (int j = 0; j < kVec; ++j) {
      store(out + kL * j, prelu_lanes((h[co][j] + bias) + v[co][j], slope_v) + load<V>(own + kL * j));
    }
  }
}

// The block of kVec vectors of V at c0, by where it lies in the row.
template <typename V, int kVec>
inline void asymmetric_conv_direct(const float* x, int height, int width, int r, int c0, const float* w31,
                                   const float* w13, const float* b13, float slope, float* y) {
  constexpr int kCols = kVec * static_cast<int>(sizeof(V) / sizeof(float));
  const bool at_left = c0 == 0, at_right = c0 + kCols == width;
  if (at_left && at_right) {
    asymmetric_conv_block_direct<V, kVec, true, true>(x, height, width, r, c0, w31, w13, b13, slope, y);
  } else if (at_left) {
    asymmetric_conv_block_direct<V, kVec, true, false>(x, height, width, r, c0, w31, w13, b13, slope, y);
  } else if (at_right) {
    asymmetric_conv_block_direct<V, kVec, false, true>(x, height, width, r, c0, w31, w13, b13, slope, y);
  } else {
    asymmetric_conv_block_direct<V, kVec, false, false>(x, height, width, r, c0, w31, w13, b13, slope, y);
  }
}
#endif

#if defined(TRAJMICRO_FLOAT_SIMD) && defined(__aarch64__) && !defined(TRAJMICRO_16_LANES)
// aarch64 (32 vector registers): blocks of all 4 output channels x 8 columns, the 16 sums (8 of
// the 1x3 convolution, 8 of the 3x1) in registers, so each input vector is loaded once for 4
// channels (asymmetric_conv_block's 16-register blocks reload it per channel or per pair). The
// weights are first regrouped so that one vector holds one tap's weight for the 4 output channels,
// in the order the taps are taken; each product is FMUL by element, then FADD, and one asm
// statement per tap adds each product as soon as it exists: GCC 12 spills these blocks when they
// are written with vector types. The 1x3 taps read the image row itself, columns c0 - 1 + k ..;
// the row's first and last column take a zero beside them by EXT.
#define TRAJMICRO_NEON_INLINE __attribute__((always_inline)) inline  // the sums stay in registers

// Per input channel: the 1x3 kernel's taps k = 0-2, then the 3x1 kernel's, each the weights of
// output channels 0-3.
constexpr int kNeonMaskWeights = kMaskChannels * 3 * 2 * kMaskChannels;
inline void regroup_mask_weights(const float* w31, const float* w13, float (&grouped)[kNeonMaskWeights]) {
  constexpr int kC = kMaskChannels;
  for (int ci = 0; ci < kC; ++ci) {
    for (int k = 0; k < 3; ++k) {
      for (int co = 0; co < kC; ++co) {
        grouped[((ci * 2 + 0) * 3 + k) * kC + co] = w13[(co * kC + ci) * 3 + k];
        grouped[((ci * 2 + 1) * 3 + k) * kC + co] = w31[(co * kC + ci) * 3 + k];
      }
    }
  }
}

// clang-format off
// One input channel's taps in two asm statements (with one statement per tap GCC moved the 16
// sums between registers from tap to tap): per tap, the next weight vector, the block's two
// input vectors, and for each output channel co two products added to its sums. The channel that
// starts the sums adds its first products to +0 (the reference's sums start at +0: a -0 product
// gives +0).
#define TRAJMICRO_NEON_MASK_PRODUCTS(s, co, addend0, addend1)   \
  "fmul %[p0].4s, %[x0].4s, %[w].s[" #co "]\n\t"                 \
  "fmul %[p1].4s, %[x1].4s, %[w].s[" #co "]\n\t"                 \
  "fadd %[" s #co "0].4s, %[" addend0 "].4s, %[p0].4s\n\t"       \
  "fadd %[" s #co "1].4s, %[" addend1 "].4s, %[p1].4s\n\t"
#define TRAJMICRO_NEON_MASK_ADD(s)                               \
  TRAJMICRO_NEON_MASK_PRODUCTS(s, 0, s "00", s "01")             \
  TRAJMICRO_NEON_MASK_PRODUCTS(s, 1, s "10", s "11")             \
  TRAJMICRO_NEON_MASK_PRODUCTS(s, 2, s "20", s "21")             \
  TRAJMICRO_NEON_MASK_PRODUCTS(s, 3, s "30", s "31")
#define TRAJMICRO_NEON_MASK_START(s)                             \
  TRAJMICRO_NEON_MASK_PRODUCTS(s, 0, "zero", "zero")             \
  TRAJMICRO_NEON_MASK_PRODUCTS(s, 1, "zero", "zero")             \
  TRAJMICRO_NEON_MASK_PRODUCTS(s, 2, "zero", "zero")             \
  TRAJMICRO_NEON_MASK_PRODUCTS(s, 3, "zero", "zero")
#define TRAJMICRO_NEON_MASK_WEIGHTS "ldr %q[w], [%[wp]], #16\n\t"
#define TRAJMICRO_NEON_MASK_ROW(p)                               \
  "ldr %q[x0], [%[" p "]]\n\t"                                   \
  "ldr %q[x1], [%[" p "], #16]\n\t"
// The 1x3 kernel's left tap (columns c0 - 1 ..) and right tap (c0 + 1 ..); at the row's first
// or last column a zero comes in by EXT instead of the column outside the row.
#define TRAJMICRO_NEON_MASK_LEFT_TAP                             \
  "ldur %q[x0], [%[row], #-4]\n\t"                               \
  "ldur %q[x1], [%[row], #12]\n\t"
#define TRAJMICRO_NEON_MASK_LEFT_TAP_AT_EDGE                     \
  "ldr %q[x0], [%[row]]\n\t"                                     \
  "ldur %q[x1], [%[row], #12]\n\t"                               \
  "ext %[x0].16b, %[zero].16b, %[x0].16b, #12\n\t"
#define TRAJMICRO_NEON_MASK_RIGHT_TAP                            \
  "ldur %q[x0], [%[row], #4]\n\t"                                \
  "ldur %q[x1], [%[row], #20]\n\t"
#define TRAJMICRO_NEON_MASK_RIGHT_TAP_AT_EDGE                    \
  "ldur %q[x0], [%[row], #4]\n\t"                                \
  "ldr %q[x1], [%[row], #16]\n\t"                                \
  "ext %[x1].16b, %[x1].16b, %[zero].16b, #4\n\t"
// The 1x3 kernel's taps of one channel (into h), then the 3x1 kernel's (into v): two statements,
// as one would need more than asm's 30 operands.
#define TRAJMICRO_NEON_MASK_ACROSS(left, right, first)                                   \
  TRAJMICRO_NEON_MASK_WEIGHTS left first("s")                                            \
  TRAJMICRO_NEON_MASK_WEIGHTS TRAJMICRO_NEON_MASK_ROW("row") TRAJMICRO_NEON_MASK_ADD("s") \
  TRAJMICRO_NEON_MASK_WEIGHTS right TRAJMICRO_NEON_MASK_ADD("s")
#define TRAJMICRO_NEON_MASK_DOWN(first)                                                   \
  TRAJMICRO_NEON_MASK_WEIGHTS TRAJMICRO_NEON_MASK_ROW("up") first("s")                    \
  TRAJMICRO_NEON_MASK_WEIGHTS TRAJMICRO_NEON_MASK_ROW("row") TRAJMICRO_NEON_MASK_ADD("s") \
  TRAJMICRO_NEON_MASK_WEIGHTS TRAJMICRO_NEON_MASK_ROW("down") TRAJMICRO_NEON_MASK_ADD("s")
#define TRAJMICRO_NEON_MASK_ASM(text, sum, sums)                                                                  \
  __asm__(text                                                                                                    \
          : [s00] sum(sums[0][0]), [s01] sum(sums[0][1]), [s10] sum(sums[1][0]), [s11] sum(sums[1][1]),           \
            [s20] sum(sums[2][0]), [s21] sum(sums[2][1]), [s30] sum(sums[3][0]), [s31] sum(sums[3][1]),           \
            [wp] "+r"(wp), [w] "=&w"(w), [x0] "=&w"(x0), [x1] "=&w"(x1), [p0] "=&w"(p0), [p1] "=&w"(p1)            \
          : [row] "r"(row), [up] "r"(up), [down] "r"(down), [zero] "w"(zero)                                      \
          : "memory")
#define TRAJMICRO_NEON_MASK_BY_START(left, right)                                                      \
  if constexpr (kStart) {                                                                              \
    TRAJMICRO_NEON_MASK_ASM(TRAJMICRO_NEON_MASK_ACROSS(left, right, TRAJMICRO_NEON_MASK_START), "=&w", h); \
    TRAJMICRO_NEON_MASK_ASM(TRAJMICRO_NEON_MASK_DOWN(TRAJMICRO_NEON_MASK_START), "=&w", v);             \
  } else {                                                                                             \
    TRAJMICRO_NEON_MASK_ASM(TRAJMICRO_NEON_MASK_ACROSS(left, right, TRAJMICRO_NEON_MASK_ADD), "+w", h);   \
    TRAJMICRO_NEON_MASK_ASM(TRAJMICRO_NEON_MASK_DOWN(TRAJMICRO_NEON_MASK_ADD), "+w", v);               \
  }
// clang-format on

// Input channel ci's 6 taps for the block: row is its row r from column c0, up and down the rows
// above and below (or the zero row), wp the next regrouped weights (then past this channel's).
// kStart: the channel that starts the sums.
template <bool kLeft, bool kRight, bool kStart>
TRAJMICRO_NEON_INLINE void asymmetric_channel_neon(const float* row, const float* up, const float* down,
                                                   const float*& wp, VF zero, VF (&h)[4][2], VF (&v)[4][2]) {
  VF w, x0, x1, p0, p1;
  if constexpr (kLeft && kRight) {
    TRAJMICRO_NEON_MASK_BY_START(TRAJMICRO_NEON_MASK_LEFT_TAP_AT_EDGE, TRAJMICRO_NEON_MASK_RIGHT_TAP_AT_EDGE)
  } else if constexpr (kLeft) {
    TRAJMICRO_NEON_MASK_BY_START(TRAJMICRO_NEON_MASK_LEFT_TAP_AT_EDGE, TRAJMICRO_NEON_MASK_RIGHT_TAP)
  } else if constexpr (kRight) {
    TRAJMICRO_NEON_MASK_BY_START(TRAJMICRO_NEON_MASK_LEFT_TAP, TRAJMICRO_NEON_MASK_RIGHT_TAP_AT_EDGE)
  } else {
    TRAJMICRO_NEON_MASK_BY_START(TRAJMICRO_NEON_MASK_LEFT_TAP, TRAJMICRO_NEON_MASK_RIGHT_TAP)
  }
}
#undef TRAJMICRO_NEON_MASK_BY_START
#undef TRAJMICRO_NEON_MASK_ASM
#undef TRAJMICRO_NEON_MASK_DOWN
#undef TRAJMICRO_NEON_MASK_ACROSS
#undef TRAJMICRO_NEON_MASK_RIGHT_TAP_AT_EDGE
#undef TRAJMICRO_NEON_MASK_RIGHT_TAP
#undef TRAJMICRO_NEON_MASK_LEFT_TAP_AT_EDGE
#undef TRAJMICRO_NEON_MASK_LEFT_TAP
#undef TRAJMICRO_NEON_MASK_ROW
#undef TRAJMICRO_NEON_MASK_WEIGHTS
#undef TRAJMICRO_NEON_MASK_START
#undef TRAJMICRO_NEON_MASK_ADD
#undef TRAJMICRO_NEON_MASK_PRODUCTS

// Output row r, columns [c0, c0 + 8), all 4 output channels: the sums in the reference's order
// (over (ci, kc) and over (ci, kr)), then prelu((c13 + b) + c31) + x as asymmetric_conv_block.
// A row outside the image is read from the zero row (see asymmetric_conv_block).
template <bool kLeft, bool kRight>
TRAJMICRO_NEON_INLINE void asymmetric_conv_block_neon(const float* __restrict x, int height, int width, int r, int c0,
                                                      const float (&grouped)[kNeonMaskWeights],
                                                      const float* __restrict b13, float slope, float* __restrict y) {
  constexpr int kC = kMaskChannels;
  const int plane = height * width;
  const bool has_up = r > 0, has_down = r + 1 < height;
  const float* wp = grouped;
  const VF zero{};
  VF h[4][2], v[4][2];
  const float* row = x + r * width + c0;
  // The first input channel starts the sums, the others add to them.
  asymmetric_channel_neon<kLeft, kRight, true>(row, has_up ? row - width : kZeroRow, has_down ? row + width : kZeroRow,
                                               wp, zero, h, v);
  for (int ci = 1; ci < kC; ++ci) {
    row += plane;
    asymmetric_channel_neon<kLeft, kRight, false>(row, has_up ? row - width : kZeroRow,
                                                  has_down ? row + width : kZeroRow, wp, zero, h, v);
  }
  const VF slope_v = splat<VF>(slope);
  // Constant indices only (see conv3x3_prelu_w16_neon).
  const auto finish = [&](int co, VF h0, VF h1, VF v0, VF v1) {
    const VF bias = splat<VF>(b13[co]);
    const float* own = x + co * plane + r * width + c0;
    float* out = y + co * plane + r * width + c0;
    store(out, prelu_lanes((h0 + bias) + v0, slope_v) + load<VF>(own));
    store(out + kLanes, prelu_lanes((h1 + bias) + v1, slope_v) + load<VF>(own + kLanes));
  };
  finish(0, h[0][0], h[0][1], v[0][0], v[0][1]);
  finish(1, h[1][0], h[1][1], v[1][0], v[1][1]);
  finish(2, h[2][0], h[2][1], v[2][0], v[2][1]);
  finish(3, h[3][0], h[3][1], v[3][0], v[3][1]);
}

// The block at c0, by where it lies in the row.
inline void asymmetric_conv_neon(const float* x, int height, int width, int r, int c0,
                                 const float (&grouped)[kNeonMaskWeights], const float* b13, float slope, float* y) {
  const bool at_left = c0 == 0, at_right = c0 + 8 == width;
  if (at_left && at_right) {
    asymmetric_conv_block_neon<true, true>(x, height, width, r, c0, grouped, b13, slope, y);
  } else if (at_left) {
    asymmetric_conv_block_neon<true, false>(x, height, width, r, c0, grouped, b13, slope, y);
  } else if (at_right) {
    asymmetric_conv_block_neon<false, true>(x, height, width, r, c0, grouped, b13, slope, y);
  } else {
    asymmetric_conv_block_neon<false, false>(x, height, width, r, c0, grouped, b13, slope, y);
  }
}
#undef TRAJMICRO_NEON_INLINE
#endif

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
#if defined(__aarch64__) && !defined(TRAJMICRO_16_LANES)
  float grouped[kNeonMaskWeights];
  if (width >= 8) regroup_mask_weights(w31, w13, grouped);
#endif
  for (int r = 0; r < height; ++r) {
    int c0 = 0;
#if defined(__aarch64__) && !defined(TRAJMICRO_16_LANES)
    for (; c0 + 8 <= width; c0 += 8) asymmetric_conv_neon(x, height, width, r, c0, grouped, b13, slope, y);
    for (; c0 + kLanes <= width; c0 += kLanes)
      asymmetric_conv_block<VF, 1, 4>(x, height, width, r, c0, w31, w13, b13, slope, y);
#else
    if constexpr (4 * kLanes <= kMaxBlockColumns) {  // not with 16 lanes: 2 x 16 columns, then 16
      for (; c0 + 4 * kLanes <= width; c0 += 4 * kLanes) {
        asymmetric_conv_block<VF, 4, 1>(x, height, width, r, c0, w31, w13, b13, slope, y);
      }
    }
#if defined(TRAJMICRO_16_LANES)
    for (; c0 + 2 * kLanes <= width; c0 += 2 * kLanes) {
      asymmetric_conv_direct<VF, 2>(x, height, width, r, c0, w31, w13, b13, slope, y);
    }
    for (; c0 + kLanes <= width; c0 += kLanes)
      asymmetric_conv_direct<VF, 1>(x, height, width, r, c0, w31, w13, b13, slope, y);
    if (c0 + 8 <= width) {
      asymmetric_conv_direct<V8, 1>(x, height, width, r, c0, w31, w13, b13, slope, y);
      c0 += 8;
    }
#else
    for (; c0 + 2 * kLanes <= width; c0 += 2 * kLanes) {
      asymmetric_conv_block<VF, 2, 2>(x, height, width, r, c0, w31, w13, b13, slope, y);
    }
    for (; c0 + kLanes <= width; c0 += kLanes)
      asymmetric_conv_block<VF, 1, 4>(x, height, width, r, c0, w31, w13, b13, slope, y);
#endif
#endif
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
      load_run(&padded[ci][c0], xv);
      const float* wc = w13 + (co * kC + ci) * 3;
      const float w0 = wc[0], w1 = wc[1], w2 = wc[2];
      for (int j = 0; j < kCols; ++j) {  // the three taps of each sum in order (see conv3x3's block)
        h[j] = add_product(h[j], w0, xv[j]);
        h[j] = add_product(h[j], w1, xv[j + 1]);
        h[j] = add_product(h[j], w2, xv[j + 2]);
      }
    }
    for (int ci = 0; ci < kC; ++ci) {
      for (int kr = 0; kr < 3; ++kr) {
        const int rr = r + kr - 1;
        if (rr < 0 || rr >= height) continue;
        const float wv = w31[(co * kC + ci) * 3 + kr];
        float row[kCols];
        load_run(x + ci * plane + rr * width + c0, row);
        for (int j = 0; j < kCols; ++j) v[j] = add_product(v[j], wv, row[j]);
      }
    }
    const float* own = x + co * plane + r * width + c0;
    float* out = y + co * plane + r * width + c0;
    const float bias = b13[co];
    for (int j = 0; j < kCols; ++j) out[j] = prelu((h[j] + bias) + v[j], slope) + own[j];
  }
}

#if defined(TRAJMICRO_VMLA)
alignas(8) constexpr float kZeroAccumulators[16] = {};

// dst[0..count) = src[0..count): 8 floats per VLDM/VSTM pair (the library's memcpy takes about 50
// instructions for a row of 16).
inline void copy_floats(float* __restrict dst, const float* __restrict src, int count) {
  int i = 0;
  for (; i + 8 <= count; i += 8) {
    __asm__ volatile("vldmia %[src], {s0-s7}\n\tvstmia %[dst], {s0-s7}"
                     :
                     : [src] "r"(src + i), [dst] "r"(dst + i)
                     : "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7", "memory");
  }
  for (; i < count; ++i) dst[i] = src[i];
}

// Cortex-M7: asymmetric_conv_columns<8> in assembly, for the 4 output channels of every block of 8
// columns of output row r; kernel rows kKrFirst..kKrEnd - 1 of the 3x1 taps (the others lie
// outside the image). GCC's code for the C++ block spends about as many instructions on moves
// between VLDM's register ranges, single loads and PReLU branches as on its VMLAs (1.08
// instructions per FLOP). Here the registers are fixed: s16-s23 the 1x3 sums, s24-s31 the 3x1 sums
// (both start from +0, loaded), s0-s9 a run of inputs, s10-s12 one input channel's three weights,
// s13 the slope, s14 the bias. Each product is a VMLA (product rounded, then the sum, as
// add_product), in the reference's order per sum; then (c13 + b) + c31, PReLU (a compare and a
// conditional VMUL: slope * v unless v > 0, NaN included) and the residual. One asm statement per
// output channel: it reads the inputs from `across` and `down` and moves them back; the weights,
// the bias and the output move on.
template <int kKrFirst, int kKrEnd>
__attribute__((noinline)) void asymmetric_conv_vmla_row(const float* __restrict x,
                                                        const float (*__restrict padded)[kMaxRowLength + 2], int height,
                                                        int width, int r, const float* __restrict w31,
                                                        const float* __restrict w13, const float* __restrict b13,
                                                        float slope, float* __restrict y) {
  static_assert(kMaskChannels == 4 && (kMaxRowLength + 2) * 4 == 1032, "the block's immediates");
  const int plane = height * width;
  const int near = width * 4;
  const int far = (plane - (kKrEnd - kKrFirst - 1) * width) * 4;
  const int plane_bytes = plane * 4;
  register float slope_in_s13 __asm__("s13") = slope;
  for (int c0 = 0; c0 + 8 <= width; c0 += 8) {
    const float* across = &padded[0][c0];
    const float* down = x + (r + kKrFirst - 1) * width + c0;
    const float* own = x + r * width + c0;
    float* out = y + r * width + c0;
    const float* weights13 = w13;
    const float* weights31 = w31;
    const float* bias = b13;
    for (int co = 0; co < kMaskChannels; ++co) {
      __asm__ volatile(
          ".macro trajmicro_down_tap weight, step\n\t"
          "vldmia %[down], {s0-s7}\n\t"
          "add %[down], %[down], \\step\n\t"
          "vmla.f32 s24, \\weight, s0\n\t vmla.f32 s25, \\weight, s1\n\t"
          "vmla.f32 s26, \\weight, s2\n\t vmla.f32 s27, \\weight, s3\n\t"
          "vmla.f32 s28, \\weight, s4\n\t vmla.f32 s29, \\weight, s5\n\t"
          "vmla.f32 s30, \\weight, s6\n\t vmla.f32 s31, \\weight, s7\n\t"
          ".endm\n\t"
          "vldmia %[zeros], {s16-s31}\n\t"
          ".rept 4\n\t"
          "vldmia %[across], {s0-s9}\n\t"
          "add %[across], %[across], #1032\n\t"
          "vldmia %[w13]!, {s10-s12}\n\t"
          "vmla.f32 s16, s10, s0\n\t vmla.f32 s16, s11, s1\n\t vmla.f32 s16, s12, s2\n\t"
          "vmla.f32 s17, s10, s1\n\t vmla.f32 s17, s11, s2\n\t vmla.f32 s17, s12, s3\n\t"
          "vmla.f32 s18, s10, s2\n\t vmla.f32 s18, s11, s3\n\t vmla.f32 s18, s12, s4\n\t"
          "vmla.f32 s19, s10, s3\n\t vmla.f32 s19, s11, s4\n\t vmla.f32 s19, s12, s5\n\t"
          "vmla.f32 s20, s10, s4\n\t vmla.f32 s20, s11, s5\n\t vmla.f32 s20, s12, s6\n\t"
          "vmla.f32 s21, s10, s5\n\t vmla.f32 s21, s11, s6\n\t vmla.f32 s21, s12, s7\n\t"
          "vmla.f32 s22, s10, s6\n\t vmla.f32 s22, s11, s7\n\t vmla.f32 s22, s12, s8\n\t"
          "vmla.f32 s23, s10, s7\n\t vmla.f32 s23, s11, s8\n\t vmla.f32 s23, s12, s9\n\t"
          ".endr\n\t"
          "sub %[across], %[across], #4128\n\t"
          ".rept 4\n\t"
          "vldmia %[w31]!, {s10-s12}\n\t"
          ".if %c[first] == 0\n\t"
          "trajmicro_down_tap s10, %[near]\n\t"
          ".endif\n\t"
          ".if %c[end] == 3\n\t"
          "trajmicro_down_tap s11, %[near]\n\t"
          "trajmicro_down_tap s12, %[far]\n\t"
          ".else\n\t"
          "trajmicro_down_tap s11, %[far]\n\t"
          ".endif\n\t"
          ".endr\n\t"
          "sub %[down], %[down], %[plane_bytes], lsl #2\n\t"
          "vldmia %[bias]!, {s14}\n\t"
          "vadd.f32 s16, s16, s14\n\t vadd.f32 s17, s17, s14\n\t vadd.f32 s18, s18, s14\n\t vadd.f32 s19, s19, s14\n\t"
          "vadd.f32 s20, s20, s14\n\t vadd.f32 s21, s21, s14\n\t vadd.f32 s22, s22, s14\n\t vadd.f32 s23, s23, s14\n\t"
          "vadd.f32 s16, s16, s24\n\t vadd.f32 s17, s17, s25\n\t vadd.f32 s18, s18, s26\n\t vadd.f32 s19, s19, s27\n\t"
          "vadd.f32 s20, s20, s28\n\t vadd.f32 s21, s21, s29\n\t vadd.f32 s22, s22, s30\n\t vadd.f32 s23, s23, s31\n\t"
          ".irp v, s16, s17, s18, s19, s20, s21, s22, s23\n\t"
          "vcmpe.f32 \\v, #0\n\t"
          "vmrs APSR_nzcv, fpscr\n\t"
          "it le\n\t"
          "vmulle.f32 \\v, s13, \\v\n\t"
          ".endr\n\t"
          "vldmia %[own], {s0-s7}\n\t"
          "add %[own], %[own], %[plane_bytes]\n\t"
          "vadd.f32 s16, s16, s0\n\t vadd.f32 s17, s17, s1\n\t vadd.f32 s18, s18, s2\n\t vadd.f32 s19, s19, s3\n\t"
          "vadd.f32 s20, s20, s4\n\t vadd.f32 s21, s21, s5\n\t vadd.f32 s22, s22, s6\n\t vadd.f32 s23, s23, s7\n\t"
          "vstmia %[out], {s16-s23}\n\t"
          "add %[out], %[out], %[plane_bytes]\n\t"
          ".purgem trajmicro_down_tap"
          : [across] "+r"(across), [down] "+r"(down), [w13] "+r"(weights13), [w31] "+r"(weights31), [bias] "+r"(bias),
            [own] "+r"(own), [out] "+r"(out)
          : [zeros] "r"(kZeroAccumulators), [near] "r"(near), [far] "r"(far), [plane_bytes] "r"(plane_bytes),
            "t"(slope_in_s13), [first] "n"(kKrFirst), [end] "n"(kKrEnd)
          : "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7", "s8", "s9", "s10", "s11", "s12", "s14", "s15", "s16", "s17",
            "s18", "s19", "s20", "s21", "s22", "s23", "s24", "s25", "s26", "s27", "s28", "s29", "s30", "s31", "cc",
            "memory");
    }
  }
}
#endif

// The scalar path apart from the public function, so that with Helium its 4 KiB of rows is not
// on the stack during the Helium call.
#if defined(TRAJMICRO_HELIUM)
__attribute__((noinline))
#endif
void asymmetric_conv_scalar(const float* x, int channels, int height, int width, const float* w31, const float* w13,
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
#if defined(TRAJMICRO_VMLA)
      copy_floats(&padded[ci][1], x + ci * plane + r * width, width);
#else
      __builtin_memcpy(&padded[ci][1], x + ci * plane + r * width, static_cast<unsigned>(width) * sizeof(float));
#endif
      padded[ci][width + 1] = 0.0f;
    }
    int c0 = 0;
#if defined(TRAJMICRO_VMLA)
    if (height >= 2) {
      if (r == 0) {
        asymmetric_conv_vmla_row<1, 3>(x, padded, height, width, r, w31, w13, b13, slope, y);
      } else if (r == height - 1) {
        asymmetric_conv_vmla_row<0, 2>(x, padded, height, width, r, w31, w13, b13, slope, y);
      } else {
        asymmetric_conv_vmla_row<0, 3>(x, padded, height, width, r, w31, w13, b13, slope, y);
      }
      c0 = width - width % 8;
    }
#endif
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

}  // namespace

void asymmetric_conv(const float* x, int channels, int height, int width, const float* w31, const float* w13,
                     const float* b13, float slope, float* y) {
#if defined(TRAJMICRO_HELIUM)
  static_assert(helium::kMaskChannels == kMaskChannels && helium::kMaxRowLength == kMaxRowLength,
                "helium.hpp's copies");
  // False when Helium declined the shape or flushed a subnormal: then the scalar code.
  if (helium::asymmetric_conv(x, channels, height, width, w31, w13, b13, slope, y)) return;
#endif
  asymmetric_conv_scalar(x, channels, height, width, w31, w13, b13, slope, y);
}
#endif

void conv3x3_prelu(const float* x, int in_channels, int height, int width, const float* w, const float* b,
                   int out_channels, float slope, bool residual, float* y) {
#if defined(TRAJMICRO_HELIUM)
  static_assert(helium::kTcnWidth == kTcnWidth && helium::kMaxPaddedRows == kMaxPaddedRows &&
                    helium::kConv3x3TableChannels == kConv3x3TableChannels &&
                    helium::kHeliumPaddedRows == kHeliumPaddedRows,
                "helium.hpp's copies");
  // False when Helium declined the shape or flushed a subnormal: then the scalar code below.
  if (helium::conv3x3_prelu(x, in_channels, height, width, w, b, out_channels, slope, residual, y)) return;
#endif
  if (width == 16 && in_channels * height <= kMaxPaddedRows) {
#if defined(TRAJMICRO_16_LANES)
    conv3x3_prelu_w16_row_pairs(x, in_channels, height, w, b, out_channels, slope, residual, y);
#elif defined(TRAJMICRO_FLOAT_SIMD) && defined(__aarch64__)
    conv3x3_prelu_w16_neon(x, in_channels, height, w, b, out_channels, slope, residual, y);
#elif defined(TRAJMICRO_FLOAT_SIMD)
    conv3x3_prelu_w16_vec(x, in_channels, height, w, b, out_channels, slope, residual, y);
#else
    conv3x3_prelu_w16_scalar(x, in_channels, height, w, b, out_channels, slope, residual, y);
#endif
  } else {
    conv3x3_prelu_any_scalar(x, in_channels, height, width, w, b, out_channels, slope, residual, y);
  }
}

}  // namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE

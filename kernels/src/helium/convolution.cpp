// Helium convolutions (helium.hpp). Input rows are copied between two zeros: a zero tap adds ±0 to
// a sum that starts at +0 and so is never -0, which is exact. Rows outside the image are skipped,
// as in the reference. Each input vector is loaded once per tap and multiplied by every output
// channel's weight from a core register (VMUL's vector-by-scalar form), then added (VADD): every
// sum in the reference's order, the product rounded first.
//  - conv3x3_prelu on rows of 16: blocks of 2 output channels x 8 columns (four Q accumulators),
//    sums over (ci, kr, kc); then bias, PReLU (a compare and a select) and the residual.
//  - asymmetric_conv (the interaction mask's 4 channels): blocks of 4 columns, all 4 output
//    channels; the 1x3 sums over (ci, kc) first, then the 3x1 sums over (ci, kr), each in four Q
//    accumulators; then prelu((c13 + b) + c31) + x.
#include <arm_mve.h>

#include <cstring>

#include "helium.hpp"

namespace trajmicro::kernels::helium {
namespace {

inline float32x4_t prelu4(float32x4_t v, float slope) {
  return vpselq_f32(v, vmulq_n_f32(v, slope), vcmpgtq_n_f32(v, 0.0f));
}

// 4 columns of the 4 channels' sums: the 1x3 taps from the zero-bordered rows of row r (their
// column c0 - 1 first), then the 3x1 taps from rows r - 1 .. r + 1 of x, skipping those outside.
void asymmetric_conv_block(const float* __restrict x, const float (*__restrict padded)[kMaxRowLength + 2], int height,
                           int width, int r, int c0, const float* __restrict w31, const float* __restrict w13,
                           const float* __restrict b13, float slope, float* __restrict y) {
  constexpr int kC = kMaskChannels;
  const int plane = height * width;
  float32x4_t h[kC];
  for (int co = 0; co < kC; ++co) h[co] = vdupq_n_f32(0.0f);
  for (int ci = 0; ci < kC; ++ci) {
    for (int kc = 0; kc < 3; ++kc) {
      const float32x4_t across = vld1q_f32(&padded[ci][c0 + kc]);
      for (int co = 0; co < kC; ++co) h[co] = vaddq_f32(h[co], vmulq_n_f32(across, w13[(co * kC + ci) * 3 + kc]));
    }
  }
  float32x4_t v[kC];
  for (int co = 0; co < kC; ++co) v[co] = vdupq_n_f32(0.0f);
  for (int ci = 0; ci < kC; ++ci) {
    for (int kr = 0; kr < 3; ++kr) {
      const int rr = r + kr - 1;
      if (rr < 0 || rr >= height) continue;
      const float32x4_t down = vld1q_f32(x + ci * plane + rr * width + c0);
      for (int co = 0; co < kC; ++co) v[co] = vaddq_f32(v[co], vmulq_n_f32(down, w31[(co * kC + ci) * 3 + kr]));
    }
  }
  for (int co = 0; co < kC; ++co) {
    const int at = co * plane + r * width + c0;
    const float32x4_t sum = vaddq_f32(vaddq_n_f32(h[co], b13[co]), v[co]);
    vst1q_f32(y + at, vaddq_f32(prelu4(sum, slope), vld1q_f32(x + at)));
  }
}

}  // namespace

bool asymmetric_conv(const float* x, int channels, int height, int width, const float* w31, const float* w13,
                     const float* b13, float slope, float* y) {
  constexpr int kC = kMaskChannels;
  if (channels != kC || width % 4 != 0 || width > kMaxRowLength) return false;
  const FlushCheck check;
  const int plane = height * width;
  float padded[kC][kMaxRowLength + 2];
  for (int r = 0; r < height; ++r) {
    for (int ci = 0; ci < kC; ++ci) {
      padded[ci][0] = 0.0f;
      std::memcpy(&padded[ci][1], x + ci * plane + r * width, static_cast<unsigned>(width) * sizeof(float));
      padded[ci][width + 1] = 0.0f;
    }
    for (int c0 = 0; c0 < width; c0 += 4)
      asymmetric_conv_block(x, padded, height, width, r, c0, w31, w13, b13, slope, y);
  }
  return !check.flushed();
}

bool conv3x3_prelu(const float* x, int in_channels, int height, int width, const float* w, const float* b,
                   int out_channels, float slope, bool residual, float* y) {
  constexpr int kW = kTcnWidth;
  if (width != kW || in_channels * height > kMaxPaddedRows) return false;
  const FlushCheck check;
  float padded[kMaxPaddedRows][kW + 2];
  for (int row = 0; row < in_channels * height; ++row) {
    padded[row][0] = 0.0f;
    std::memcpy(&padded[row][1], x + row * kW, kW * sizeof(float));
    padded[row][kW + 1] = 0.0f;
  }
  const int plane = height * kW;
  for (int co = 0; co < out_channels; co += 2) {
    const int count = out_channels - co < 2 ? 1 : 2;
    const float* w0 = w + co * in_channels * 9;
    const float* w1 = w + (co + count - 1) * in_channels * 9;  // repeats the last channel when alone
    for (int r = 0; r < height; ++r) {
      const int kr_first = r == 0 ? 1 : 0;
      const int kr_end = r == height - 1 ? 2 : 3;
      for (int c0 = 0; c0 < kW; c0 += 8) {
        float32x4_t a00 = vdupq_n_f32(0.0f), a01 = a00, a10 = a00, a11 = a00;
        for (int ci = 0; ci < in_channels; ++ci) {
          for (int kr = kr_first; kr < kr_end; ++kr) {
            const float* row = &padded[ci * height + r + kr - 1][c0];
            const float* t0 = w0 + (ci * 3 + kr) * 3;
            const float* t1 = w1 + (ci * 3 + kr) * 3;
            for (int kc = 0; kc < 3; ++kc) {
              const float32x4_t xa = vld1q_f32(row + kc);
              const float32x4_t xb = vld1q_f32(row + kc + 4);
              const float s0 = t0[kc], s1 = t1[kc];
              a00 = vaddq_f32(a00, vmulq_n_f32(xa, s0));
              a01 = vaddq_f32(a01, vmulq_n_f32(xb, s0));
              a10 = vaddq_f32(a10, vmulq_n_f32(xa, s1));
              a11 = vaddq_f32(a11, vmulq_n_f32(xb, s1));
            }
          }
        }
        const float32x4_t sums[2][2] = {{a00, a01}, {a10, a11}};
        for (int k = 0; k < count; ++k) {
          const int at = (co + k) * plane + r * kW + c0;
          for (int j = 0; j < 2; ++j) {
            float32x4_t v = prelu4(vaddq_n_f32(sums[k][j], b[co + k]), slope);
            if (residual) v = vaddq_f32(v, vld1q_f32(x + at + 4 * j));
            vst1q_f32(y + at + 4 * j, v);
          }
        }
      }
    }
  }
  return !check.flushed();
}

}  // namespace trajmicro::kernels::helium

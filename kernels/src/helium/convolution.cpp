// Helium conv3x3_prelu (helium.hpp) on rows of 16, as fast::conv3x3_prelu's vector path: the input
// rows copied between two zeros (a zero tap adds ±0 to a sum that starts at +0 and so is never -0:
// exact), then blocks of 2 output channels x 8 columns, four Q accumulators, the input vector at
// each tap loaded once for both channels and multiplied by each channel's weight from a core
// register. Sums in the reference's order (ci, kr, kc), rows outside the image skipped as there;
// then bias, PReLU (a compare and a select) and the residual.
#include <arm_mve.h>

#include <cstring>

#include "helium.hpp"

namespace trajmicro::kernels::helium {
namespace {

inline float32x4_t prelu4(float32x4_t v, float slope) {
  return vpselq_f32(v, vmulq_n_f32(v, slope), vcmpgtq_n_f32(v, 0.0f));
}

}  // namespace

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

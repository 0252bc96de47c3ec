// Helium steps of the interaction mask (helium.hpp): the spatial-temporal fusion's channel and the
// adaptive threshold. Both go by blocks of positions, each block's results computed, FPSCR read,
// and stored only if the block raised no flush; they stop at the first block that did and say how
// far they got, and the fast kernel does the rest with its scalar code from inputs nothing has
// overwritten.
#include "blocks.hpp"

namespace trajmicro::kernels::helium {

// Blocks of 16 positions (four Q sums), then of 4: each sum starts from +0 and adds w[c][ci] *
// x[ci][p] for ci ascending (VMUL by a core register, then VADD), then the bias, the PReLU and the
// residual x[c][p], as the reference does.
int fusion_channel(const float* x, int channels, int x_channel_stride, int plane, const float* w, const float* b,
                   float slope, int c, float* y) {
  const FlushCheck check;
  const float* wc = w + c * channels;
  const float* own = x + c * x_channel_stride;
  const float bias = b[c];
  const Prelu prelu(slope);
  int p0 = 0;
  for (; p0 + 16 <= plane; p0 += 16) {
    float32x4_t a0 = vdupq_n_f32(0.0f), a1 = a0, a2 = a0, a3 = a0;
    const float* xs = x + p0;
    for (int ci = 0; ci < channels; ++ci, xs += x_channel_stride) {
      const float s = wc[ci];
      a0 = vaddq_f32(a0, vmulq_n_f32(vld1q_f32(xs), s));
      a1 = vaddq_f32(a1, vmulq_n_f32(vld1q_f32(xs + 4), s));
      a2 = vaddq_f32(a2, vmulq_n_f32(vld1q_f32(xs + 8), s));
      a3 = vaddq_f32(a3, vmulq_n_f32(vld1q_f32(xs + 12), s));
    }
    a0 = vaddq_f32(prelu(vaddq_n_f32(a0, bias)), vld1q_f32(own + p0));
    a1 = vaddq_f32(prelu(vaddq_n_f32(a1, bias)), vld1q_f32(own + p0 + 4));
    a2 = vaddq_f32(prelu(vaddq_n_f32(a2, bias)), vld1q_f32(own + p0 + 8));
    a3 = vaddq_f32(prelu(vaddq_n_f32(a3, bias)), vld1q_f32(own + p0 + 12));
    if (!store_16_unless_flushed(y + p0, a0, a1, a2, a3)) return p0;
  }
  for (; p0 + 4 <= plane; p0 += 4) {
    float32x4_t a = vdupq_n_f32(0.0f);
    const float* xs = x + p0;
    for (int ci = 0; ci < channels; ++ci, xs += x_channel_stride) a = vaddq_f32(a, vmulq_n_f32(vld1q_f32(xs), wc[ci]));
    a = vaddq_f32(prelu(vaddq_n_f32(a, bias)), vld1q_f32(own + p0));
    if (flushed_after(a)) return p0;
    vst1q_f32(y + p0, a);
  }
  return p0;
}

// Four positions at a time: the threshold ((m0 + m1) + m2) + m3 times 0.25, which is the
// reference's division by 4 bit for bit (a power of two: both round the same exact quotient),
// then each head's m > threshold ? m : 0 by VCMP and VPSEL. A subnormal operand of the compare
// raises IDC like any other flush, so a block with one goes to the scalar code too.
int mask_adaptive4(float* m, int map) {
  const FlushCheck check;
  float* m1 = m + map;
  float* m2 = m + 2 * map;
  float* m3 = m + 3 * map;
  const float32x4_t zero = vdupq_n_f32(0.0f);
  int p = 0;
  for (; p + 4 <= map; p += 4) {
    const float32x4_t a = vld1q_f32(m + p), b = vld1q_f32(m1 + p), c = vld1q_f32(m2 + p), d = vld1q_f32(m3 + p);
    const float32x4_t threshold = vmulq_n_f32(vaddq_f32(vaddq_f32(vaddq_f32(a, b), c), d), 0.25f);
    const float32x4_t ka = vpselq_f32(a, zero, vcmpgtq_f32(a, threshold));
    const float32x4_t kb = vpselq_f32(b, zero, vcmpgtq_f32(b, threshold));
    const float32x4_t kc = vpselq_f32(c, zero, vcmpgtq_f32(c, threshold));
    const float32x4_t kd = vpselq_f32(d, zero, vcmpgtq_f32(d, threshold));
    if (flushed_after(ka, kb, kc, kd)) return p;
    vst1q_f32(m + p, ka);
    vst1q_f32(m1 + p, kb);
    vst1q_f32(m2 + p, kc);
    vst1q_f32(m3 + p, kd);
  }
  return p;
}

}  // namespace trajmicro::kernels::helium

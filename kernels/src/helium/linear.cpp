// Helium linear (helium.hpp): weights packed (in, out) as fast::linear takes them. Blocks of 2 rows
// x 8 outputs: four Q accumulators, two weight vectors, and each row's input as a core register
// (VMUL's vector-by-scalar form), within Helium's eight Q registers. Each sum starts from +0 and
// adds x[r][k] * w[k][o] for k ascending, then the bias: the reference's order, product rounded
// before the sum (VMUL then VADD; Helium's VFMA would fuse them).
#include <arm_mve.h>

#include "helium.hpp"

namespace trajmicro::kernels::helium {
namespace {

// rows x (4 * kVec) outputs at o; kRows 1 or 2, kVec 1 or 2.
template <int kRows, int kVec>
void linear_block(const float* __restrict x, int in, int x_row_stride, const float* __restrict w_io,
                  const float* __restrict b, int out, int o, float* __restrict y) {
  float32x4_t acc[kRows][kVec];
  for (int q = 0; q < kRows; ++q) {
    for (int j = 0; j < kVec; ++j) acc[q][j] = vdupq_n_f32(0.0f);
  }
  const float* w = w_io + o;
  for (int k = 0; k < in; ++k, w += out) {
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
      vst1q_f32(y + q * out + o + 4 * j, v);
    }
  }
}

template <int kRows>
void linear_rows(const float* x, int in, int x_row_stride, const float* w_io, const float* b, int out, float* y) {
  int o = 0;
  for (; o + 8 <= out; o += 8) linear_block<kRows, 2>(x, in, x_row_stride, w_io, b, out, o, y);
  if (o < out) linear_block<kRows, 1>(x, in, x_row_stride, w_io, b, out, o, y);
}

}  // namespace

bool linear(const float* x, int rows, int in, int x_row_stride, const float* w_io, const float* b, int out, float* y) {
  if (out % 4 != 0) return false;
  const FlushCheck check;
  int r = 0;
  for (; r + 2 <= rows; r += 2) linear_rows<2>(x + r * x_row_stride, in, x_row_stride, w_io, b, out, y + r * out);
  if (r < rows) linear_rows<1>(x + r * x_row_stride, in, x_row_stride, w_io, b, out, y + r * out);
  return !check.flushed();
}

}  // namespace trajmicro::kernels::helium

// Helium attention dot products (helium.hpp): one query against a transposed block of 8 or 16 keys
// (kt[c * 16 + j] = key j's component c), the block's keys as 2 or 4 Q accumulators, the query's
// component as a core register (VMUL's vector-by-scalar form), then VADD. Each sum starts from +0
// and adds q[c] * k[j][c] for c ascending: the reference's order, product rounded first.
#include <arm_mve.h>

#include "helium.hpp"

namespace trajmicro::kernels::helium {
namespace {

template <int kVec>
void dots(const float* __restrict kt, int head_dim, const float* __restrict q, float* __restrict out) {
  float32x4_t acc[kVec];
  for (int j = 0; j < kVec; ++j) acc[j] = vdupq_n_f32(0.0f);
  for (int c = 0; c < head_dim; ++c) {
    const float s = q[c];
    for (int j = 0; j < kVec; ++j) acc[j] = vaddq_f32(acc[j], vmulq_n_f32(vld1q_f32(kt + c * kKeyBlock + 4 * j), s));
  }
  for (int j = 0; j < kVec; ++j) vst1q_f32(out + 4 * j, acc[j]);
}

}  // namespace

bool key_block_dots(const float* kt, int head_dim, const float* q, int keys, float* out) {
  if (keys != 8 && keys != kKeyBlock) return false;
  const FlushCheck check;
  if (keys == 8) {
    dots<2>(kt, head_dim, q, out);
  } else {
    dots<4>(kt, head_dim, q, out);
  }
  return !check.flushed();
}

}  // namespace trajmicro::kernels::helium

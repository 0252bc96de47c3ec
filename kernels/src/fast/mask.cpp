// Hand-tuned adaptive interaction mask (fast.hpp).
#include "trajmicro/kernels/fast.hpp"

#include "../simd.hpp"
#if defined(TRAJMICRO_HELIUM)
#include "../helium/helium.hpp"
#endif

namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE {

using namespace ::trajmicro::kernels::simd;  // NOLINT: the vector helpers every fast kernel uses

// Reference: for p: the mean over the heads, then each head's threshold. Here, for 4 heads, 4 or 8
// positions at a time (the mean as ((m0 + m1) + m2) + m3 then / 4, as the reference sums), the
// positions no vector took one by one, then the identity.
void mask_adaptive(float* m, int heads, int rows, int cols) {
  if (heads != 4) {
    ref::mask_adaptive(m, heads, rows, cols);
    return;
  }
  const int map = rows * cols;
  float* m0 = m;
  float* m1 = m + map;
  float* m2 = m + 2 * map;
  float* m3 = m + 3 * map;
  int p = 0;
#if defined(TRAJMICRO_FLOAT_SIMD)
  const VF four = splat<VF>(4.0f);
  for (; p + kLanes <= map; p += kLanes) {
    const VF a = load<VF>(m0 + p), b = load<VF>(m1 + p), c = load<VF>(m2 + p), d = load<VF>(m3 + p);
    const VF threshold = (((a + b) + c) + d) / four;
    store(m0 + p, select(a > threshold, a, VF{}));
    store(m1 + p, select(b > threshold, b, VF{}));
    store(m2 + p, select(c > threshold, c, VF{}));
    store(m3 + p, select(d > threshold, d, VF{}));
  }
#elif defined(TRAJMICRO_HELIUM)
  p = helium::mask_adaptive4(m, map);  // stops at the first block that flushed a subnormal
#endif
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
}

}  // namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE

// Hand-tuned element-wise kernels (fast.hpp): GELU with its erf through det::erf_n, in chunks.
#include "trajmicro/kernels/fast.hpp"

#include "trajmicro/kernels/det_math.hpp"

namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE {

// The reference's (x * 0.5) * (1 + erf(x * 1/sqrt(2))) element by element, the erf of a chunk at a
// time through det::erf_n (erf's own operations, lane by lane).
void gelu_erf(float* x, int count) {
  constexpr int kChunk = static_cast<int>(kGeluErfScratchBytes / sizeof(float));
  float e[kChunk];
  for (int i = 0; i < count; i += kChunk) {
    const int n = count - i < kChunk ? count - i : kChunk;
    float* xi = x + i;
    for (int j = 0; j < n; ++j) e[j] = xi[j] * 0.707106781186547524f;
    det::erf_n(e, e, n);
    for (int j = 0; j < n; ++j) xi[j] = (xi[j] * 0.5f) * (1.0f + e[j]);
  }
}

}  // namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE

// Hand-tuned element-wise kernels (fast.hpp): GELU with its erf through det::erf_n, in chunks.
#include "trajmicro/kernels/fast.hpp"

#include "../simd.hpp"  // TRAJMICRO_FLOAT_SIMD
#include "trajmicro/kernels/det_math.hpp"

namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE {

// The reference's (x * 0.5) * (1 + erf(x * 1/sqrt(2))) element by element, the erf of a chunk at a
// time through det::erf_n (erf's own operations, lane by lane). Without float SIMD erf_n is erf's
// loop, and the chunk's extra passes would only add instructions: the reference runs there.
void gelu_erf(float* x, int count) {
#if !defined(TRAJMICRO_FLOAT_SIMD)
  ref::gelu_erf(x, count);
#else
  constexpr int kChunk = static_cast<int>(kGeluErfScratchBytes / sizeof(float));
  float e[kChunk];
  for (int i = 0; i < count; i += kChunk) {
    const int n = count - i < kChunk ? count - i : kChunk;
    float* xi = x + i;
    for (int j = 0; j < n; ++j) e[j] = xi[j] * 0.707106781186547524f;
    det::erf_n(e, e, n);
    for (int j = 0; j < n; ++j) xi[j] = (xi[j] * 0.5f) * (1.0f + e[j]);
  }
#endif
}

}  // namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE

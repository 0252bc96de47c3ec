// Hand-tuned element-wise kernels (fast.hpp): copies, sums and fills a vector at a time; GELU with
// its erf through det::erf_n, in chunks.
#include "trajmicro/kernels/fast.hpp"

#include "../simd.hpp"  // TRAJMICRO_FLOAT_SIMD
#if defined(TRAJMICRO_HELIUM)
#include "../helium/helium.hpp"
#endif
#include "trajmicro/kernels/det_math.hpp"

namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE {

#if defined(TRAJMICRO_FLOAT_SIMD)
using namespace ::trajmicro::kernels::simd;  // NOLINT: the vector helpers every fast kernel uses

// Each element's operation is the reference's; only independent elements run side by side. Each
// vector is loaded before it is stored, so y == x gives the reference's results too. The
// generated models call these on rows of 8 to 128 floats, where the compiler's versions of the
// reference loops spend most instructions on overlap checks and remainder loops (about 50 for an
// axpy of 16 on aarch64).
// Blocks of 4 vectors (the rows of 16 the SGCN family moves), then single vectors, then floats.
template <class Op>
inline void by_vectors(int count, Op op) {
  int i = 0;
  for (; i + 4 * kLanes <= count; i += 4 * kLanes) {
    for (int j = 0; j < 4; ++j) op.vector(i + kLanes * j);
  }
  for (; i + kLanes <= count; i += kLanes) op.vector(i);
  for (; i < count; ++i) op.scalar(i);
}

struct Copy {
  const float* x;
  float* y;
  void vector(int i) const { store(y + i, load<VF>(x + i)); }
  void scalar(int i) const { y[i] = x[i]; }
};
struct Add {
  float* y;
  const float* x;
  void vector(int i) const { store(y + i, load<VF>(y + i) + load<VF>(x + i)); }
  void scalar(int i) const { y[i] = y[i] + x[i]; }
};
struct Axpy {
  float* y;
  float a;
  const float* x;
  VF av;
  void vector(int i) const { store(y + i, load<VF>(y + i) + av * load<VF>(x + i)); }
  void scalar(int i) const { y[i] = y[i] + a * x[i]; }
};
struct Zero {
  float* y;
  void vector(int i) const { store(y + i, VF{}); }
  void scalar(int i) const { y[i] = 0.0f; }
};

void copy_rows(const float* x, int rows, int cols, int x_row_stride, float* y, int y_row_stride) {
  for (int r = 0; r < rows; ++r) by_vectors(cols, Copy{x + r * x_row_stride, y + r * y_row_stride});
}
void add(float* y, const float* x, int count) { by_vectors(count, Add{y, x}); }
void axpy(float* y, float a, const float* x, int count) { by_vectors(count, Axpy{y, a, x, splat<VF>(a)}); }
void zero(float* y, int count) { by_vectors(count, Zero{y}); }
#elif defined(TRAJMICRO_HELIUM)
// Cortex-M55: Helium, each add and axpy block checked for a flush (helium.hpp).
void copy_rows(const float* x, int rows, int cols, int x_row_stride, float* y, int y_row_stride) {
  helium::copy_rows(x, rows, cols, x_row_stride, y, y_row_stride);
}
void add(float* y, const float* x, int count) { helium::add(y, x, count); }
void axpy(float* y, float a, const float* x, int count) { helium::axpy(y, a, x, count); }
void zero(float* y, int count) { helium::zero(y, count); }
#else
void copy_rows(const float* x, int rows, int cols, int x_row_stride, float* y, int y_row_stride) {
  ref::copy_rows(x, rows, cols, x_row_stride, y, y_row_stride);
}
void add(float* y, const float* x, int count) { ref::add(y, x, count); }
void axpy(float* y, float a, const float* x, int count) { ref::axpy(y, a, x, count); }
void zero(float* y, int count) { ref::zero(y, count); }
#endif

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

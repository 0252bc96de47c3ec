// Reference copies, element-wise sums and means: plain loops in exactly the order reference.hpp
// states.
#include "trajmicro/kernels/det_math.hpp"
#include "trajmicro/kernels/reference.hpp"

namespace trajmicro::kernels::ref {

void copy_rows(const float* x, int rows, int cols, int x_row_stride, float* y, int y_row_stride) {
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) y[r * y_row_stride + c] = x[r * x_row_stride + c];
  }
}

void add(float* y, const float* x, int count) {
  for (int i = 0; i < count; ++i) y[i] = y[i] + x[i];
}

void axpy(float* y, float a, const float* x, int count) {
  for (int i = 0; i < count; ++i) y[i] = y[i] + a * x[i];
}

void zero(float* y, int count) {
  for (int i = 0; i < count; ++i) y[i] = 0.0f;
}

void mean_of(const float* v, int count, int stride, int len, float* y) {
  for (int l = 0; l < len; ++l) {
    float sum = v[l];
    for (int k = 1; k < count; ++k) sum += v[k * stride + l];
    y[l] = sum / static_cast<float>(count);
  }
}

void gelu_erf(float* x, int count) {
  for (int i = 0; i < count; ++i) x[i] = (x[i] * 0.5f) * (1.0f + det::erf(x[i] * 0.707106781186547524f));
}

}  // namespace trajmicro::kernels::ref

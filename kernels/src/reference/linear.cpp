// Reference Linear layers: plain loops in exactly the order reference.hpp states.
#include "trajmicro/kernels/reference.hpp"

namespace trajmicro::kernels::ref {

void linear(const float* x, int rows, int in, int x_row_stride, const float* w, const float* b, int out, float* y) {
  for (int r = 0; r < rows; ++r) {
    for (int o = 0; o < out; ++o) {
      float acc = 0.0f;
      for (int k = 0; k < in; ++k) acc += x[r * x_row_stride + k] * w[o * in + k];
      y[r * out + o] = b != nullptr ? acc + b[o] : acc;
    }
  }
}

void linear_prelu(const float* x, int rows, int in, const float* w, const float* b, int out, float slope, float* y) {
  linear(x, rows, in, in, w, b, out, y);
  for (int i = 0; i < rows * out; ++i) y[i] = prelu(y[i], slope);
}

void linear_in_place(float* x, int rows, int width, const float* w, const float* b) {
  float row[kMaxInPlaceWidth];
  for (int r = 0; r < rows; ++r) {
    for (int k = 0; k < width; ++k) row[k] = x[r * width + k];
    linear(row, 1, width, width, w, b, width, x + r * width);
  }
}

}  // namespace trajmicro::kernels::ref

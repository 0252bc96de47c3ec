// Reference graph aggregation: plain loops in exactly the order reference.hpp states.
#include "trajmicro/kernels/reference.hpp"

namespace trajmicro::kernels::ref {

void aggregate(const float* z, int rows, int len, const float* x, int x_row_stride, int features, float* y) {
  for (int i = 0; i < rows; ++i) {
    for (int f = 0; f < features; ++f) {
      float acc = 0.0f;
      for (int j = 0; j < len; ++j) acc += z[i * len + j] * x[j * x_row_stride + f];
      y[i * features + f] = acc;
    }
  }
}

}  // namespace trajmicro::kernels::ref

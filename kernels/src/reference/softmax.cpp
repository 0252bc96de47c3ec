// Reference softmax, sigmoid and ZeroSoftmax: plain loops in exactly the order reference.hpp states.
#include "trajmicro/kernels/reference.hpp"

#include "trajmicro/kernels/det_math.hpp"

namespace trajmicro::kernels::ref {

void softmax_row(float* x, int len) {
  float m = x[0];
  for (int j = 1; j < len; ++j) m = x[j] > m ? x[j] : m;
  float s = 0.0f;
  for (int j = 0; j < len; ++j) {
    x[j] = det::exp(x[j] - m);
    s += x[j];
  }
  for (int j = 0; j < len; ++j) x[j] = x[j] / s;
}

void sigmoid(float* v, int count) {
  for (int i = 0; i < count; ++i) v[i] = det::sigmoid(v[i]);
}

void zero_softmax(const float* a, const float* m, int rows, int len, float* z) {
  for (int r = 0; r < rows; ++r) {
    float s = 0.0f;
    for (int j = 0; j < len; ++j) {
      const float t = det::exp(a[r * len + j] * m[r * len + j]) - 1.0f;
      z[r * len + j] = t * t;
      s += z[r * len + j];
    }
    const float denominator = s + 1e-5f;
    for (int j = 0; j < len; ++j) z[r * len + j] = z[r * len + j] / denominator;
  }
}

}  // namespace trajmicro::kernels::ref

// Reference normalisation kernels: plain loops in exactly the order reference.hpp states.
#include "trajmicro/kernels/reference.hpp"

namespace trajmicro::kernels::ref {

void layer_norm(const float* x, int rows, int width, const float* gamma, const float* beta, float eps, float* y) {
  for (int r = 0; r < rows; ++r) {
    const float* in = x + r * width;
    float* out = y + r * width;
    float sum = 0.0f;
    for (int c = 0; c < width; ++c) sum += in[c];
    const float mean = sum / static_cast<float>(width);
    float squares = 0.0f;
    for (int c = 0; c < width; ++c) squares += (in[c] - mean) * (in[c] - mean);
    const float rstd = 1.0f / __builtin_sqrtf(squares / static_cast<float>(width) + eps);
    for (int c = 0; c < width; ++c) out[c] = ((in[c] - mean) * rstd) * gamma[c] + beta[c];
  }
}

void layer_norm_all(float* x, int rows, int width, float eps) {
  const float count = static_cast<float>(rows) * static_cast<float>(width);
  float total = 0.0f;
  for (int r = 0; r < rows; ++r) {
    float sum = 0.0f;
    for (int c = 0; c < width; ++c) sum += x[r * width + c];
    total += sum;
  }
  const float mean = total / count;
  float squares = 0.0f;
  for (int r = 0; r < rows; ++r) {
    float sum = 0.0f;
    for (int c = 0; c < width; ++c) sum += (x[r * width + c] - mean) * (x[r * width + c] - mean);
    squares += sum;
  }
  const float rstd = 1.0f / __builtin_sqrtf(squares / count + eps);
  for (int i = 0; i < rows * width; ++i) x[i] = (x[i] - mean) * rstd;
}

}  // namespace trajmicro::kernels::ref

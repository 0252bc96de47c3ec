// Reference normalisation kernels: plain loops in exactly the order reference.hpp states.
#include "trajmicro/kernels/reference.hpp"

namespace trajmicro::kernels::ref {
namespace {

// The striped sum of v[0..width) (reference.hpp), and that of (v - mean)^2.
float striped_sum(const float* v, int width) {
  float p[kStripes] = {};
  for (int c = 0; c < width; ++c) p[c % kStripes] += v[c];
  return combine_stripes(p);
}
float striped_squares(const float* v, int width, float mean) {
  float p[kStripes] = {};
  for (int c = 0; c < width; ++c) p[c % kStripes] += (v[c] - mean) * (v[c] - mean);
  return combine_stripes(p);
}

}  // namespace

void layer_norm(const float* x, int rows, int width, const float* gamma, const float* beta, float eps, float* y) {
  for (int r = 0; r < rows; ++r) {
    const float* in = x + r * width;
    float* out = y + r * width;
    const float mean = striped_sum(in, width) / static_cast<float>(width);
    const float rstd = 1.0f / __builtin_sqrtf(striped_squares(in, width, mean) / static_cast<float>(width) + eps);
    for (int c = 0; c < width; ++c) out[c] = ((in[c] - mean) * rstd) * gamma[c] + beta[c];
  }
}

void layer_norm_all(float* x, int rows, int width, float eps) {
  const float count = static_cast<float>(rows) * static_cast<float>(width);
  float total = 0.0f;
  for (int r = 0; r < rows; ++r) total += striped_sum(x + r * width, width);
  const float mean = total / count;
  float squares = 0.0f;
  for (int r = 0; r < rows; ++r) squares += striped_squares(x + r * width, width, mean);
  const float rstd = 1.0f / __builtin_sqrtf(squares / count + eps);
  for (int i = 0; i < rows * width; ++i) x[i] = (x[i] - mean) * rstd;
}

}  // namespace trajmicro::kernels::ref

// Hand-tuned layer norms (fast.hpp): the reference's striped sums with lane l holding p_l (F8),
// then eight elements at a time.
#include "trajmicro/kernels/fast.hpp"

#include "../simd.hpp"

namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE {

using namespace ::trajmicro::kernels::simd;  // NOLINT: the vector helpers every fast kernel uses

namespace {
float striped_sum(const float* v, int width) {
  F8 acc = F8::splat(0.0f);
  for (int c = 0; c < width; c += 8) acc = acc + F8::load(v + c);
  return acc.combine();
}
float striped_squares(const float* v, int width, float mean) {
  const F8 m = F8::splat(mean);
  F8 acc = F8::splat(0.0f);
  for (int c = 0; c < width; c += 8) {
    const F8 d = F8::load(v + c) - m;
    acc = acc + d * d;
  }
  return acc.combine();
}
}  // namespace

void layer_norm(const float* x, int rows, int width, const float* gamma, const float* beta, float eps, float* y) {
  for (int r = 0; r < rows; ++r) {
    const float* in = x + r * width;
    float* out = y + r * width;
    const float mean = striped_sum(in, width) / static_cast<float>(width);
    const float rstd = 1.0f / __builtin_sqrtf(striped_squares(in, width, mean) / static_cast<float>(width) + eps);
    const F8 m = F8::splat(mean), s = F8::splat(rstd);
    for (int c = 0; c < width; c += 8) {
      (((F8::load(in + c) - m) * s) * F8::load(gamma + c) + F8::load(beta + c)).store(out + c);
    }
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
  const F8 m = F8::splat(mean), s = F8::splat(rstd);
  for (int i = 0; i < rows * width; i += 8) ((F8::load(x + i) - m) * s).store(x + i);
}

}  // namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE

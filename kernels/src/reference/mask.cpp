// Reference interaction masks: plain loops in exactly the order reference.hpp states.
#include "trajmicro/kernels/reference.hpp"

namespace trajmicro::kernels::ref {

namespace {
void add_identity(float* m, int heads, int rows, int cols) {
  for (int h = 0; h < heads; ++h) {
    for (int i = 0; i < rows && i < cols; ++i) m[(h * rows + i) * cols + i] += 1.0f;
  }
}
}  // namespace

void mask_fixed(float* m, int heads, int rows, int cols) {
  for (int i = 0; i < heads * rows * cols; ++i) m[i] = m[i] > 0.5f ? m[i] : 0.0f;
  add_identity(m, heads, rows, cols);
}

void mask_adaptive(float* m, int heads, int rows, int cols) {
  const int map = rows * cols;
  for (int p = 0; p < map; ++p) {
    float sum = m[p];
    for (int h = 1; h < heads; ++h) sum += m[h * map + p];
    const float threshold = sum / static_cast<float>(heads);
    for (int h = 0; h < heads; ++h) {
      float& v = m[h * map + p];
      v = v > threshold ? v : 0.0f;
    }
  }
  add_identity(m, heads, rows, cols);
}

}  // namespace trajmicro::kernels::ref

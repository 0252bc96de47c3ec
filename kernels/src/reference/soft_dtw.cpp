// Reference soft-DTW (reference.hpp): the recurrence cell by cell, in exactly the stated order.
#include "trajmicro/kernels/det_math.hpp"
#include "trajmicro/kernels/reference.hpp"

namespace trajmicro::kernels::ref {
namespace {

constexpr float kInfinity = __builtin_inff();

float softmin3(float r0, float r1, float r2, float gamma) {
  const float r[3] = {r0, r1, r2};
  float m = kInfinity;
  for (float v : r) m = v < m ? v : m;
  if (m == kInfinity) return kInfinity;
  float sum = 0.0f;
  for (float v : r) {
    // A least value's term is det::exp(+0), exactly 1 (det_math_test pins it): no call, a third
    // of the exponentials.
    if (v != kInfinity) sum += v == m ? 1.0f : det::exp((m - v) / gamma);
  }
  return m - gamma * det::log(sum);
}

}  // namespace

void soft_dtw_batch(const float* query, int query_len, const float* series, int series_len, int count, float gamma,
                    float* values) {
  float r[kMaxSoftDtwLength + 1][kMaxSoftDtwLength + 1];
  for (int c = 0; c < count; ++c) {
    const float* b = series + 2 * c * series_len;
    for (int j = 0; j <= series_len; ++j) r[0][j] = kInfinity;
    for (int i = 0; i <= query_len; ++i) r[i][0] = kInfinity;
    r[0][0] = 0.0f;
    for (int i = 1; i <= query_len; ++i) {
      for (int j = 1; j <= series_len; ++j) {
        const float dx = query[2 * (i - 1)] - b[2 * (j - 1)], dy = query[2 * (i - 1) + 1] - b[2 * (j - 1) + 1];
        r[i][j] = (dx * dx + dy * dy) + softmin3(r[i - 1][j - 1], r[i - 1][j], r[i][j - 1], gamma);
      }
    }
    values[c] = r[query_len][series_len];
  }
}

}  // namespace trajmicro::kernels::ref

// Hand-tuned soft-DTW (fast.hpp): kSoftDtwGroup series side by side, one per lane, each lane
// running the reference's recurrence for its own series, with the exponentials and logarithms
// through det::exp_n and det::log_n (exp's and log's own operations lane by lane).
#include "trajmicro/kernels/fast.hpp"

#include "../simd.hpp"
#include "trajmicro/kernels/det_math.hpp"

namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE {

using namespace ::trajmicro::kernels::simd;  // NOLINT: the vector helpers every fast kernel uses

#if defined(TRAJMICRO_FLOAT_SIMD)
namespace {

constexpr int kGroup = kSoftDtwGroup;
static_assert(kGroup % kLanes == 0, "a group is whole vectors");
constexpr int kVectors = kGroup / kLanes;
constexpr int kMaxLength = ref::kMaxSoftDtwLength;

// Where the two rules below differ from the reference's softmin, they give its bits:
//  - Cells of row 1 or column 1 have two infinite arguments and one finite w: the reference's sum is
//    1 and its softmin w - gamma * det::log(1) = w - 0 = w exactly, so R = d + w (R(1, 1) = d + 0 = d).
//  - Inside, every argument is finite and the reference adds t(r) for all three, the least one's
//    being exactly 1. Here every t is det::exp((m - r) / gamma) (det::exp(+-0) is 1 exactly), with
//    the quotient raised to -87 where it is lower: the true t is then below 1.7e-38, and so is the
//    replacement det::exp(-87), and a term that small cannot change a sum whose terms include a 1,
//    whatever the order (a partial sum it could change is itself far below the 2^-24 that 1 then
//    absorbs). The raise keeps every lane on det::exp_n's vector path.
// Lanes past `count` repeat series 0; their values are dropped.
void soft_dtw_group(const float* query, int query_len, const float* series, int series_len, int count, float gamma,
                    float* values) {
  float bx[kMaxLength][kGroup], by[kMaxLength][kGroup];
  float row[kMaxLength + 1][kGroup];  // row[j] = R(i, j) of the current i (j >= 1)
  float diag[kGroup], least[kGroup], terms[3 * kGroup], sums[kGroup];
  static_assert(sizeof bx + sizeof by + sizeof row + sizeof diag + sizeof least + sizeof terms + sizeof sums <=
                    kSoftDtwScratchBytes,
                "declared scratch");
  for (int e = 0; e < kGroup; ++e) {
    const float* b = series + 2 * (e < count ? e : 0) * series_len;
    for (int j = 0; j < series_len; ++j) {
      bx[j][e] = b[2 * j];
      by[j][e] = b[2 * j + 1];
    }
  }
  const VF limit = splat<VF>(-87.0f), g = splat<VF>(gamma);
  for (int i = 1; i <= query_len; ++i) {
    const VF qx = splat<VF>(query[2 * (i - 1)]), qy = splat<VF>(query[2 * (i - 1) + 1]);
    auto cost = [&](int j, int v) {
      const VF dx = qx - load<VF>(&bx[j - 1][v * kLanes]), dy = qy - load<VF>(&by[j - 1][v * kLanes]);
      return dx * dx + dy * dy;
    };
    // Column 1 (and, in row 1, every cell): one finite argument.
    for (int v = 0; v < kVectors; ++v) {
      float* r = &row[1][v * kLanes];
      if (i == 1) {
        store(r, cost(1, v));
      } else {
        store(&diag[v * kLanes], load<VF>(r));
        store(r, cost(1, v) + load<VF>(r));
      }
    }
    if (i == 1) {
      for (int j = 2; j <= series_len; ++j) {
        for (int v = 0; v < kVectors; ++v) store(&row[j][v * kLanes], cost(j, v) + load<VF>(&row[j - 1][v * kLanes]));
      }
      continue;
    }
    for (int j = 2; j <= series_len; ++j) {
      for (int v = 0; v < kVectors; ++v) {
        const VF dg = load<VF>(&diag[v * kLanes]), up = load<VF>(&row[j][v * kLanes]);
        const VF left = load<VF>(&row[j - 1][v * kLanes]);
        VF m = dg;
        m = select(up < m, up, m);
        m = select(left < m, left, m);
        const VF x0 = (m - dg) / g, x1 = (m - up) / g, x2 = (m - left) / g;
        store(&terms[v * kLanes], select(x0 < limit, limit, x0));
        store(&terms[kGroup + v * kLanes], select(x1 < limit, limit, x1));
        store(&terms[2 * kGroup + v * kLanes], select(x2 < limit, limit, x2));
        store(&least[v * kLanes], m);
        store(&diag[v * kLanes], up);  // R(i - 1, j): the next cell's diagonal
      }
      det::exp_n(terms, terms, 3 * kGroup);
      for (int v = 0; v < kVectors; ++v) {
        const int at = v * kLanes;
        store(&sums[at], (load<VF>(&terms[at]) + load<VF>(&terms[kGroup + at])) + load<VF>(&terms[2 * kGroup + at]));
      }
      det::log_n(sums, sums, kGroup);
      for (int v = 0; v < kVectors; ++v) {
        const int at = v * kLanes;
        store(&row[j][at], cost(j, v) + (load<VF>(&least[at]) - g * load<VF>(&sums[at])));
      }
    }
  }
  for (int e = 0; e < count; ++e) values[e] = row[series_len][e];
}

}  // namespace
#endif

// Without float SIMD the reference's loop is the fast one: it skips the least value's exponential,
// which the lanes compute.
void soft_dtw_batch(const float* query, int query_len, const float* series, int series_len, int count, float gamma,
                    float* values) {
#if defined(TRAJMICRO_FLOAT_SIMD)
  for (int c = 0; c < count; c += kSoftDtwGroup) {
    const int n = count - c < kSoftDtwGroup ? count - c : kSoftDtwGroup;
    soft_dtw_group(query, query_len, series + 2 * c * series_len, series_len, n, gamma, values + c);
  }
#else
  ref::soft_dtw_batch(query, query_len, series, series_len, count, gamma, values);
#endif
}

}  // namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE

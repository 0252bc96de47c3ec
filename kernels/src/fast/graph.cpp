// Hand-tuned graph kernels (fast.hpp): UniEdge's GATv2, doubled-edge scatter and fusion combine,
// eight channels at a time (F8: one AVX2 vector or two 4-lane ones). Every channel's sum keeps the
// reference's term order; the GATv2 scores are the reference's striped sums, lane l holding p_l.
#include "trajmicro/kernels/fast.hpp"

#include "../simd.hpp"
#include "trajmicro/kernels/det_math.hpp"

namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE {

using namespace ::trajmicro::kernels::simd;  // NOLINT: the vector helpers every fast kernel uses
using ref::graph::as_index;

namespace {
constexpr int kGatBlock = 32;  // channels whose weighted sums stay in registers at once

// y[c] += w * x[c] for c < width (a multiple of 8).
inline void axpy8(float* __restrict y, float w, const float* __restrict x, int width) {
  const F8 ws = F8::splat(w);
  for (int c = 0; c < width; c += 8) (F8::load(y + c) + ws * F8::load(x + c)).store(y + c);
}
}  // namespace

// Reference: per node v: the scores (striped sums over c), the softmax, then per channel the sum
// over v's neighbours. Here the same, the channel sums kGatBlock channels at a time.
void gatv2(const float* xl, float* xr_h, int nodes, int width, const float* rows, const float* neighbours,
           const float* att, const float* bias, float slope, float* scores) {
  const F8 slopes = F8::splat(slope);
  for (int v = 0; v < nodes; ++v) {
    const int begin = as_index(rows[v]), count = as_index(rows[v + 1]) - begin;
    float* row = xr_h + v * width;
    for (int k = 0; k < count; ++k) {
      const float* left = xl + as_index(neighbours[begin + k]) * width;
      F8 acc = F8::splat(0.0f);
      for (int c = 0; c < width; c += 8) {
        acc = acc + F8::load(att + c) * prelu8(F8::load(left + c) + F8::load(row + c), slopes);
      }
      scores[k] = acc.combine();
    }
    float top = count > 0 ? scores[0] : 0.0f;
    for (int k = 1; k < count; ++k) top = scores[k] > top ? scores[k] : top;
    for (int k = 0; k < count; ++k) scores[k] = scores[k] - top;
    det::exp_n(scores, scores, count);
    float den = 0.0f;
    for (int k = 0; k < count; ++k) den += scores[k];
    den = den + 1e-16f;
    for (int k = 0; k < count; ++k) scores[k] = scores[k] / den;
    for (int c0 = 0; c0 < width; c0 += kGatBlock) {
      const int block = min_int(kGatBlock, width - c0);
      F8 acc[kGatBlock / 8];
      for (int b = 0; b < block / 8; ++b) acc[b] = F8::splat(0.0f);
      for (int k = 0; k < count; ++k) {
        const F8 a = F8::splat(scores[k]);
        const float* left = xl + as_index(neighbours[begin + k]) * width + c0;
        for (int b = 0; b < block / 8; ++b) acc[b] = acc[b] + a * F8::load(left + 8 * b);
      }
      for (int b = 0; b < block / 8; ++b) (acc[b] + F8::load(bias + c0 + 8 * b)).store(row + c0 + 8 * b);
    }
  }
}

void edge_scatter(const float* y, int width, const float* xy, int agents, int point_stride, int first_step,
                  int patch_len, float eps, const float* rows, const float* neighbours, const float* slope,
                  const float* intercept, float* agg) {
  const int nodes = agents * patch_len;
  const F8 zero = F8::splat(0.0f);
  for (int i = 0; i < nodes * width; i += 8) zero.store(agg + i);
  ref::graph::DoubledEdges walk = ref::graph::doubled_edges(xy, agents, point_stride, first_step, patch_len, eps, rows,
                                                            neighbours, slope, intercept);
  int src, dst;
  float w;
  while (walk.next(&src, &dst, &w)) axpy8(agg + dst * width, w, y + src * width, width);
}

void fusion_combine(float* z, const float* y, const float* bias, int rows, int width) {
  for (int i = 0; i < rows; ++i) {
    for (int c = 0; c < width; c += 8) {
      float* zc = z + i * width + c;
      ((F8::load(bias + c) + F8::load(y + i * width + c)) + relu8(F8::load(zc))).store(zc);
    }
  }
}

}  // namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE

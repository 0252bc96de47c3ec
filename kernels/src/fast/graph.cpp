// Hand-tuned graph kernels (fast.hpp): UniEdge's GATv2, doubled-edge scatter, fusion combine and
// the Hodge-Laguerre basis, eight channels at a time (F8: one AVX2 vector or two 4-lane ones).
// Every channel's sum keeps the reference's term order; the GATv2 scores are the reference's
// striped sums, lane l holding p_l.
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

namespace {
// out = P(v) (hodge_laguerre), eight channels at a time: each channel's sum in the reference's
// entry order.
void propagate8(const float* v, int count, int width, const float* rows, const float* sources, const float* weights,
                float* out) {
  const F8 zero = F8::splat(0.0f);
  for (int e = 0; e < count; ++e) {
    const int begin = as_index(rows[e]), end = as_index(rows[e + 1]);
    float* row = out + e * width;
    for (int c = 0; c < width; c += 8) zero.store(row + c);
    for (int j = begin; j < end; ++j) axpy8(row, weights[j], v + as_index(sources[j]) * width, width);
  }
}
}  // namespace

void hodge_laguerre(const float* x, int count, int width, const float* rows, const float* sources, const float* weights,
                    int terms, float* basis) {
  const int n = count * width;
  for (int i = 0; i < n; i += 8) F8::load(x + i).store(basis + i);
  if (terms < 2) return;
  float* t1 = basis + n;
  propagate8(x, count, width, rows, sources, weights, t1);
  for (int i = 0; i < n; i += 8) (F8::load(x + i) - F8::load(t1 + i)).store(t1 + i);
  for (int k = 1; k + 1 < terms; ++k) {
    const float* prev = basis + (k - 1) * n;
    const float* cur = basis + k * n;
    float* next = basis + (k + 1) * n;
    propagate8(cur, count, width, rows, sources, weights, next);
    const F8 a = F8::splat(static_cast<float>(2 * k + 1)), b = F8::splat(static_cast<float>(k)),
             d = F8::splat(static_cast<float>(k + 1));
    for (int i = 0; i < n; i += 8) {
      (((-F8::load(next + i) + a * F8::load(cur + i)) - b * F8::load(prev + i)) / d).store(next + i);
    }
  }
}

}  // namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE

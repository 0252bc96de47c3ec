// Reference graph kernels (UniEdge's patch graph): plain loops in exactly the order reference.hpp
// states.
#include "trajmicro/kernels/det_math.hpp"
#include "trajmicro/kernels/reference.hpp"

namespace trajmicro::kernels::ref {
using graph::as_index;
using graph::node_point;

void patch_graph(const float* xy, int agents, int point_stride, int first_step, int patch_len, float threshold,
                 float eps, float* rows, float* neighbours) {
  const int nodes = agents * patch_len;
  int count = 0;
  rows[0] = 0.0f;
  for (int src = 0; src < nodes; ++src) {
    const float* p = node_point(xy, src, point_stride, first_step, patch_len);
    for (int dst = 0; dst < nodes; ++dst) {
      if (dst == src) continue;
      if (edge_length(p, node_point(xy, dst, point_stride, first_step, patch_len), eps) < threshold) {
        neighbours[count++] = static_cast<float>(dst);
      }
    }
    rows[src + 1] = static_cast<float>(count);
  }
}

void gatv2(const float* xl, float* xr_h, int nodes, int width, const float* rows, const float* neighbours,
           const float* att, const float* bias, float slope, float* scores) {
  for (int v = 0; v < nodes; ++v) {
    const int begin = as_index(rows[v]), end = as_index(rows[v + 1]);
    float* row = xr_h + v * width;
    for (int k = begin; k < end; ++k) {
      const float* left = xl + as_index(neighbours[k]) * width;
      float p[kStripes] = {};
      for (int c = 0; c < width; ++c) p[c % kStripes] += att[c] * prelu(left[c] + row[c], slope);
      scores[k - begin] = combine_stripes(p);
    }
    float top = end > begin ? scores[0] : 0.0f;
    for (int k = 1; k < end - begin; ++k) top = scores[k] > top ? scores[k] : top;
    float den = 0.0f;
    for (int k = 0; k < end - begin; ++k) {
      scores[k] = det::exp(scores[k] - top);
      den += scores[k];
    }
    den = den + 1e-16f;
    for (int k = 0; k < end - begin; ++k) scores[k] = scores[k] / den;
    for (int c = 0; c < width; ++c) {
      float acc = 0.0f;
      for (int k = begin; k < end; ++k) acc += scores[k - begin] * xl[as_index(neighbours[k]) * width + c];
      row[c] = acc + bias[c];
    }
  }
}

bool graph::DoubledEdges::next(int* src, int* dst, float* weight) {
  if (r == 2 * edges) return false;
  if (r == edges) doubled.start();  // the reversed copy
  doubled.take(src, dst);
  if (r >= edges) {
    const int t = *src;
    *src = *dst;
    *dst = t;
  }
  if (r % 2 == 0) {  // the flat weights 2e and 2e + 1 are edge e's two outputs
    int a, b;
    halved.take(&a, &b);
    length = edge_length(node_point(xy, a, point_stride, first_step, patch_len),
                         node_point(xy, b, point_stride, first_step, patch_len), eps);
  }
  *weight = length * slope[r % 2] + intercept[r % 2];
  ++r;
  return true;
}

void edge_scatter(const float* y, int width, const float* xy, int agents, int point_stride, int first_step,
                  int patch_len, float eps, const float* rows, const float* neighbours, const float* slope,
                  const float* intercept, float* agg) {
  const int nodes = agents * patch_len;
  for (int i = 0; i < nodes * width; ++i) agg[i] = 0.0f;
  graph::DoubledEdges walk =
      graph::doubled_edges(xy, agents, point_stride, first_step, patch_len, eps, rows, neighbours, slope, intercept);
  int src, dst;
  float w;
  while (walk.next(&src, &dst, &w)) {
    const float* from = y + src * width;
    float* to = agg + dst * width;
    for (int c = 0; c < width; ++c) to[c] += w * from[c];
  }
}

void fusion_combine(float* z, const float* y, const float* bias, int rows, int width) {
  for (int i = 0; i < rows; ++i) {
    for (int c = 0; c < width; ++c) {
      const float a = z[i * width + c];
      z[i * width + c] = (bias[c] + y[i * width + c]) + (a > 0.0f ? a : 0.0f);
    }
  }
}

namespace {
// out = P(v) (hodge_laguerre).
void propagate(const float* v, int count, int width, const float* rows, const float* sources, const float* weights,
               float* out) {
  for (int e = 0; e < count; ++e) {
    const int begin = graph::as_index(rows[e]), end = graph::as_index(rows[e + 1]);
    for (int c = 0; c < width; ++c) {
      float acc = 0.0f;
      for (int j = begin; j < end; ++j) acc += weights[j] * v[graph::as_index(sources[j]) * width + c];
      out[e * width + c] = acc;
    }
  }
}
}  // namespace

void hodge_laguerre(const float* x, int count, int width, const float* rows, const float* sources, const float* weights,
                    int terms, float* basis) {
  const int n = count * width;
  for (int i = 0; i < n; ++i) basis[i] = x[i];
  if (terms < 2) return;
  float* t1 = basis + n;
  propagate(x, count, width, rows, sources, weights, t1);
  for (int i = 0; i < n; ++i) t1[i] = x[i] - t1[i];
  for (int k = 1; k + 1 < terms; ++k) {
    const float* prev = basis + (k - 1) * n;
    const float* cur = basis + k * n;
    float* next = basis + (k + 1) * n;
    propagate(cur, count, width, rows, sources, weights, next);
    const float a = static_cast<float>(2 * k + 1), b = static_cast<float>(k), d = static_cast<float>(k + 1);
    for (int i = 0; i < n; ++i) next[i] = ((-next[i] + a * cur[i]) - b * prev[i]) / d;
  }
}

}  // namespace trajmicro::kernels::ref

// Scalar reference kernels: the numeric contract of every building block of the SGCN family.
//
// Each kernel states its reduction order. A hand-tuned kernel (fast.hpp) must give the same bits
// as its reference: it may reorder independent outputs, vectorise across them, hoist loads and
// skip terms that are exact zeros (see `aggregate`), but it never reassociates a sum. Sums start
// from +0.0f and add terms in the stated order; a bias is added after the sum.
//
// Buffers are row-major float32 with the shapes given per kernel; "stride" arguments are in
// floats. Outputs never alias inputs unless a kernel says so. C++17, no heap, no libm: the
// transcendentals come from det_math.hpp.
//
// Beside each kernel, `<kernel>_flops(...)` gives its floating-point operations as a function of
// its size arguments: a multiply, an add, a comparison-select (PReLU, threshold) and a
// transcendental (exp, sigmoid) count one each, border taps that the padding skips count as
// interior ones, and exact zeros that a tuned kernel skips still count. They are templates on the
// count type, so firmware evaluates them on integers and trajmicro-codegen on symbolic sizes (the
// generated forward_flops(n) is their sum over the op list).
#pragma once

namespace trajmicro::kernels::ref {

// PyTorch's PReLU with one shared slope: v > 0 ? v : slope * v.
inline float prelu(float v, float slope) { return v > 0.0f ? v : slope * v; }

// y[r][o] = (sum over k = 0..in-1 ascending of x[r][k] * w[o][k]) + b[o], for r < rows.
// x[r][k] at x[r * x_row_stride + k], w: out x in (PyTorch Linear layout), b: out or nullptr (no
// bias), y: rows x out.
void linear(const float* x, int rows, int in, int x_row_stride, const float* w, const float* b, int out, float* y);
template <class N>
constexpr N linear_flops(N rows, N in, N out, bool bias) {
  return rows * out * (2 * in + (bias ? 1 : 0));
}

// The same sum on contiguous rows (x_row_stride == in), then PReLU: the graph-convolution
// feature transform (no bias in SGCN).
void linear_prelu(const float* x, int rows, int in, const float* w, const float* b, int out, float slope, float* y);
template <class N>
constexpr N linear_prelu_flops(N rows, N in, N out, bool bias) {
  return linear_flops(rows, in, out, bias) + rows * out;
}

// Multi-head attention scores over a set of `len` items:
// scores[h][i][j] = softmax over j of (dot_h(i, j) / scale), with
// dot_h(i, j) = sum over c = 0..head_dim-1 ascending of q[i][h*head_dim + c] * k[j][h*head_dim + c].
// q, k: len x (heads * head_dim); scores: heads x len x len. Softmax as in `softmax_row`.
void attention_scores(const float* q, const float* k, int len, int heads, int head_dim, float scale, float* scores);
// Per score: the dot product, the division by scale, then softmax_row's four operations.
template <class N>
constexpr N attention_scores_flops(N len, N heads, N head_dim) {
  return heads * len * len * (2 * head_dim + 5);
}

// In-place softmax of one row of `len` values: m = max (ascending scan), e_j = exp(x_j - m),
// s = sum of e_j ascending, x_j = e_j / s. NaN propagates.
void softmax_row(float* x, int len);
template <class N>
constexpr N softmax_row_flops(N len) {
  return 4 * len;
}

// 1x1 convolution across channels of `plane`-sized images:
// y[co][p] = (sum over ci ascending of w[co][ci] * x[ci][p]) + b[co] (b may be nullptr).
// x[ci][p] lives at x[ci * x_channel_stride + p], y[co][p] at y[co * y_channel_stride + p].
void conv1x1(const float* x, int in_channels, int x_channel_stride, int plane, const float* w, const float* b,
             int out_channels, int y_channel_stride, float* y);
template <class N>
constexpr N conv1x1_flops(N in_channels, N plane, N out_channels, bool bias) {
  return out_channels * plane * (2 * in_channels + (bias ? 1 : 0));
}

// Spatial-temporal fusion on one head's T maps (T channels of `plane` values, strided as in
// conv1x1): y = PReLU(conv1x1(x) + b) + x, computed channel by channel with fusion_channel.
void fusion(const float* x, int channels, int x_channel_stride, int plane, const float* w, const float* b, float slope,
            int y_channel_stride, float* y);
// One output channel c of the fusion: y[p] = PReLU(conv1x1 channel c + b[c]) + x[c][p], so a
// caller can produce one step's fused maps at a time.
void fusion_channel(const float* x, int channels, int x_channel_stride, int plane, const float* w, const float* b,
                    float slope, int c, float* y);
// One channel: the 1x1 sum, its bias, the PReLU and the residual add per position.
template <class N>
constexpr N fusion_channel_flops(N channels, N plane) {
  return plane * (2 * channels + 3);
}

// One asymmetric-convolution layer of the interaction mask on a (channels, height, width) image:
// y = PReLU(c13 + c31) + x with
//   c13[co][r][c] = (sum over ci, then kc = 0..2 ascending, of w13[co][ci][kc] * x[ci][r][c+kc-1]) + b13[co],
//   c31[co][r][c] =  sum over ci, then kr = 0..2 ascending, of w31[co][ci][kr] * x[ci][r+kr-1][c],
// out-of-range taps skipped (zero padding). w13: (co, ci, 1, 3), w31: (co, ci, 3, 1) as stored.
void asymmetric_conv(const float* x, int channels, int height, int width, const float* w31, const float* w13,
                     const float* b13, float slope, float* y);
// The same layer's output at one position (co, r, c), in the same order; asymmetric_conv is this
// at every position (tuned kernels use it for the columns they do not vectorise).
float asymmetric_conv_at(const float* x, int channels, int height, int width, const float* w31, const float* w13,
                         const float* b13, float slope, int co, int r, int c);
// Per output: 3 + 3 taps per input channel, the bias, the sum of both, the PReLU, the residual.
template <class N>
constexpr N asymmetric_conv_flops(N channels, N height, N width) {
  return channels * height * width * (12 * channels + 4);
}

// Copies a rows x cols block: y[r * y_row_stride + c] = x[r * x_row_stride + c] (layout changes).
void copy_rows(const float* x, int rows, int cols, int x_row_stride, float* y, int y_row_stride);
template <class N>
constexpr N copy_rows_flops(N, N) {
  return 0;
}

// In place: y[i] = y[i] + x[i].
void add(float* y, const float* x, int count);
template <class N>
constexpr N add_flops(N count) {
  return count;
}
// In place: y[i] = y[i] + a * x[i]. Starting from zero and applied for ci ascending, this is
// conv1x1's sum term by term (0 + w0 x0 gives w0 x0's bits, +0 for a -0 product, as acc does).
void axpy(float* y, float a, const float* x, int count);
template <class N>
constexpr N axpy_flops(N count) {
  return 2 * count;
}
// y[i] = +0.
void zero(float* y, int count);
template <class N>
constexpr N zero_flops(N) {
  return 0;
}

// In place: v = det::sigmoid(v).
void sigmoid(float* v, int count);
template <class N>
constexpr N sigmoid_flops(N count) {
  return count;
}

// Interaction mask on `heads` maps of rows x cols sigmoid values (heads outer, map stride
// rows * cols), in place, then the identity: keep m where m > threshold, else 0, and add 1 on the
// diagonal (i == j) of every head. Fixed: threshold 0.5. Adaptive: threshold at (i, j) is the
// head mean ((m_0 + m_1) + m_2 + ...) / heads, taken before any entry is changed.
void mask_fixed(float* m, int heads, int rows, int cols);
void mask_adaptive(float* m, int heads, int rows, int cols);
// Fixed: a threshold per entry and the diagonal's adds; adaptive adds the head mean (heads - 1
// adds and a division per position).
template <class N>
constexpr N mask_fixed_flops(N heads, N rows, N cols) {
  return heads * rows * cols + heads * rows;
}
template <class N>
constexpr N mask_adaptive_flops(N heads, N rows, N cols) {
  return rows * cols * heads + mask_fixed_flops(heads, rows, cols);
}

// Z = ZeroSoftmax(a * m) per row of `len`: t_j = exp(a_j * m_j) - 1, y_j = t_j * t_j,
// s = sum of y_j ascending, z_j = y_j / (s + 1e-5). Entries with a_j * m_j == 0 give exact 0.
// a, m, z: rows x len. z may alias a or m (each element is read before it is written).
void zero_softmax(const float* a, const float* m, int rows, int len, float* z);
// Per entry: a * m, exp, - 1, the square, the sum and the division; per row the + 1e-5.
template <class N>
constexpr N zero_softmax_flops(N rows, N len) {
  return rows * len * 6 + rows;
}

// Graph aggregation y = Z X: y[i][f] = sum over j = 0..len-1 ascending of z[i][j] * x[j][f], with
// z: rows x len, x[j][f] at x[j * x_row_stride + f], y: rows x features. A term with z[i][j] == 0
// adds an exact zero (for finite x), so an implementation may skip it: the sum starts at +0 and
// never becomes -0, hence acc + (+-0) == acc bit for bit.
void aggregate(const float* z, int rows, int len, const float* x, int x_row_stride, int features, float* y);
template <class N>
constexpr N aggregate_flops(N rows, N len, N features) {
  return rows * features * len * 2;
}

// 3x3 convolution, padding 1, on (in_channels, height, width) -> (out_channels, height, width):
// y[co][r][c] = (sum over ci, kr, kc ascending (ci outermost) of w[co][ci][kr][kc] * x[ci][r+kr-1][c+kc-1]) + b[co],
// out-of-range taps skipped; then PReLU; then, if residual, + x[co][r][c] (needs in == out).
void conv3x3_prelu(const float* x, int in_channels, int height, int width, const float* w, const float* b,
                   int out_channels, float slope, bool residual, float* y);
template <class N>
constexpr N conv3x3_prelu_flops(N in_channels, N height, N width, N out_channels, bool residual) {
  return out_channels * height * width * (18 * in_channels + 2 + (residual ? 1 : 0));
}

// Mean over `count` vectors of `len` values: y[l] = (((v_0 + v_1) + v_2) + ...) / count, with
// v_k[l] at v[k * stride + l].
void mean_of(const float* v, int count, int stride, int len, float* y);
template <class N>
constexpr N mean_of_flops(N count, N len) {
  return len * count;
}

// ---- Striped sums: the reduction order of the 128-wide feature rows (UniEdge) ----------------------
//
// A sum over a row of `width` values (width a multiple of 8) is taken in 8 interleaved partial
// sums, p_l = sum over j ascending of v[8 j + l] (each from +0), combined as
// ((p0 + p1) + (p2 + p3)) + ((p4 + p5) + (p6 + p7)): one 8-lane accumulator on AVX2, two 4-lane
// ones on SSE2 / NEON, eight scalars on Cortex-M, the same bits everywhere.
inline constexpr int kStripes = 8;
inline float combine_stripes(const float* p) {
  return ((p[0] + p[1]) + (p[2] + p[3])) + ((p[4] + p[5]) + (p[6] + p[7]));
}

// ---- Graph models (UniEdge): data-dependent edge lists over agent-step nodes ----------------------
//
// A patch graph has m = agents * patch_len nodes, node (agent i, step s) numbered i * patch_len + s,
// at position xy[2 * (i * point_stride + first_step + s)] (x, then y). Its edges are stored as
// compressed rows: rows[0] = 0, rows[v + 1] - rows[v] = out-degree of v, and the targets of v's
// edges at neighbours[rows[v] ..rows[v + 1]) ascending. Both arrays hold small non-negative
// integers as floats (exact: every count is below 2^24), so the arena keeps one element type.
// Capacity: m + 1 and m * (m - 1) (every ordered pair an edge).

// The edge length as UniEdge's released code computes it (explicitly, not cdist's other formula):
// d = sqrt(dx * dx + dy * dy) + eps, dx = x_src - x_dst. d(u, v) == d(v, u) bit for bit.
inline float edge_length(const float* p_src, const float* p_dst, float eps) {
  const float dx = p_src[0] - p_dst[0];
  const float dy = p_src[1] - p_dst[1];
  return __builtin_sqrtf(dx * dx + dy * dy) + eps;
}

namespace graph {
// The position of node `node` of a patch (the layout above).
inline const float* node_point(const float* xy, int node, int point_stride, int first_step, int patch_len) {
  return xy + 2 * ((node / patch_len) * point_stride + first_step + node % patch_len);
}
inline int as_index(float v) { return static_cast<int>(v); }
// Walks the edges of a compressed-row graph in row-major order: take() gives the edge at `next`
// (which must exist) and steps past it.
struct EdgeWalk {
  const float* rows;
  const float* neighbours;
  int src = 0, next = 0;
  void start() {
    next = 0;
    src = 0;
  }
  void take(int* from, int* to) {
    while (as_index(rows[src + 1]) <= next) ++src;
    *from = src;
    *to = as_index(neighbours[next]);
    ++next;
  }
};
// edge_scatter's doubled list (below), in order: doubled edge r's source, destination and flat
// weight length(edge r / 2) * slope[r % 2] + intercept[r % 2], lengths recomputed from xy.
struct DoubledEdges {
  EdgeWalk doubled, halved;
  const float *xy, *slope, *intercept;
  int point_stride, first_step, patch_len, edges, r;
  float eps, length;
  bool next(int* src, int* dst, float* weight);
};
inline DoubledEdges doubled_edges(const float* xy, int agents, int point_stride, int first_step, int patch_len,
                                  float eps, const float* rows, const float* neighbours, const float* slope,
                                  const float* intercept) {
  return DoubledEdges{EdgeWalk{rows, neighbours},
                      EdgeWalk{rows, neighbours},
                      xy,
                      slope,
                      intercept,
                      point_stride,
                      first_step,
                      patch_len,
                      as_index(rows[agents * patch_len]),
                      0,
                      eps,
                      0.0f};
}
}  // namespace graph

// Directed edges src -> dst for every ordered pair src != dst with edge_length < threshold
// (strict), in row-major (src, dst) order. The relation is symmetric, so the incoming edges of v
// are its outgoing ones reversed, their sources ascending.
void patch_graph(const float* xy, int agents, int point_stride, int first_step, int patch_len, float threshold,
                 float eps, float* rows, float* neighbours);
template <class N>
constexpr N patch_graph_flops(N agents, N patch_len) {
  return agents * patch_len * (agents * patch_len - 1) * 8;  // 2 sub, 2 mul, add, sqrt, add, compare
}

// GATv2, one head, no self loops, over a symmetric patch graph. For each node v (ascending):
//   s_k = striped sum over c of att[c] * LeakyReLU(xl[u_k][c] + xr[v][c]) for v's neighbours
//   u_k (ascending; width a multiple of 8); m = their maximum (ascending scan); e_k = exp(s_k - m);
//   den = (sum over k ascending of e_k) + 1e-16f; a_k = e_k / den;
//   h[v][c] = (sum over k ascending of a_k * xl[u_k][c]) + bias[c]   (no neighbour: bias[c]).
// LeakyReLU(t) = t > 0 ? t : slope * t. h is written over xr (row v of xr is read only for h[v]).
// scores: nodes floats of scratch. xl, xr / h: nodes x width.
void gatv2(const float* xl, float* xr_h, int nodes, int width, const float* rows, const float* neighbours,
           const float* att, const float* bias, float slope, float* scores);
template <class N>
constexpr N gatv2_flops(N nodes, N edges, N width) {
  return edges * (6 * width + 4) + nodes * width;
}

// UniEdge's fusion aggregation (docs/models.md step 7, the released code's quirk): the edge list
// doubled as [the E edges ; the E edges reversed], doubled edge r taking the flat weight
// w_r = edge_length(edge r / 2) * slope[r % 2] + intercept[r % 2] (the folded edge branch's two
// outputs of edge r / 2, flattened row-major: not r's own edge's pair). For r ascending:
// agg[dst_r][c] += w_r * y[src_r][c], agg starting at +0. Lengths are recomputed from xy exactly as
// patch_graph computed them. y, agg: nodes x width.
void edge_scatter(const float* y, int width, const float* xy, int agents, int point_stride, int first_step,
                  int patch_len, float eps, const float* rows, const float* neighbours, const float* slope,
                  const float* intercept, float* agg);
template <class N>
constexpr N edge_scatter_flops(N edges, N width) {
  return edges * (8 + 2 * (2 + 2 * width));  // a length per edge, two weighted rows per edge
}

// The Hodge-Laguerre basis over an edge graph (UniEdge's HodgeGCN at K >= 2: our own models; the
// released checkpoint has K = 1, where the basis is x alone and the branch folds). With
// P(v)[e][c] = sum over j in [rows[e], rows[e + 1]) ascending of weights[j] * v[sources[j]][c]
// (from +0), the Laguerre recurrence of the released HodgeLaguerreConv, in its order:
//   T_0 = x,  T_1 = x - P(x),  T_{k+1} = ((-P(T_k) + (2k + 1) T_k) - k T_{k-1}) / (k + 1).
// x: count x width; basis: terms x count x width (T_0 a copy of x; terms >= 1); rows (count + 1)
// and sources are compressed rows stored as floats, like the patch graph's. HodgeGCN's output is
// then sum over k of T_k W_k^T + bias (the linear kernels).
void hodge_laguerre(const float* x, int count, int width, const float* rows, const float* sources, const float* weights,
                    int terms, float* basis);
template <class N>
constexpr N hodge_laguerre_flops(N count, N entries, N width, N terms) {
  // a propagation (multiply, add per entry and channel) per term after T_0; T_1: a subtraction;
  // each later term: negate, two multiplies, add, subtract, divide.
  return terms < 2 ? N(0) : (terms - 1) * 2 * entries * width + count * width * (1 + 6 * (terms - 2));
}

// z[i][c] = (bias[c] + y[i][c]) + max(z[i][c], 0): UniEdge's bias + y + ReLU(agg), over agg.
void fusion_combine(float* z, const float* y, const float* bias, int rows, int width);
template <class N>
constexpr N fusion_combine_flops(N rows, N width) {
  return rows * width * 3;
}

// ---- Normalisation and the transformer ------------------------------------------------------------

// LayerNorm of each row (biased variance): mean = (striped sum) / width,
// var = (striped sum of (x - mean)^2) / width, r = 1 / sqrt(var + eps),
// y = ((x - mean) * r) * gamma + beta. y may be x; width a multiple of 8.
void layer_norm(const float* x, int rows, int width, const float* gamma, const float* beta, float eps, float* y);
template <class N>
constexpr N layer_norm_flops(N rows, N width) {
  return rows * (width * 7 + 3);
}

// LayerNorm over all rows x width values at once, without affine (UniEdge's whole-graph norm):
// striped row sums, then the row sums ascending, for the mean and then for the biased variance;
// x = (x - mean) * (1 / sqrt(var + eps)), in place.
void layer_norm_all(float* x, int rows, int width, float eps);
template <class N>
constexpr N layer_norm_all_flops(N rows, N width) {
  return rows * width * 6 + 4;
}

// GELU with the exact erf: x = (x * 0.5) * (1 + erf(x * (1 / sqrt 2))), in place.
void gelu_erf(float* x, int count);
template <class N>
constexpr N gelu_erf_flops(N count) {
  return count * 5;
}

// Attention's weighted values: out[i][h * head_dim + c] = sum over j ascending of
// probs[h][i][j] * v[j][h * head_dim + c]. probs: heads x len x len (attention_scores), v and out:
// len x (heads * head_dim).
void attention_context(const float* probs, const float* v, int len, int heads, int head_dim, float* out);
template <class N>
constexpr N attention_context_flops(N len, N heads, N head_dim) {
  return heads * len * len * head_dim * 2;
}

// y[r][o] = (sum over k ascending of x[r][k] * w[o][k]) + b[o] with x == y, in place (width in =
// out <= kMaxInPlaceWidth): each row is copied aside before it is overwritten.
inline constexpr int kMaxInPlaceWidth = 256;
void linear_in_place(float* x, int rows, int width, const float* w, const float* b);
template <class N>
constexpr N linear_in_place_flops(N rows, N width, bool bias) {
  return linear_flops(rows, width, width, bias);
}

// ---- Goal retrieval ----------------------------------------------------------------------------------

// Soft-DTW (Cuturi and Blondel) of `query` against each of `count` series, UniEdge's goal
// retrieval's inner loop (trajmicro/goals.hpp states the recurrence). Points are x, y pairs:
// query has query_len, series holds count x series_len consecutively; 1 <= lengths <=
// kMaxSoftDtwLength. With d(i, j) = dx * dx + dy * dy, dx = query x - series x (likewise dy),
// R(0, 0) = 0, R(i, 0) = R(0, j) = +Inf,
//   R(i, j) = d(i - 1, j - 1) + softmin(R(i - 1, j - 1), R(i - 1, j), R(i, j - 1)),
//   softmin(r...) = m - gamma * det::log(sum over the finite r, in that order, of t(r)),
//   m the least (scan in that order, strict <), t(r) = 1 for r == m, else det::exp((m - r) / gamma);
// values[c] = R(query_len, series_len) of series c. gamma finite and positive.
inline constexpr int kMaxSoftDtwLength = 20;
void soft_dtw_batch(const float* query, int query_len, const float* series, int series_len, int count, float gamma,
                    float* values);
template <class N>
constexpr N soft_dtw_batch_flops(N count, N query_len, N series_len) {
  // per cell: the squared distance (5), three differences, quotients and exponentials, two sums,
  // the log, its scaling and the two final additions (16)
  return count * query_len * series_len * 21;
}

}  // namespace trajmicro::kernels::ref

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

}  // namespace trajmicro::kernels::ref

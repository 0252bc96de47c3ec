// The one list of hand-tuned kernels under test: for every kernel in kernels/fast.hpp, a case type
// that knows its shape, how to fill its operands and how to call any variant of it. The host
// tests (tests/kernels), the target check (tests/target/kernel_checks.cpp), the host benchmark
// (bench/bench_kernels.cpp) and the target benchmark (bench/target) all iterate this list with
// the same generator, so a kernel added here is tested, checked on every target and benchmarked
// without another edit.
//
// Firmware-safe (C++17, no heap, no I/O): the callers own the operand buffers.
//
// A case has
//   kName, kModelShapes, kHotShape         name; number of model shapes; the one the models spend
//                                          most time in (the benchmarks' shape)
//   model(n, k)                            the k-th shape the generated SGCN family calls at n agents
//   random(rng, max_side)                  a random shape, every size at most max_side (or the
//                                          kernel's own fixed limit)
//   extents()                              floats per operand, so callers size their buffers
//   fill(rng, operands)                    pseudo-random operands for this shape
//   run<Variant>(operands, y)              the variant's output (output_count() floats) into y
//   flops(), describe(text, size)          reference.hpp's FLOP count; "linear 32x64->64"
// A variant is a struct of function pointers (ReferenceKernels below; TRAJMICRO_TUNED_KERNELS
// makes one for a tuned namespace).
#pragma once

#include <cstdint>
#include <cstdio>

#include "trajmicro/kernels/reference.hpp"

namespace trajmicro::test {

// xorshift32: the same pseudo-random cases on every target and on the host.
class CaseRng {
 public:
  explicit CaseRng(std::uint32_t seed = 0x2545f491u) : state_(seed) {}
  std::uint32_t next() {
    state_ ^= state_ << 13;
    state_ ^= state_ >> 17;
    state_ ^= state_ << 5;
    return state_;
  }
  int size(int lo, int hi) { return lo + static_cast<int>(next() % static_cast<std::uint32_t>(hi - lo + 1)); }
  bool coin() { return (next() & 1u) != 0u; }
  // Values in (-2, 2): `zero_percent` of them exact zeros (half of those -0), `large_percent`
  // scaled by 1e4 (sums of very different magnitudes; exponentials outside exp's common range).
  void fill(float* v, int count, int zero_percent = 10, int large_percent = 0) {
    for (int i = 0; i < count; ++i) {
      const std::uint32_t r = next();
      const int pick = static_cast<int>(r % 100u);
      if (pick < zero_percent) {
        v[i] = (r & 256u) != 0u ? -0.0f : 0.0f;
      } else {
        v[i] = static_cast<float>(static_cast<std::int32_t>(r >> 8) - (1 << 23)) / static_cast<float>(1 << 22);
        if (pick < zero_percent + large_percent) v[i] *= 1.0e4f;
      }
    }
  }

 private:
  std::uint32_t state_;
};

// The buffers a case reads: x (the input, or the in-place buffer's start value), x2 (keys, mask,
// adjacency), w (weights as stored: PyTorch's layout), w_packed (linear weights packed (in, out)
// for the tuned kernels), w2 (a second weight tensor), bias.
struct KernelOperands {
  float* x;
  float* x2;
  float* w;
  float* w_packed;
  float* w2;
  float* bias;
};

// Floats per operand (0: not read) and of the output.
struct KernelExtents {
  int x, x2, w, w2, bias, y;
};

// The scalar references, in the variant shape the cases call.
struct ReferenceKernels {
  static const char* name() { return "reference"; }
  static constexpr bool kPackedLinearWeights = false;
  static constexpr auto linear = &kernels::ref::linear;
  static constexpr auto linear_prelu = &kernels::ref::linear_prelu;
  static constexpr auto attention_scores = &kernels::ref::attention_scores;
  static constexpr auto conv1x1 = &kernels::ref::conv1x1;
  static constexpr auto fusion_channel = &kernels::ref::fusion_channel;
  static constexpr auto asymmetric_conv = &kernels::ref::asymmetric_conv;
  static void softmax_rows(float* x, int rows, int len) {
    for (int r = 0; r < rows; ++r) kernels::ref::softmax_row(x + r * len, len);
  }
  static constexpr auto sigmoid = &kernels::ref::sigmoid;
  static constexpr auto zero_softmax = &kernels::ref::zero_softmax;
  static constexpr auto mask_adaptive = &kernels::ref::mask_adaptive;
  static constexpr auto aggregate = &kernels::ref::aggregate;
  static constexpr auto conv3x3_prelu = &kernels::ref::conv3x3_prelu;
  static constexpr auto linear_in_place = &kernels::ref::linear_in_place;
  static constexpr auto gatv2 = &kernels::ref::gatv2;
  static constexpr auto edge_scatter = &kernels::ref::edge_scatter;
  static constexpr auto fusion_combine = &kernels::ref::fusion_combine;
  static constexpr auto layer_norm = &kernels::ref::layer_norm;
  static constexpr auto layer_norm_all = &kernels::ref::layer_norm_all;
  static constexpr auto attention_context = &kernels::ref::attention_context;
  static constexpr auto hodge_laguerre = &kernels::ref::hodge_laguerre;
  static constexpr auto soft_dtw_batch = &kernels::ref::soft_dtw_batch;
  static constexpr auto gelu_erf = &kernels::ref::gelu_erf;
  static constexpr auto copy_rows = &kernels::ref::copy_rows;
  static constexpr auto add = &kernels::ref::add;
  static constexpr auto axpy = &kernels::ref::axpy;
  static constexpr auto zero = &kernels::ref::zero;
};

// A variant struct for the tuned kernels of namespace `ns` (fast.hpp included with
// TRAJMICRO_FAST_NAMESPACE = ns), named by the library (fast.hpp, variant_name).
#define TRAJMICRO_TUNED_KERNELS(Struct, ns)                              \
  struct Struct {                                                        \
    static const char* name() { return ns::variant_name(); }             \
    static constexpr bool kPackedLinearWeights = true;                   \
    static constexpr auto linear = &ns::linear;                          \
    static constexpr auto linear_prelu = &ns::linear_prelu;              \
    static constexpr auto attention_scores = &ns::attention_scores;      \
    static constexpr auto conv1x1 = &ns::conv1x1;                        \
    static constexpr auto fusion_channel = &ns::fusion_channel;          \
    static constexpr auto asymmetric_conv = &ns::asymmetric_conv;        \
    static constexpr auto softmax_rows = &ns::softmax_rows;              \
    static constexpr auto sigmoid = &ns::sigmoid;                        \
    static constexpr auto zero_softmax = &ns::zero_softmax;              \
    static constexpr auto mask_adaptive = &ns::mask_adaptive;            \
    static constexpr auto aggregate = &ns::aggregate;                    \
    static constexpr auto conv3x3_prelu = &ns::conv3x3_prelu;            \
    static constexpr auto linear_in_place = &ns::linear_in_place;        \
    static constexpr auto gatv2 = &ns::gatv2;                            \
    static constexpr auto edge_scatter = &ns::edge_scatter;              \
    static constexpr auto fusion_combine = &ns::fusion_combine;          \
    static constexpr auto layer_norm = &ns::layer_norm;                  \
    static constexpr auto layer_norm_all = &ns::layer_norm_all;          \
    static constexpr auto attention_context = &ns::attention_context;    \
    static constexpr auto hodge_laguerre = &ns::hodge_laguerre;          \
    static constexpr auto soft_dtw_batch = &ns::soft_dtw_batch;          \
    static constexpr auto gelu_erf = &ns::gelu_erf;                      \
    /* the element-wise list's: unused where only the list above runs */ \
    [[maybe_unused]] static constexpr auto copy_rows = &ns::copy_rows;   \
    [[maybe_unused]] static constexpr auto add = &ns::add;               \
    [[maybe_unused]] static constexpr auto axpy = &ns::axpy;             \
    [[maybe_unused]] static constexpr auto zero = &ns::zero;             \
  }

namespace kernel_cases {

// PyTorch's (out, in) weights transposed into the tuned kernels' (in, out).
inline void pack_linear(const float* w, int out, int in, float* w_packed) {
  for (int o = 0; o < out; ++o) {
    for (int k = 0; k < in; ++k) w_packed[k * out + o] = w[o * in + k];
  }
}

inline void copy(const float* from, int count, float* to) {
  for (int i = 0; i < count; ++i) to[i] = from[i];
}

inline int min_int(int a, int b) { return a < b ? a : b; }

// The (in, out) widths of the SGCN family's linear layers: embeddings of 2, 3, 5, 6 and 8
// features, the 64-wide attention projections, the 16-wide hidden layers and the 16 -> 5 head.
inline constexpr int kLinearWidths[][2] = {{2, 64}, {6, 64},  {64, 64}, {3, 64}, {8, 16},
                                           {2, 16}, {16, 16}, {16, 5},  {5, 24}};
inline constexpr int kLinearShapes = static_cast<int>(sizeof kLinearWidths / sizeof kLinearWidths[0]);

}  // namespace kernel_cases

// y = x W^T + b on `rows` strided rows (the model input's rows are strided).
struct LinearCase {
  static constexpr const char* kName = "linear";
  static constexpr int kModelShapes = kernel_cases::kLinearShapes;
  static constexpr int kHotShape = 2;  // 64 -> 64: the attention projections
  int rows, in, stride, out;
  bool bias;
  static LinearCase model(int n, int k) {
    const auto& w = kernel_cases::kLinearWidths[k];
    return {n, w[0], w[0] + 3, w[1], true};
  }
  static LinearCase random(CaseRng& rng, int max_side) {
    const bool narrow = rng.size(0, 2) == 0;  // out < 16: the padded-weight path (the 16 -> 5 head)
    const int rows = rng.size(1, max_side), in = narrow ? rng.size(1, 32) : rng.size(1, 64);
    const int out = narrow ? rng.size(1, 15) : rng.size(1, 64);
    return {rows, in, in + rng.size(0, 3), out, rng.coin()};
  }
  KernelExtents extents() const { return {rows * stride, 0, out * in, 0, out, rows * out}; }
  int output_count() const { return rows * out; }
  void fill(CaseRng& rng, const KernelOperands& o) const {
    rng.fill(o.x, rows * stride, 10, 3);
    rng.fill(o.w, out * in);
    rng.fill(o.bias, out);
    kernel_cases::pack_linear(o.w, out, in, o.w_packed);
  }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    V::linear(o.x, rows, in, stride, V::kPackedLinearWeights ? o.w_packed : o.w, bias ? o.bias : nullptr, out, y);
  }
  double flops() const { return kernels::ref::linear_flops<double>(rows, in, out, bias); }
  void describe(char* text, int size) const { std::snprintf(text, size, "linear %dx%d->%d", rows, in, out); }
};

// PReLU(x W^T + b) on contiguous rows: the graph convolutions' feature transform.
struct LinearPreluCase {
  static constexpr const char* kName = "linear_prelu";
  static constexpr int kModelShapes = kernel_cases::kLinearShapes;
  static constexpr int kHotShape = 6;  // 16 -> 16: the hidden graph convolutions
  int rows, in, out;
  bool bias;
  static LinearPreluCase model(int n, int k) {
    const auto& w = kernel_cases::kLinearWidths[k];
    return {n, w[0], w[1], false};
  }
  static LinearPreluCase random(CaseRng& rng, int max_side) {
    const bool narrow = rng.size(0, 2) == 0;
    const int rows = rng.size(1, max_side), in = narrow ? rng.size(1, 32) : rng.size(1, 64);
    return {rows, in, narrow ? rng.size(1, 15) : rng.size(1, 64), rng.coin()};
  }
  KernelExtents extents() const { return {rows * in, 0, out * in, 0, out, rows * out}; }
  int output_count() const { return rows * out; }
  void fill(CaseRng& rng, const KernelOperands& o) const {
    rng.fill(o.x, rows * in, 10, 3);
    rng.fill(o.w, out * in);
    rng.fill(o.bias, out);
    kernel_cases::pack_linear(o.w, out, in, o.w_packed);
  }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    V::linear_prelu(o.x, rows, in, V::kPackedLinearWeights ? o.w_packed : o.w, bias ? o.bias : nullptr, out, -0.25f, y);
  }
  double flops() const { return kernels::ref::linear_prelu_flops<double>(rows, in, out, bias); }
  void describe(char* text, int size) const { std::snprintf(text, size, "linear_prelu %dx%d->%d", rows, in, out); }
};

// Softmaxed multi-head scores over a set of len agents (heads x len x len).
struct AttentionScoresCase {
  static constexpr const char* kName = "attention_scores";
  static constexpr int kModelShapes = 2;
  static constexpr int kHotShape = 0;
  int len, heads, head_dim;
  static AttentionScoresCase model(int n, int k) {
    return k == 0 ? AttentionScoresCase{n, 4, 16} : AttentionScoresCase{n, 1, 64};  // 64: the largest head
  }
  static AttentionScoresCase random(CaseRng& rng, int max_side) {
    const int heads = rng.size(1, 4);
    return {rng.size(1, max_side), heads, rng.size(1, 64 / heads)};
  }
  KernelExtents extents() const { return {len * heads * head_dim, len * heads * head_dim, 0, 0, 0, heads * len * len}; }
  int output_count() const { return heads * len * len; }
  void fill(CaseRng& rng, const KernelOperands& o) const {
    rng.fill(o.x, len * heads * head_dim, 0);
    rng.fill(o.x2, len * heads * head_dim, 0);
  }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    V::attention_scores(o.x, o.x2, len, heads, head_dim, 8.0f, y);
  }
  double flops() const { return kernels::ref::attention_scores_flops<double>(len, heads, head_dim); }
  void describe(char* text, int size) const {
    std::snprintf(text, size, "attention_scores len %d, %d heads of %d", len, heads, head_dim);
  }
};

// A 1x1 convolution across channels of strided planes.
struct Conv1x1Case {
  static constexpr const char* kName = "conv1x1";
  static constexpr int kModelShapes = 1;
  static constexpr int kHotShape = 0;
  int in, stride, plane, out;
  bool bias;
  static Conv1x1Case model(int n, int) { return {8, n * n, n * n, 8, true}; }  // the 8 steps' maps
  static Conv1x1Case random(CaseRng& rng, int max_side) {
    const int plane = rng.size(1, max_side * 4);
    return {rng.size(1, 8), plane + rng.size(0, 5), plane, rng.size(1, 8), rng.coin()};
  }
  KernelExtents extents() const { return {in * stride, 0, out * in, 0, out, out * plane}; }
  int output_count() const { return out * plane; }
  void fill(CaseRng& rng, const KernelOperands& o) const {
    rng.fill(o.x, in * stride);
    rng.fill(o.w, out * in);
    rng.fill(o.bias, out);
  }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    V::conv1x1(o.x, in, stride, plane, o.w, bias ? o.bias : nullptr, out, plane, y);
  }
  double flops() const { return kernels::ref::conv1x1_flops<double>(in, plane, out, bias); }
  void describe(char* text, int size) const { std::snprintf(text, size, "conv1x1 %d->%d on %d", in, out, plane); }
};

// One channel of the spatial-temporal fusion (PReLU(1x1 conv + b) + x).
struct FusionChannelCase {
  static constexpr const char* kName = "fusion_channel";
  static constexpr int kModelShapes = 3;
  static constexpr int kHotShape = 0;
  int channels, stride, plane, c;
  static FusionChannelCase model(int n, int k) {
    const int channel_of[] = {0, 3, 7};
    return {8, 4 * n * n, n * n, channel_of[k]};  // 8 steps, maps strided by the 4 heads
  }
  static FusionChannelCase random(CaseRng& rng, int max_side) {
    const int channels = rng.size(1, 8), plane = rng.size(1, max_side * 4);
    return {channels, plane + rng.size(0, 5), plane, rng.size(0, channels - 1)};
  }
  KernelExtents extents() const { return {channels * stride, 0, channels * channels, 0, channels, plane}; }
  int output_count() const { return plane; }
  void fill(CaseRng& rng, const KernelOperands& o) const {
    rng.fill(o.x, channels * stride);
    rng.fill(o.w, channels * channels);
    rng.fill(o.bias, channels);
  }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    V::fusion_channel(o.x, channels, stride, plane, o.w, o.bias, -0.3f, c, y);
  }
  double flops() const { return kernels::ref::fusion_channel_flops<double>(channels, plane); }
  void describe(char* text, int size) const {
    std::snprintf(text, size, "fusion_channel %d of %d on %d", c, channels, plane);
  }
};

// One interaction-mask layer on (channels, height, width).
struct AsymmetricConvCase {
  static constexpr const char* kName = "asymmetric_conv";
  static constexpr int kModelShapes = 1;
  static constexpr int kHotShape = 0;
  int channels, height, width;
  static AsymmetricConvCase model(int n, int) { return {4, n, n}; }
  static AsymmetricConvCase random(CaseRng& rng, int max_side) {
    const int channels = rng.size(0, 3) == 0 ? rng.size(1, 6) : 4;  // 4: the fast path
    return {channels, rng.size(1, max_side), rng.size(1, max_side)};
  }
  KernelExtents extents() const {
    const int image = channels * height * width, taps = channels * channels * 3;
    return {image, 0, taps, taps, channels, image};
  }
  int output_count() const { return channels * height * width; }
  void fill(CaseRng& rng, const KernelOperands& o) const {
    rng.fill(o.x, channels * height * width);
    rng.fill(o.w, channels * channels * 3);
    rng.fill(o.w2, channels * channels * 3);
    rng.fill(o.bias, channels);
  }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    V::asymmetric_conv(o.x, channels, height, width, o.w, o.w2, o.bias, 0.2f, y);
  }
  double flops() const { return kernels::ref::asymmetric_conv_flops<double>(channels, height, width); }
  void describe(char* text, int size) const {
    std::snprintf(text, size, "asymmetric_conv %dx%dx%d", channels, height, width);
  }
};

// Softmax of each of `rows` rows, in place (the reference one row at a time).
struct SoftmaxRowsCase {
  static constexpr const char* kName = "softmax_rows";
  static constexpr int kModelShapes = 1;
  static constexpr int kHotShape = 0;
  int rows, len;
  static SoftmaxRowsCase model(int n, int) { return {4 * n, n}; }
  static SoftmaxRowsCase random(CaseRng& rng, int max_side) { return {rng.size(1, 9), rng.size(1, 2 * max_side)}; }
  KernelExtents extents() const { return {rows * len, 0, 0, 0, 0, rows * len}; }
  int output_count() const { return rows * len; }
  void fill(CaseRng& rng, const KernelOperands& o) const { rng.fill(o.x, rows * len, 10, 5); }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    kernel_cases::copy(o.x, rows * len, y);
    V::softmax_rows(y, rows, len);
  }
  double flops() const { return rows * kernels::ref::softmax_row_flops<double>(len); }
  void describe(char* text, int size) const { std::snprintf(text, size, "softmax_rows %dx%d", rows, len); }
};

// The logistic function in place (the interaction mask's gate).
struct SigmoidCase {
  static constexpr const char* kName = "sigmoid";
  static constexpr int kModelShapes = 1;
  static constexpr int kHotShape = 0;
  int count;
  static SigmoidCase model(int n, int) { return {4 * n * n}; }
  static SigmoidCase random(CaseRng& rng, int max_side) { return {rng.size(1, 4 * max_side * max_side)}; }
  KernelExtents extents() const { return {count, 0, 0, 0, 0, count}; }
  int output_count() const { return count; }
  void fill(CaseRng& rng, const KernelOperands& o) const { rng.fill(o.x, count, 10, 5); }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    kernel_cases::copy(o.x, count, y);
    V::sigmoid(y, count);
  }
  double flops() const { return kernels::ref::sigmoid_flops<double>(count); }
  void describe(char* text, int size) const { std::snprintf(text, size, "sigmoid %d", count); }
};

// ZeroSoftmax of a * m against a sparse mask, rows of len.
struct ZeroSoftmaxCase {
  static constexpr const char* kName = "zero_softmax";
  static constexpr int kModelShapes = 1;
  static constexpr int kHotShape = 0;
  int rows, len;
  static ZeroSoftmaxCase model(int n, int) { return {4 * n, n}; }
  static ZeroSoftmaxCase random(CaseRng& rng, int max_side) { return {rng.size(1, 9), rng.size(1, 2 * max_side)}; }
  KernelExtents extents() const { return {rows * len, rows * len, 0, 0, 0, rows * len}; }
  int output_count() const { return rows * len; }
  void fill(CaseRng& rng, const KernelOperands& o) const {
    rng.fill(o.x, rows * len, 10, 5);
    rng.fill(o.x2, rows * len, 50);
  }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    V::zero_softmax(o.x, o.x2, rows, len, y);
  }
  double flops() const { return kernels::ref::zero_softmax_flops<double>(rows, len); }
  void describe(char* text, int size) const { std::snprintf(text, size, "zero_softmax %dx%d", rows, len); }
};

// The adaptive interaction mask in place on `heads` maps of sigmoid values.
struct MaskAdaptiveCase {
  static constexpr const char* kName = "mask_adaptive";
  static constexpr int kModelShapes = 1;
  static constexpr int kHotShape = 0;
  int heads, rows, cols;
  static MaskAdaptiveCase model(int n, int) { return {4, n, n}; }
  static MaskAdaptiveCase random(CaseRng& rng, int max_side) {
    return {rng.size(0, 4) == 0 ? rng.size(1, 6) : 4, rng.size(1, max_side), rng.size(1, max_side)};
  }
  KernelExtents extents() const { return {heads * rows * cols, 0, 0, 0, 0, heads * rows * cols}; }
  int output_count() const { return heads * rows * cols; }
  // Values in [0, 1) as a sigmoid leaves them, every third position 0.5 in all heads (a tie with
  // the head mean, which the threshold must not keep).
  void fill(CaseRng& rng, const KernelOperands& o) const {
    const int plane = rows * cols, count = heads * plane;
    rng.fill(o.x, count);
    for (int i = 0; i < count; ++i) o.x[i] = o.x[i] * o.x[i] / (4.0f + o.x[i] * o.x[i]);
    for (int p = 0; p < plane; p += 3) {
      for (int h = 0; h < heads; ++h) o.x[h * plane + p] = 0.5f;
    }
  }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    kernel_cases::copy(o.x, heads * rows * cols, y);
    V::mask_adaptive(y, heads, rows, cols);
  }
  double flops() const { return kernels::ref::mask_adaptive_flops<double>(heads, rows, cols); }
  void describe(char* text, int size) const { std::snprintf(text, size, "mask_adaptive %dx%dx%d", heads, rows, cols); }
};

// Graph aggregation Z X over a sparse adjacency (half of it exact zeros).
struct AggregateCase {
  static constexpr const char* kName = "aggregate";
  static constexpr int kModelShapes = 3;
  static constexpr int kHotShape = 2;
  int rows, len, stride, features;
  static AggregateCase model(int n, int k) {
    const int features_of[] = {2, 8, 16};  // SGCN's and MC-SGCN's inputs, the hidden width
    return {n, n, features_of[k] + 1, features_of[k]};
  }
  static AggregateCase random(CaseRng& rng, int max_side) {
    const int features = rng.size(1, 16);
    return {rng.size(1, 2 * max_side), rng.size(1, 2 * max_side), features + rng.size(0, 4), features};
  }
  KernelExtents extents() const { return {rows * len, len * stride, 0, 0, 0, rows * features}; }
  int output_count() const { return rows * features; }
  void fill(CaseRng& rng, const KernelOperands& o) const {
    rng.fill(o.x, rows * len, 50);
    rng.fill(o.x2, len * stride);
  }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    V::aggregate(o.x, rows, len, o.x2, stride, features, y);
  }
  double flops() const { return kernels::ref::aggregate_flops<double>(rows, len, features); }
  void describe(char* text, int size) const {
    std::snprintf(text, size, "aggregate %dx%d, %d features", rows, len, features);
  }
};

// 3x3 convolution with PReLU and the optional residual: the TCN's layers on (4, 16) images, and
// a small layer whose width follows n (the general path's column edges).
struct Conv3x3PreluCase {
  static constexpr const char* kName = "conv3x3_prelu";
  static constexpr int kModelShapes = 4;
  static constexpr int kHotShape = 1;
  int in, height, width, out;
  bool residual;
  static Conv3x3PreluCase model(int n, int k) {
    const Conv3x3PreluCase tcn[] = {{8, 4, 16, 12, false}, {12, 4, 16, 12, true}, {12, 4, 16, 12, false}};
    return k < 3 ? tcn[k] : Conv3x3PreluCase{3, 5, n, 2, false};
  }
  static Conv3x3PreluCase random(CaseRng& rng, int max_side) {
    if (rng.coin()) return {12, 4, 16, 12, rng.coin()};  // the TCN shape (the fast path)
    return {rng.size(1, 12), rng.size(1, 9), rng.size(1, max_side), rng.size(1, 12), false};
  }
  KernelExtents extents() const { return {in * height * width, 0, out * in * 9, 0, out, out * height * width}; }
  int output_count() const { return out * height * width; }
  void fill(CaseRng& rng, const KernelOperands& o) const {
    rng.fill(o.x, in * height * width);
    rng.fill(o.w, out * in * 9);
    rng.fill(o.bias, out);
  }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    V::conv3x3_prelu(o.x, in, height, width, o.w, o.bias, out, 0.1f, residual, y);
  }
  double flops() const { return kernels::ref::conv3x3_prelu_flops<double>(in, height, width, out, residual); }
  void describe(char* text, int size) const {
    std::snprintf(text, size, "conv3x3_prelu %dx%dx%d->%d%s", in, height, width, out, residual ? " residual" : "");
  }
};

// ---- UniEdge's kernels (their own list until UniEdge joins the target digests) ----------------------

namespace kernel_cases {
// A patch graph of `agents` agents x 3 steps at random positions in a square of `side` metres,
// patch first_step .. first_step + 2, built by the reference (so it is one patch_graph can
// produce): into w2 as [rows | neighbours | scratch for the scores], then the positions (agents x 8
// points). Returns the float offset of the positions.
inline int random_patch_graph(CaseRng& rng, int agents, int side, int first_step, float* w2) {
  const int nodes = agents * 3;
  const int xy = (nodes + 1) + nodes * (nodes - 1) + nodes;  // rows, neighbours, scores scratch
  for (int i = 0; i < agents * 8 * 2; ++i) {
    w2[xy + i] = static_cast<float>(rng.next() % 100000u) * (static_cast<float>(side) / 100000.0f);
  }
  kernels::ref::patch_graph(w2 + xy, agents, 8, first_step, 3, 2.0f, 1e-6f, w2, w2 + nodes + 1);
  return xy;
}
inline int patch_graph_floats(int agents) {
  const int nodes = agents * 3;
  return (nodes + 1) + nodes * (nodes - 1) + nodes + agents * 16;
}
}  // namespace kernel_cases

// y = x W^T + b over rows, in place (UniEdge's node transforms).
struct LinearInPlaceCase {
  static constexpr const char* kName = "linear_in_place";
  static constexpr int kModelShapes = 1;
  static constexpr int kHotShape = 0;
  int rows, width;
  bool bias;
  static LinearInPlaceCase model(int n, int) { return {3 * n, 128, true}; }
  static LinearInPlaceCase random(CaseRng& rng, int max_side) {
    return {rng.size(1, max_side), rng.size(1, kernels::ref::kMaxInPlaceWidth), rng.coin()};
  }
  KernelExtents extents() const { return {rows * width, 0, width * width, 0, width, rows * width}; }
  int output_count() const { return rows * width; }
  void fill(CaseRng& rng, const KernelOperands& o) const {
    rng.fill(o.x, rows * width, 10, 3);
    rng.fill(o.w, width * width);
    rng.fill(o.bias, width);
    kernel_cases::pack_linear(o.w, width, width, o.w_packed);
  }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    kernel_cases::copy(o.x, rows * width, y);
    V::linear_in_place(y, rows, width, V::kPackedLinearWeights ? o.w_packed : o.w, bias ? o.bias : nullptr);
  }
  double flops() const { return kernels::ref::linear_in_place_flops<double>(rows, width, bias); }
  void describe(char* text, int size) const { std::snprintf(text, size, "linear_in_place %dx%d", rows, width); }
};

// GATv2 over a random patch graph (xl = x, xr = x2, att = w, bias).
struct Gatv2Case {
  static constexpr const char* kName = "gatv2";
  static constexpr int kModelShapes = 1;
  static constexpr int kHotShape = 0;
  int agents, width, side, first;
  static Gatv2Case model(int n, int) { return {n, 128, 4, 0}; }
  static Gatv2Case random(CaseRng& rng, int max_side) {
    return {rng.size(1, kernel_cases::min_int(max_side, 24)), 8 * rng.size(1, 20), rng.size(1, 8), rng.size(0, 5)};
  }
  KernelExtents extents() const {
    const int nodes = agents * 3;
    return {nodes * width, nodes * width, width, kernel_cases::patch_graph_floats(agents), width, nodes * width};
  }
  int output_count() const { return agents * 3 * width; }
  void fill(CaseRng& rng, const KernelOperands& o) const {
    const int nodes = agents * 3;
    rng.fill(o.x, nodes * width, 5, 2);
    rng.fill(o.x2, nodes * width, 5, 2);
    rng.fill(o.w, width);
    rng.fill(o.bias, width);
    kernel_cases::random_patch_graph(rng, agents, side, first, o.w2);
  }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    const int nodes = agents * 3;
    kernel_cases::copy(o.x2, nodes * width, y);
    V::gatv2(o.x, y, nodes, width, o.w2, o.w2 + nodes + 1, o.w, o.bias, 0.2f, o.w2 + (nodes + 1) + nodes * (nodes - 1));
  }
  double flops() const {
    const int nodes = agents * 3;
    return kernels::ref::gatv2_flops<double>(nodes, nodes * (nodes - 1), width);
  }
  void describe(char* text, int size) const {
    std::snprintf(text, size, "gatv2 %d nodes, width %d, square %d m", agents * 3, width, side);
  }
};

// The doubled-edge scatter over a random patch graph (y = x, slope and intercept in w).
struct EdgeScatterCase {
  static constexpr const char* kName = "edge_scatter";
  static constexpr int kModelShapes = 1;
  static constexpr int kHotShape = 0;
  int agents, width, side, first;
  static EdgeScatterCase model(int n, int) { return {n, 128, 4, 0}; }
  static EdgeScatterCase random(CaseRng& rng, int max_side) {
    return {rng.size(1, kernel_cases::min_int(max_side, 24)), 8 * rng.size(1, 20), rng.size(1, 8), rng.size(0, 5)};
  }
  KernelExtents extents() const {
    return {agents * 3 * width, 0, 4, kernel_cases::patch_graph_floats(agents), 0, agents * 3 * width};
  }
  int output_count() const { return agents * 3 * width; }
  void fill(CaseRng& rng, const KernelOperands& o) const {
    rng.fill(o.x, agents * 3 * width, 5, 2);
    rng.fill(o.w, 4, 0);
    kernel_cases::random_patch_graph(rng, agents, side, first, o.w2);
  }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    const int nodes = agents * 3;
    const int xy = (nodes + 1) + nodes * (nodes - 1) + nodes;
    V::edge_scatter(o.x, width, o.w2 + xy, agents, 8, first, 3, 1e-6f, o.w2, o.w2 + nodes + 1, o.w, o.w + 2, y);
  }
  double flops() const {
    const int nodes = agents * 3;
    return kernels::ref::edge_scatter_flops<double>(nodes * (nodes - 1), width);
  }
  void describe(char* text, int size) const {
    std::snprintf(text, size, "edge_scatter %d nodes, width %d, square %d m", agents * 3, width, side);
  }
};

// z = (bias + y) + ReLU(z), in place (z = x, y = x2).
struct FusionCombineCase {
  static constexpr const char* kName = "fusion_combine";
  static constexpr int kModelShapes = 1;
  static constexpr int kHotShape = 0;
  int rows, width;
  static FusionCombineCase model(int n, int) { return {3 * n, 128}; }
  static FusionCombineCase random(CaseRng& rng, int max_side) { return {rng.size(1, max_side), 8 * rng.size(1, 20)}; }
  KernelExtents extents() const { return {rows * width, rows * width, 0, 0, width, rows * width}; }
  int output_count() const { return rows * width; }
  void fill(CaseRng& rng, const KernelOperands& o) const {
    rng.fill(o.x, rows * width, 20);
    rng.fill(o.x2, rows * width);
    rng.fill(o.bias, width);
  }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    kernel_cases::copy(o.x, rows * width, y);
    V::fusion_combine(y, o.x2, o.bias, rows, width);
  }
  double flops() const { return kernels::ref::fusion_combine_flops<double>(rows, width); }
  void describe(char* text, int size) const { std::snprintf(text, size, "fusion_combine %dx%d", rows, width); }
};

// Row LayerNorm with affine (gamma = w, beta = bias).
struct LayerNormCase {
  static constexpr const char* kName = "layer_norm";
  static constexpr int kModelShapes = 1;
  static constexpr int kHotShape = 0;
  int rows, width;
  static LayerNormCase model(int, int) { return {18, 128}; }
  static LayerNormCase random(CaseRng& rng, int max_side) { return {rng.size(1, max_side), 8 * rng.size(1, 32)}; }
  KernelExtents extents() const { return {rows * width, 0, width, 0, width, rows * width}; }
  int output_count() const { return rows * width; }
  void fill(CaseRng& rng, const KernelOperands& o) const {
    rng.fill(o.x, rows * width, 5, 3);
    rng.fill(o.w, width);
    rng.fill(o.bias, width);
  }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    V::layer_norm(o.x, rows, width, o.w, o.bias, 1e-5f, y);
  }
  double flops() const { return kernels::ref::layer_norm_flops<double>(rows, width); }
  void describe(char* text, int size) const { std::snprintf(text, size, "layer_norm %dx%d", rows, width); }
};

// One LayerNorm over a whole graph's rows x width, in place.
struct LayerNormAllCase {
  static constexpr const char* kName = "layer_norm_all";
  static constexpr int kModelShapes = 1;
  static constexpr int kHotShape = 0;
  int rows, width;
  static LayerNormAllCase model(int n, int) { return {3 * n, 128}; }
  static LayerNormAllCase random(CaseRng& rng, int max_side) {
    return {rng.size(1, 3 * max_side), 8 * rng.size(1, 20)};
  }
  KernelExtents extents() const { return {rows * width, 0, 0, 0, 0, rows * width}; }
  int output_count() const { return rows * width; }
  void fill(CaseRng& rng, const KernelOperands& o) const { rng.fill(o.x, rows * width, 5, 3); }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    kernel_cases::copy(o.x, rows * width, y);
    V::layer_norm_all(y, rows, width, 1e-5f);
  }
  double flops() const { return kernels::ref::layer_norm_all_flops<double>(rows, width); }
  void describe(char* text, int size) const { std::snprintf(text, size, "layer_norm_all %dx%d", rows, width); }
};

// The Hodge-Laguerre basis over a random sparse edge graph (x, the graph's rows and sources in
// w2, its weights in w): up to kMaxDegree entries per row, sources drawn with repeats.
struct HodgeLaguerreCase {
  static constexpr const char* kName = "hodge_laguerre";
  static constexpr int kModelShapes = 1;
  static constexpr int kHotShape = 0;
  static constexpr int kMaxDegree = 8;
  int count, width, terms;
  static HodgeLaguerreCase model(int n, int) { return {2 * n, 128, 3}; }
  static HodgeLaguerreCase random(CaseRng& rng, int max_side) {
    return {rng.size(1, max_side), 8 * rng.size(1, 8), rng.size(1, 4)};
  }
  KernelExtents extents() const {
    return {count * width, 0, count * kMaxDegree, (count + 1) + count * kMaxDegree, 0, terms * count * width};
  }
  int output_count() const { return terms * count * width; }
  void fill(CaseRng& rng, const KernelOperands& o) const {
    rng.fill(o.x, count * width, 5, 2);
    float* rows = o.w2;
    float* sources = o.w2 + count + 1;
    int entries = 0;
    rows[0] = 0.0f;
    for (int e = 0; e < count; ++e) {
      const int degree = rng.size(0, kernel_cases::min_int(count, kMaxDegree));
      for (int j = 0; j < degree; ++j) sources[entries++] = static_cast<float>(rng.size(0, count - 1));
      rows[e + 1] = static_cast<float>(entries);
    }
    rng.fill(o.w, entries);
  }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    V::hodge_laguerre(o.x, count, width, o.w2, o.w2 + count + 1, o.w, terms, y);
  }
  double flops() const {
    // The hot shape's expected entries (half the maximum degree per row) for scale.
    return kernels::ref::hodge_laguerre_flops<double>(count, count * kMaxDegree / 2, width, terms);
  }
  void describe(char* text, int size) const {
    std::snprintf(text, size, "hodge_laguerre %d edges, width %d, K = %d", count, width, terms);
  }
};

// Attention's weighted values (probs = x, values = x2).
struct AttentionContextCase {
  static constexpr const char* kName = "attention_context";
  static constexpr int kModelShapes = 1;
  static constexpr int kHotShape = 0;
  int len, heads, head_dim;
  static AttentionContextCase model(int, int) { return {18, 4, 32}; }
  static AttentionContextCase random(CaseRng& rng, int max_side) {
    const int heads = rng.size(1, 4);
    return {rng.size(1, max_side), heads, rng.coin() ? 8 * rng.size(1, 8) : rng.size(1, 64)};
  }
  KernelExtents extents() const { return {heads * len * len, len * heads * head_dim, 0, 0, 0, len * heads * head_dim}; }
  int output_count() const { return len * heads * head_dim; }
  void fill(CaseRng& rng, const KernelOperands& o) const {
    rng.fill(o.x, heads * len * len, 10);
    rng.fill(o.x2, len * heads * head_dim, 5, 2);
  }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    V::attention_context(o.x, o.x2, len, heads, head_dim, y);
  }
  double flops() const { return kernels::ref::attention_context_flops<double>(len, heads, head_dim); }
  void describe(char* text, int size) const {
    std::snprintf(text, size, "attention_context len %d, %d heads of %d", len, heads, head_dim);
  }
};

// Soft-DTW of a query (x) against a batch of series (x2). The model shape is UniEdge's retrieval: an
// 8-point feature against n goal-database entries (goals::nearest_entries passes chunks of 64).
struct SoftDtwCase {
  static constexpr const char* kName = "soft_dtw_batch";
  static constexpr int kModelShapes = 1;
  static constexpr int kHotShape = 0;
  int query_len, series_len, count;
  float gamma;
  static SoftDtwCase model(int n, int) { return {8, 8, n, 2.0f}; }
  static SoftDtwCase random(CaseRng& rng, int max_side) {
    const int limit = kernel_cases::min_int(max_side, kernels::ref::kMaxSoftDtwLength);
    return {rng.size(1, limit), rng.size(1, limit), rng.size(1, 2 * max_side),
            0.25f * static_cast<float>(rng.size(1, 16))};
  }
  KernelExtents extents() const { return {2 * query_len, 2 * series_len * count, 0, 0, 0, count}; }
  int output_count() const { return count; }
  void fill(CaseRng& rng, const KernelOperands& o) const {
    // Some points 1e4 apart: quotients far below exp's range, the lanes' raised path.
    rng.fill(o.x, 2 * query_len, 5, 3);
    rng.fill(o.x2, 2 * series_len * count, 5, 3);
  }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    V::soft_dtw_batch(o.x, query_len, o.x2, series_len, count, gamma, y);
  }
  double flops() const { return kernels::ref::soft_dtw_batch_flops<double>(count, query_len, series_len); }
  void describe(char* text, int size) const {
    std::snprintf(text, size, "soft_dtw_batch %dx%d points, %d series", query_len, series_len, count);
  }
};

// GELU with the exact erf, in place: the FFN's 18 tokens x 256 at the model shape; values up to
// 1e4 and exact zeros mixed in (every range of erf).
struct GeluErfCase {
  static constexpr const char* kName = "gelu_erf";
  static constexpr int kModelShapes = 1;
  static constexpr int kHotShape = 0;
  int count;
  static GeluErfCase model(int, int) { return {18 * 256}; }
  static GeluErfCase random(CaseRng& rng, int max_side) { return {rng.size(1, 16 * max_side)}; }
  KernelExtents extents() const { return {count, 0, 0, 0, 0, count}; }
  int output_count() const { return count; }
  void fill(CaseRng& rng, const KernelOperands& o) const { rng.fill(o.x, count, 5, 5); }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    kernel_cases::copy(o.x, count, y);
    V::gelu_erf(y, count);
  }
  double flops() const { return kernels::ref::gelu_erf_flops<double>(count); }
  void describe(char* text, int size) const { std::snprintf(text, size, "gelu_erf %d", count); }
};

// The list: X(Case) for every hand-tuned kernel, in fast.hpp's order.
// The element-wise kernels, on the generated models' shapes: rows of 16 (the SGCN family's hidden
// width) and the (rows, 16) blocks they copy between strided tiles. Outputs start as a copy of x2,
// so the elements a kernel must leave alone are compared too; `alias` runs the in-place kernels
// with x == y, which the reference allows. That copy is part of run(), so these cases are not in
// the benchmarks (the profiler, scripts/target-profile.sh, counts the kernels inside the models).
struct CopyRowsCase {
  static constexpr const char* kName = "copy_rows";
  static constexpr int kModelShapes = 1;
  static constexpr int kHotShape = 0;
  int rows, cols, x_stride, y_stride;
  static CopyRowsCase model(int n, int) { return {n, 16, 16, 128}; }
  static CopyRowsCase random(CaseRng& rng, int max_side) {
    const int cols = rng.size(1, 2 * max_side);
    return {rng.size(1, max_side), cols, cols + rng.size(0, 5), cols + rng.size(0, 5)};
  }
  KernelExtents extents() const { return {rows * x_stride, rows * y_stride, 0, 0, 0, rows * y_stride}; }
  int output_count() const { return rows * y_stride; }
  void fill(CaseRng& rng, const KernelOperands& o) const {
    rng.fill(o.x, rows * x_stride);
    rng.fill(o.x2, rows * y_stride);
  }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    kernel_cases::copy(o.x2, rows * y_stride, y);
    V::copy_rows(o.x, rows, cols, x_stride, y, y_stride);
  }
  double flops() const { return 0.0; }
  void describe(char* text, int size) const {
    std::snprintf(text, size, "copy_rows %dx%d, strides %d, %d", rows, cols, x_stride, y_stride);
  }
};

// y += x (kAxpy false) or y += a x.
template <bool kAxpy>
struct ElementwiseSumCase {
  static constexpr const char* kName = kAxpy ? "axpy" : "add";
  static constexpr int kModelShapes = 1;
  static constexpr int kHotShape = 0;
  int count;
  bool alias;
  static ElementwiseSumCase model(int n, int) { return {16 * n, false}; }
  static ElementwiseSumCase random(CaseRng& rng, int max_side) {
    return {rng.size(1, 4 * max_side), rng.size(0, 3) == 0};
  }
  KernelExtents extents() const { return {count, count, 1, 0, 0, count}; }
  int output_count() const { return count; }
  void fill(CaseRng& rng, const KernelOperands& o) const {
    rng.fill(o.x, count, 10, 3);
    rng.fill(o.x2, count, 10, 3);
    rng.fill(o.w, 1);
  }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    kernel_cases::copy(o.x2, count, y);
    const float* x = alias ? y : o.x;
    if constexpr (kAxpy) {
      V::axpy(y, o.w[0], x, count);
    } else {
      V::add(y, x, count);
    }
  }
  double flops() const { return (kAxpy ? 2.0 : 1.0) * count; }
  void describe(char* text, int size) const {
    std::snprintf(text, size, "%s %d%s", kName, count, alias ? " in place" : "");
  }
};
using AddCase = ElementwiseSumCase<false>;
using AxpyCase = ElementwiseSumCase<true>;

// zero(y, count) in the middle of x2's copy.
struct ZeroCase {
  static constexpr const char* kName = "zero";
  static constexpr int kModelShapes = 1;
  static constexpr int kHotShape = 0;
  int first, count;
  static ZeroCase model(int n, int) { return {0, 4 * 128 * n}; }
  static ZeroCase random(CaseRng& rng, int max_side) { return {rng.size(0, 7), rng.size(1, 4 * max_side)}; }
  KernelExtents extents() const { return {0, first + count + 3, 0, 0, 0, first + count + 3}; }
  int output_count() const { return first + count + 3; }
  void fill(CaseRng& rng, const KernelOperands& o) const { rng.fill(o.x2, first + count + 3); }
  template <class V>
  void run(const KernelOperands& o, float* y) const {
    kernel_cases::copy(o.x2, first + count + 3, y);
    V::zero(y + first, count);
  }
  double flops() const { return 0.0; }
  void describe(char* text, int size) const { std::snprintf(text, size, "zero %d at %d", count, first); }
};

// clang-format off
#define TRAJMICRO_KERNEL_CASES(X) \
  X(LinearCase) \
  X(LinearPreluCase) \
  X(AttentionScoresCase) \
  X(Conv1x1Case) \
  X(FusionChannelCase) \
  X(AsymmetricConvCase) \
  X(SoftmaxRowsCase) \
  X(SigmoidCase) \
  X(ZeroSoftmaxCase) \
  X(MaskAdaptiveCase) \
  X(AggregateCase) \
  X(Conv3x3PreluCase) \
  X(LinearInPlaceCase) \
  X(Gatv2Case) \
  X(EdgeScatterCase) \
  X(FusionCombineCase) \
  X(LayerNormCase) \
  X(LayerNormAllCase) \
  X(AttentionContextCase) \
  X(HodgeLaguerreCase) \
  X(SoftDtwCase) \
  X(GeluErfCase)
// The element-wise kernels: a list of their own, so that the digest of the cases above
// (tests/target) stays comparable with earlier builds.
#define TRAJMICRO_ELEMENTWISE_CASES(X) \
  X(CopyRowsCase) \
  X(AddCase) \
  X(AxpyCase) \
  X(ZeroCase)
// clang-format on

}  // namespace trajmicro::test

#include "kernel_checks.hpp"

#include "../support/fnv1a.hpp"
#include "trajmicro/kernels/fast.hpp"
#include "trajmicro/kernels/reference.hpp"

namespace trajmicro::target {
namespace {

using test::Fnv1a;

namespace fast = kernels::fast;
namespace ref = kernels::ref;

constexpr int kMaxSide = 33;                        // images and agent sets up to 33
constexpr int kMaxItems = 4 * kMaxSide * kMaxSide;  // (4, 33, 33)
constexpr int kMaxMatrix = 64 * 64;

// Static: far too large for a firmware stack.
float g_a[kMaxItems], g_b[kMaxItems], g_w[kMaxMatrix], g_w_io[kMaxMatrix], g_bias[64];
float g_want[kMaxItems], g_got[kMaxItems];

// xorshift32: the same pseudo-random cases on every target.
class Cases {
 public:
  std::uint32_t next() {
    state_ ^= state_ << 13;
    state_ ^= state_ >> 17;
    state_ ^= state_ << 5;
    return state_;
  }
  int size(int lo, int hi) { return lo + static_cast<int>(next() % static_cast<std::uint32_t>(hi - lo + 1)); }
  // Values in (-2, 2) with exact zeros and negative zeros, `zero_percent` of them zeros.
  void fill(float* v, int count, int zero_percent = 10) {
    for (int i = 0; i < count; ++i) {
      const std::uint32_t r = next();
      if (static_cast<int>(r % 100u) < zero_percent) {
        v[i] = (r & 256u) != 0u ? -0.0f : 0.0f;
      } else {
        v[i] = static_cast<float>(static_cast<std::int32_t>(r >> 8) - (1 << 23)) / static_cast<float>(1 << 22);
      }
    }
  }

 private:
  std::uint32_t state_ = 0x2545f491u;
};

// Folds the fast output into the digest and counts bit differences from the reference's.
class Compare {
 public:
  void add(const float* want, const float* got, int count) {
    for (int i = 0; i < count; ++i) {
      std::uint32_t a, b;
      std::memcpy(&a, &want[i], sizeof a);
      std::memcpy(&b, &got[i], sizeof b);
      mismatches_ += a != b;
      hash_.add_float(got[i]);
    }
  }
  std::uint32_t digest() const { return mismatches_ == 0 ? hash_.value() : 0u; }

 private:
  Fnv1a hash_;
  int mismatches_ = 0;
};

// PyTorch's (out, in) weights transposed into the fast kernels' (in, out).
void pack(const float* w, int out, int in, float* w_io) {
  for (int o = 0; o < out; ++o) {
    for (int k = 0; k < in; ++k) w_io[k * out + o] = w[o * in + k];
  }
}

}  // namespace

std::uint32_t fast_kernels_digest() {
  Cases c;
  Compare cmp;
  constexpr int kTrials = 12;
  for (int trial = 0; trial < kTrials; ++trial) {
    // linear / linear_prelu: the model's widths (5, 16, 64) and random ones.
    const int outs[] = {5, 16, 64, c.size(1, 64)};
    const int rows = c.size(1, kMaxSide), in = c.size(1, 64), out = outs[trial % 4];
    c.fill(g_a, rows * in);
    c.fill(g_w, out * in);
    c.fill(g_bias, out);
    pack(g_w, out, in, g_w_io);
    ref::linear(g_a, rows, in, in, g_w, g_bias, out, g_want);
    fast::linear(g_a, rows, in, in, g_w_io, g_bias, out, g_got);
    cmp.add(g_want, g_got, rows * out);
    ref::linear_prelu(g_a, rows, in, g_w, trial % 2 ? g_bias : nullptr, out, -0.25f, g_want);
    fast::linear_prelu(g_a, rows, in, g_w_io, trial % 2 ? g_bias : nullptr, out, -0.25f, g_got);
    cmp.add(g_want, g_got, rows * out);

    // aggregate over a sparse adjacency: 2, 8, 16 features (SGCN, MC-SGCN, hidden) and random.
    const int features_of[] = {2, 8, 16, c.size(1, 16)};
    const int len = c.size(1, kMaxSide), features = features_of[trial % 4];
    c.fill(g_a, rows * len, 50);
    c.fill(g_b, len * features);
    ref::aggregate(g_a, rows, len, g_b, features, features, g_want);
    fast::aggregate(g_a, rows, len, g_b, features, features, g_got);
    cmp.add(g_want, g_got, rows * features);

    // TCN convolution: the model's 12 x 4 x 16 (first layer 8 in) and random shapes.
    const bool tcn = trial % 2 == 0;
    const int ci = tcn ? (trial % 4 == 0 ? 8 : 12) : c.size(1, 12), height = tcn ? 4 : c.size(1, 6);
    const int width = tcn ? 16 : c.size(1, 20), co = tcn ? 12 : c.size(1, 12);
    c.fill(g_a, ci * height * width);
    c.fill(g_w, co * ci * 9);
    c.fill(g_bias, co);
    const bool residual = tcn && ci == co;
    ref::conv3x3_prelu(g_a, ci, height, width, g_w, g_bias, co, 0.1f, residual, g_want);
    fast::conv3x3_prelu(g_a, ci, height, width, g_w, g_bias, co, 0.1f, residual, g_got);
    cmp.add(g_want, g_got, co * height * width);

    // Interaction-mask layer, fusion, sigmoid and adaptive mask on (4, side, side) images.
    const int side = trial < 3 ? 8 * (trial + 1) : c.size(1, kMaxSide);
    const int items = 4 * side * side;
    c.fill(g_a, items);
    c.fill(g_w, 48);
    c.fill(g_b, 48);
    c.fill(g_bias, 4);
    ref::asymmetric_conv(g_a, 4, side, side, g_w, g_b, g_bias, 0.2f, g_want);
    fast::asymmetric_conv(g_a, 4, side, side, g_w, g_b, g_bias, 0.2f, g_got);
    cmp.add(g_want, g_got, items);
    const int plane = side * side;
    ref::fusion_channel(g_a, 4, plane, plane, g_w, g_bias, -0.3f, trial % 4, g_want);
    fast::fusion_channel(g_a, 4, plane, plane, g_w, g_bias, -0.3f, trial % 4, g_got);
    cmp.add(g_want, g_got, plane);
    for (int i = 0; i < items; ++i) g_want[i] = g_got[i] = 8.0f * g_a[i];
    ref::sigmoid(g_want, items);
    fast::sigmoid(g_got, items);
    cmp.add(g_want, g_got, items);
    ref::mask_adaptive(g_want, 4, side, side);
    fast::mask_adaptive(g_got, 4, side, side);
    cmp.add(g_want, g_got, items);

    // Attention scores with their softmax, and ZeroSoftmax against a sparse mask.
    c.fill(g_a, side * 64);
    c.fill(g_b, side * 64);
    ref::attention_scores(g_a, g_b, side, 4, 16, 8.0f, g_want);
    fast::attention_scores(g_a, g_b, side, 4, 16, 8.0f, g_got);
    cmp.add(g_want, g_got, items);
    c.fill(g_a, items);
    c.fill(g_b, items, 50);
    for (int i = 0; i < items; ++i) g_a[i] *= 4.0f;
    ref::zero_softmax(g_a, g_b, 4 * side, side, g_want);
    fast::zero_softmax(g_a, g_b, 4 * side, side, g_got);
    cmp.add(g_want, g_got, items);
  }
  return cmp.digest();
}

}  // namespace trajmicro::target

// Every hand-tuned kernel (fast.hpp) against its scalar reference, bit for bit, on random shapes
// (including the edge widths 1, 2 and odd sizes that leave SIMD remainders) and random values with
// exact zeros, negative zeros and values of very different magnitudes mixed in.
#include "trajmicro/kernels/fast.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "trajmicro/kernels/reference.hpp"

namespace trajmicro {
namespace {

namespace ref = kernels::ref;
namespace fast = kernels::fast;

class Values {
 public:
  explicit Values(std::uint32_t seed) : rng_(seed) {}
  std::vector<float> make(int count, double zero_fraction = 0.1) {
    std::vector<float> v(static_cast<std::size_t>(count));
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::uniform_real_distribution<double> pick(0.0, 1.0);
    for (float& x : v) {
      const double p = pick(rng_);
      if (p < zero_fraction / 2)
        x = 0.0f;
      else if (p < zero_fraction)
        x = -0.0f;
      else if (p < zero_fraction + 0.05)
        x = u(rng_) * 1.0e4f;
      else
        x = u(rng_);
    }
    return v;
  }
  int size(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }

 private:
  std::mt19937 rng_;
};

std::size_t bit_mismatches(const std::vector<float>& a, const std::vector<float>& b) {
  std::size_t bad = 0;
  for (std::size_t i = 0; i < a.size(); ++i) bad += std::memcmp(&a[i], &b[i], sizeof(float)) != 0;
  return bad;
}

std::vector<float> transpose(const std::vector<float>& w, int out, int in) {
  std::vector<float> t(w.size());
  for (int o = 0; o < out; ++o) {
    for (int k = 0; k < in; ++k) t[static_cast<std::size_t>(k * out + o)] = w[static_cast<std::size_t>(o * in + k)];
  }
  return t;
}

constexpr int kTrials = 60;

TEST(FastKernels, LinearAndLinearPrelu) {
  Values v(1);
  for (int trial = 0; trial < kTrials; ++trial) {
    const bool narrow = trial % 3 == 0;  // out < 16: the padded-weight path (the output head is 16 -> 5)
    const int rows = v.size(1, 60), in = narrow ? v.size(1, 32) : v.size(1, 64);
    const int out = narrow ? v.size(1, 15) : v.size(1, 64), stride = in + v.size(0, 3);
    const auto x = v.make(rows * stride), w = v.make(out * in), b = v.make(out);
    const auto w_io = transpose(w, out, in);
    std::vector<float> want(static_cast<std::size_t>(rows * out)), got(want.size(), 7.0f);
    ref::linear(x.data(), rows, in, stride, w.data(), trial % 2 ? b.data() : nullptr, out, want.data());
    fast::linear(x.data(), rows, in, stride, w_io.data(), trial % 2 ? b.data() : nullptr, out, got.data());
    EXPECT_EQ(bit_mismatches(want, got), 0u) << rows << "x" << in << "->" << out;
    const auto xc = v.make(rows * in);
    ref::linear_prelu(xc.data(), rows, in, w.data(), nullptr, out, 0.25f, want.data());
    fast::linear_prelu(xc.data(), rows, in, w_io.data(), nullptr, out, 0.25f, got.data());
    EXPECT_EQ(bit_mismatches(want, got), 0u);
  }
}

TEST(FastKernels, AttentionScores) {
  Values v(2);
  for (int trial = 0; trial < kTrials; ++trial) {
    const int len = v.size(1, 70), heads = 4, head_dim = 16;
    const auto q = v.make(len * heads * head_dim, 0.0), k = v.make(len * heads * head_dim, 0.0);
    std::vector<float> want(static_cast<std::size_t>(heads * len * len)), got(want.size());
    ref::attention_scores(q.data(), k.data(), len, heads, head_dim, 8.0f, want.data());
    fast::attention_scores(q.data(), k.data(), len, heads, head_dim, 8.0f, got.data());
    EXPECT_EQ(bit_mismatches(want, got), 0u) << "len " << len;
  }
}

TEST(FastKernels, Conv1x1AndFusionChannel) {
  Values v(3);
  for (int trial = 0; trial < kTrials; ++trial) {
    const int in = v.size(1, 8), out = v.size(1, 8), plane = v.size(1, 300), xs = plane + v.size(0, 5);
    const auto x = v.make(in * xs), w = v.make(out * in), b = v.make(out);
    std::vector<float> want(static_cast<std::size_t>(out * plane)), got(want.size());
    ref::conv1x1(x.data(), in, xs, plane, w.data(), trial % 2 ? b.data() : nullptr, out, plane, want.data());
    fast::conv1x1(x.data(), in, xs, plane, w.data(), trial % 2 ? b.data() : nullptr, out, plane, got.data());
    EXPECT_EQ(bit_mismatches(want, got), 0u);
    const auto wf = v.make(in * in), bf = v.make(in);
    const int c = v.size(0, in - 1);
    std::vector<float> want1(static_cast<std::size_t>(plane)), got1(want1.size());
    ref::fusion_channel(x.data(), in, xs, plane, wf.data(), bf.data(), -0.3f, c, want1.data());
    fast::fusion_channel(x.data(), in, xs, plane, wf.data(), bf.data(), -0.3f, c, got1.data());
    EXPECT_EQ(bit_mismatches(want1, got1), 0u);
  }
}

TEST(FastKernels, AsymmetricConv) {
  Values v(4);
  for (int trial = 0; trial < kTrials; ++trial) {
    const int height = v.size(1, 40), width = v.size(1, 40);
    const auto x = v.make(4 * height * width), w31 = v.make(4 * 4 * 3), w13 = v.make(4 * 4 * 3), b = v.make(4);
    std::vector<float> want(x.size()), got(x.size());
    ref::asymmetric_conv(x.data(), 4, height, width, w31.data(), w13.data(), b.data(), 0.2f, want.data());
    fast::asymmetric_conv(x.data(), 4, height, width, w31.data(), w13.data(), b.data(), 0.2f, got.data());
    EXPECT_EQ(bit_mismatches(want, got), 0u) << height << "x" << width;
  }
}

TEST(FastKernels, AggregateSkippingZerosIsExact) {
  Values v(5);
  for (int trial = 0; trial < kTrials; ++trial) {
    const int rows = v.size(1, 64), len = v.size(1, 64), features = v.size(1, 16), xs = features + v.size(0, 4);
    const auto z = v.make(rows * len, 0.6), x = v.make(len * xs);  // mostly zeros, like a sparse mask
    std::vector<float> want(static_cast<std::size_t>(rows * features)), got(want.size());
    ref::aggregate(z.data(), rows, len, x.data(), xs, features, want.data());
    fast::aggregate(z.data(), rows, len, x.data(), xs, features, got.data());
    EXPECT_EQ(bit_mismatches(want, got), 0u);
  }
}

TEST(FastKernels, Conv3x3Prelu) {
  Values v(6);
  for (int trial = 0; trial < kTrials; ++trial) {
    const bool tcn = trial % 2 == 0;  // the TCN shape (width 16, compile-time path) or a random one
    const int in = tcn ? 12 : v.size(1, 12), height = tcn ? 4 : v.size(1, 9), width = tcn ? 16 : v.size(1, 33);
    const int out = tcn ? 12 : v.size(1, 12);
    const bool residual = tcn && trial % 4 == 0;
    const auto x = v.make(in * height * width), w = v.make(out * in * 9), b = v.make(out);
    std::vector<float> want(static_cast<std::size_t>(out * height * width)), got(want.size());
    ref::conv3x3_prelu(x.data(), in, height, width, w.data(), b.data(), out, 0.1f, residual, want.data());
    fast::conv3x3_prelu(x.data(), in, height, width, w.data(), b.data(), out, 0.1f, residual, got.data());
    EXPECT_EQ(bit_mismatches(want, got), 0u) << in << "x" << height << "x" << width << "->" << out;
  }
}

// Values up to +-100 (some exponentials leave exp's common range, so whole vectors take the
// scalar path) and up to 1e4 from Values::make, exact zeros and negative zeros included.
TEST(FastKernels, SoftmaxSigmoidZeroSoftmax) {
  Values v(7);
  for (int trial = 0; trial < kTrials; ++trial) {
    const int rows = v.size(1, 9), len = v.size(1, 70);
    auto x = v.make(rows * len);
    for (std::size_t i = 0; i < x.size(); i += 7) x[i] *= 100.0f;
    const auto m = v.make(rows * len, 0.5);  // a sparse mask
    std::vector<float> want = x, got = x;
    for (int r = 0; r < rows; ++r) {
      ref::softmax_row(want.data() + r * len, len);
      fast::softmax_row(got.data() + r * len, len);
    }
    EXPECT_EQ(bit_mismatches(want, got), 0u) << "softmax " << rows << "x" << len;
    got = x;  // all rows in one call: four at a time, then the rest
    fast::softmax_rows(got.data(), rows, len);
    EXPECT_EQ(bit_mismatches(want, got), 0u) << "softmax_rows " << rows << "x" << len;
    want = x;
    got = x;
    ref::sigmoid(want.data(), rows * len);
    fast::sigmoid(got.data(), rows * len);
    EXPECT_EQ(bit_mismatches(want, got), 0u) << "sigmoid " << rows * len;
    ref::zero_softmax(x.data(), m.data(), rows, len, want.data());
    fast::zero_softmax(x.data(), m.data(), rows, len, got.data());
    EXPECT_EQ(bit_mismatches(want, got), 0u) << "zero_softmax " << rows << "x" << len;
    got = x;  // in place, as the generated temporal branch calls it
    fast::zero_softmax(got.data(), m.data(), rows, len, got.data());
    EXPECT_EQ(bit_mismatches(want, got), 0u) << "zero_softmax in place " << rows << "x" << len;
  }
}

// The maximum of a row whose largest entries are a -0 and a +0, at every pair of positions in the
// first 16: the SIMD running maximum (one per lane, then across the lanes) may keep the other zero
// than the reference's first one, which must not change the softmax.
TEST(FastKernels, SoftmaxWithSignedZeroMaximum) {
  for (int len : {8, 9, 16, 17, 33}) {
    const int span = len < 16 ? len : 16;
    for (int minus = 0; minus < span; ++minus) {
      for (int plus = 0; plus < span; ++plus) {
        if (plus == minus) continue;
        std::vector<float> x(static_cast<std::size_t>(len));
        for (int j = 0; j < len; ++j) x[static_cast<std::size_t>(j)] = -0.25f * static_cast<float>(j % 5 + 1);
        x[static_cast<std::size_t>(minus)] = -0.0f;
        x[static_cast<std::size_t>(plus)] = 0.0f;
        std::vector<float> want = x, got = x;
        ref::softmax_row(want.data(), len);
        fast::softmax_row(got.data(), len);
        EXPECT_EQ(bit_mismatches(want, got), 0u) << len << " -0 at " << minus << ", +0 at " << plus;
      }
    }
  }
}

TEST(FastKernels, MaskAdaptive) {
  Values v(8);
  for (int trial = 0; trial < kTrials; ++trial) {
    const int heads = trial % 5 == 0 ? v.size(1, 6) : 4, rows = v.size(1, 40), cols = v.size(1, 40);
    auto m = v.make(heads * rows * cols);
    for (std::size_t i = 0; i < m.size(); i += 3) m[i] = m[i] * m[i] / (1.0f + m[i] * m[i]);  // sigmoid-like, in [0, 1)
    if (trial % 7 == 0) {                                                                     // ties with the mean
      for (int p = 0; p < rows * cols; p += 2) {
        for (int h = 0; h < heads; ++h) m[static_cast<std::size_t>(h * rows * cols + p)] = 0.5f;
      }
    }
    std::vector<float> want = m, got = m;
    ref::mask_adaptive(want.data(), heads, rows, cols);
    fast::mask_adaptive(got.data(), heads, rows, cols);
    EXPECT_EQ(bit_mismatches(want, got), 0u) << heads << "x" << rows << "x" << cols;
  }
}

}  // namespace
}  // namespace trajmicro

// The body of the kernel sweep tests, included by kernel_sweep_fast_test.cpp (namespace fast: this
// machine's code paths) and kernel_sweep_scalar_blocks_test.cpp (namespace scalar_blocks: the
// Cortex-M code paths, built on the host). Every kernel the generated models call, against its
// reference, bit for bit, at sizes that straddle every block and tile (1, 2, around 4, 8, 16 and
// 32, and 64 = the largest MaxAgents the tests generate), with the first mismatching index
// printed. Before including: fast.hpp with TRAJMICRO_FAST_NAMESPACE set, and SWEEP_SUITE.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "trajmicro/kernels/reference.hpp"

namespace trajmicro {
namespace {

namespace ref = kernels::ref;
namespace variant = kernels::TRAJMICRO_FAST_NAMESPACE;

const int kSweep[] = {1, 2, 3, 4, 5, 7, 8, 9, 15, 16, 17, 31, 32, 33, 63, 64};

std::vector<float> values(std::mt19937& rng, int count, double zero_fraction = 0.1) {
  std::vector<float> v(static_cast<std::size_t>(count));
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::uniform_real_distribution<double> pick(0.0, 1.0);
  for (float& x : v) {
    const double p = pick(rng);
    x = p < zero_fraction / 2 ? 0.0f : p < zero_fraction ? -0.0f : u(rng);
  }
  return v;
}

::testing::AssertionResult same_bits(const std::vector<float>& want, const std::vector<float>& got) {
  if (want.size() != got.size()) return ::testing::AssertionFailure() << "sizes differ";
  for (std::size_t i = 0; i < want.size(); ++i) {
    std::uint32_t a, b;
    std::memcpy(&a, &want[i], sizeof a);
    std::memcpy(&b, &got[i], sizeof b);
    if (a != b) {
      char text[160];
      std::snprintf(text, sizeof text,
                    "first mismatch at index %zu of %zu: reference %.9g (0x%08x), variant %.9g (0x%08x)", i,
                    want.size(), static_cast<double>(want[i]), a, static_cast<double>(got[i]), b);
      return ::testing::AssertionFailure() << text;
    }
  }
  return ::testing::AssertionSuccess();
}

std::vector<float> transpose(const std::vector<float>& w, int out, int in) {
  std::vector<float> t(w.size());
  for (int o = 0; o < out; ++o) {
    for (int k = 0; k < in; ++k) t[static_cast<std::size_t>(k * out + o)] = w[static_cast<std::size_t>(o * in + k)];
  }
  return t;
}

std::vector<float> zeros(int count) { return std::vector<float>(static_cast<std::size_t>(count), 0.0f); }

TEST(SWEEP_SUITE, LinearAndLinearPrelu) {
  std::mt19937 rng(1);
  const int shapes[][2] = {{2, 64}, {6, 64}, {64, 64}, {3, 64}, {8, 16}, {2, 16}, {16, 16}, {16, 5}, {5, 24}};
  for (int rows : kSweep) {
    for (const auto& [in, out] : shapes) {
      const int stride = in + 3;  // rows of the model input are strided
      const auto x = values(rng, rows * stride), w = values(rng, out * in), b = values(rng, out);
      auto want = zeros(rows * out), got = zeros(rows * out);
      ref::linear(x.data(), rows, in, stride, w.data(), b.data(), out, want.data());
      variant::linear(x.data(), rows, in, stride, transpose(w, out, in).data(), b.data(), out, got.data());
      EXPECT_TRUE(same_bits(want, got)) << "linear rows " << rows << " " << in << " -> " << out;
      ref::linear_prelu(x.data(), rows, in, w.data(), nullptr, out, 0.25f, want.data());
      variant::linear_prelu(x.data(), rows, in, transpose(w, out, in).data(), nullptr, out, 0.25f, got.data());
      EXPECT_TRUE(same_bits(want, got)) << "linear_prelu rows " << rows << " " << in << " -> " << out;
    }
  }
}

TEST(SWEEP_SUITE, AttentionScores) {
  std::mt19937 rng(2);
  for (int len : kSweep) {
    const auto q = values(rng, len * 64, 0.0), k = values(rng, len * 64, 0.0);
    auto want = zeros(4 * len * len), got = zeros(4 * len * len);
    ref::attention_scores(q.data(), k.data(), len, 4, 16, 8.0f, want.data());
    variant::attention_scores(q.data(), k.data(), len, 4, 16, 8.0f, got.data());
    EXPECT_TRUE(same_bits(want, got)) << "len " << len;
  }
}

TEST(SWEEP_SUITE, FusionAndAsymmetricConv) {
  std::mt19937 rng(3);
  for (int n : kSweep) {
    const int plane = n * n;
    const auto x = values(rng, 8 * 4 * plane), w = values(rng, 64), b = values(rng, 8);
    for (int c : {0, 3, 7}) {
      auto want = zeros(plane), got = zeros(plane);
      ref::fusion_channel(x.data(), 8, 4 * plane, plane, w.data(), b.data(), 0.2f, c, want.data());
      variant::fusion_channel(x.data(), 8, 4 * plane, plane, w.data(), b.data(), 0.2f, c, got.data());
      EXPECT_TRUE(same_bits(want, got)) << "fusion_channel n " << n << " c " << c;
    }
    const auto img = values(rng, 4 * plane), w31 = values(rng, 48), w13 = values(rng, 48), b13 = values(rng, 4);
    auto want = zeros(4 * plane), got = zeros(4 * plane);
    ref::asymmetric_conv(img.data(), 4, n, n, w31.data(), w13.data(), b13.data(), 0.3f, want.data());
    variant::asymmetric_conv(img.data(), 4, n, n, w31.data(), w13.data(), b13.data(), 0.3f, got.data());
    EXPECT_TRUE(same_bits(want, got)) << "asymmetric_conv " << n << " x " << n;
  }
}

TEST(SWEEP_SUITE, Conv3x3Prelu) {
  std::mt19937 rng(4);
  const int tcn[][2] = {{8, 12}, {12, 12}};  // the TCN's layers on (4, 16) images
  for (const auto& [in, out] : tcn) {
    for (bool residual : {false, true}) {
      if (residual && in != out) continue;
      const auto x = values(rng, in * 64), w = values(rng, out * in * 9), b = values(rng, out);
      auto want = zeros(out * 64), got = zeros(out * 64);
      ref::conv3x3_prelu(x.data(), in, 4, 16, w.data(), b.data(), out, 0.1f, residual, want.data());
      variant::conv3x3_prelu(x.data(), in, 4, 16, w.data(), b.data(), out, 0.1f, residual, got.data());
      EXPECT_TRUE(same_bits(want, got)) << "TCN " << in << " -> " << out;
    }
  }
  for (int width : kSweep) {
    const auto x = values(rng, 3 * 5 * width), w = values(rng, 2 * 3 * 9), b = values(rng, 2);
    auto want = zeros(2 * 5 * width), got = zeros(2 * 5 * width);
    ref::conv3x3_prelu(x.data(), 3, 5, width, w.data(), b.data(), 2, 0.1f, false, want.data());
    variant::conv3x3_prelu(x.data(), 3, 5, width, w.data(), b.data(), 2, 0.1f, false, got.data());
    EXPECT_TRUE(same_bits(want, got)) << "width " << width;
  }
}

TEST(SWEEP_SUITE, AggregateSoftmaxAndMask) {
  std::mt19937 rng(5);
  for (int n : kSweep) {
    for (int features : {2, 8, 16}) {
      const auto z = values(rng, n * n, 0.5), x = values(rng, n * (features + 1));
      auto want = zeros(n * features), got = zeros(n * features);
      ref::aggregate(z.data(), n, n, x.data(), features + 1, features, want.data());
      variant::aggregate(z.data(), n, n, x.data(), features + 1, features, got.data());
      EXPECT_TRUE(same_bits(want, got)) << "aggregate n " << n << " features " << features;
    }
    const auto a = values(rng, 4 * n * n), m = values(rng, 4 * n * n, 0.5);
    auto want = zeros(4 * n * n), got = zeros(4 * n * n);
    ref::zero_softmax(a.data(), m.data(), 4 * n, n, want.data());
    variant::zero_softmax(a.data(), m.data(), 4 * n, n, got.data());
    EXPECT_TRUE(same_bits(want, got)) << "zero_softmax n " << n;
    auto s_want = a, s_got = a;
    for (int r = 0; r < 4 * n; ++r) ref::softmax_row(s_want.data() + r * n, n);
    variant::softmax_rows(s_got.data(), 4 * n, n);
    EXPECT_TRUE(same_bits(s_want, s_got)) << "softmax_rows n " << n;
    auto g_want = a, g_got = a;
    ref::sigmoid(g_want.data(), 4 * n * n);
    variant::sigmoid(g_got.data(), 4 * n * n);
    EXPECT_TRUE(same_bits(g_want, g_got)) << "sigmoid " << 4 * n * n;
    auto k_want = g_want, k_got = g_want;
    ref::mask_adaptive(k_want.data(), 4, n, n);
    variant::mask_adaptive(k_got.data(), 4, n, n);
    EXPECT_TRUE(same_bits(k_want, k_got)) << "mask_adaptive n " << n;
  }
}

}  // namespace
}  // namespace trajmicro

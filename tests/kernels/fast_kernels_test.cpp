// The calling patterns of the hand-tuned kernels that the case list (tests/support/
// kernel_cases.hpp, run by kernel_sweep_*_test.cpp) does not cover: the single-row softmax, the
// in-place ZeroSoftmax the temporal branch uses, and a row maximum between signed zeros.
#include "trajmicro/kernels/fast.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "../support/kernel_cases.hpp"
#include "trajmicro/kernels/reference.hpp"

namespace trajmicro {
namespace {

namespace ref = kernels::ref;
namespace fast = kernels::fast;

std::size_t bit_mismatches(const std::vector<float>& a, const std::vector<float>& b) {
  std::size_t bad = 0;
  for (std::size_t i = 0; i < a.size(); ++i) bad += std::memcmp(&a[i], &b[i], sizeof(float)) != 0;
  return bad;
}

std::vector<float> values(test::CaseRng& rng, int count, int zero_percent) {
  std::vector<float> v(static_cast<std::size_t>(count));
  rng.fill(v.data(), count, zero_percent, 5);
  return v;
}

TEST(FastKernels, SoftmaxRowAndZeroSoftmaxInPlace) {
  test::CaseRng rng(7);
  for (int trial = 0; trial < 60; ++trial) {
    const int rows = rng.size(1, 9), len = rng.size(1, 70);
    const auto x = values(rng, rows * len, 10), m = values(rng, rows * len, 50);
    std::vector<float> want = x, got = x;
    for (int r = 0; r < rows; ++r) {
      ref::softmax_row(want.data() + r * len, len);
      fast::softmax_row(got.data() + r * len, len);
    }
    EXPECT_EQ(bit_mismatches(want, got), 0u) << "softmax_row " << rows << "x" << len;
    ref::zero_softmax(x.data(), m.data(), rows, len, want.data());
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

}  // namespace
}  // namespace trajmicro

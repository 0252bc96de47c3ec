// Deterministic math against a long-double oracle over dense grids of float bit patterns, plus
// the special values. The ulp bounds below are the measured maxima rounded up (see
// docs/results.md); a change that loosens one fails here.
#include "trajmicro/kernels/det_math.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace trajmicro {
namespace {

float from_bits(std::uint32_t b) {
  float f;
  std::memcpy(&f, &b, sizeof f);
  return f;
}
std::uint32_t to_bits(float f) {
  std::uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

// Error of `got` in units of the last place of the correctly rounded exact value.
double ulp_error(float got, long double exact) {
  const float rounded = static_cast<float>(exact);
  if (std::isinf(rounded)) return std::isinf(got) && std::signbit(got) == std::signbit(rounded) ? 0.0 : 1e9;
  const float mag = std::fabs(rounded);
  const float ulp = std::nextafter(mag, std::numeric_limits<float>::infinity()) - mag;
  return static_cast<double>(std::fabs(static_cast<long double>(got) - exact) / static_cast<long double>(ulp));
}

struct Sweep {
  double max_ulp = 0;
  float worst_x = 0;
  std::size_t points = 0;
};

// Visits every `stride`-th float bit pattern between lo and hi (same sign), both included.
Sweep sweep(float lo, float hi, std::uint32_t stride, const std::function<float(float)>& f,
            const std::function<long double(long double)>& oracle) {
  Sweep s;
  std::uint32_t a = to_bits(lo), b = to_bits(hi);
  if (a > b) std::swap(a, b);
  for (std::uint64_t bits = a; bits <= b; bits += stride) {
    const float x = from_bits(static_cast<std::uint32_t>(bits));
    const double e = ulp_error(f(x), oracle(static_cast<long double>(x)));
    if (e > s.max_ulp) {
      s.max_ulp = e;
      s.worst_x = x;
    }
    ++s.points;
  }
  return s;
}

void report(const char* name, const Sweep& s) {
  std::printf("[det_math] %-14s max %.3f ulp at x = %.9g over %zu points\n", name, s.max_ulp,
              static_cast<double>(s.worst_x), s.points);
}

constexpr std::uint32_t kStride = 997;  // prime: lands on every significand residue class

// Sweeps [0, hi] and [-0, lo] separately, reports both and checks both against one bound.
void check_both_signs(const char* name, float hi, float lo, double bound, const std::function<float(float)>& f,
                      const std::function<long double(long double)>& oracle) {
  const Sweep pos = sweep(0.0f, hi, kStride, f, oracle);
  const Sweep neg = sweep(-0.0f, lo, kStride, f, oracle);
  report((std::string(name) + " x>=0").c_str(), pos);
  report((std::string(name) + " x<=0").c_str(), neg);
  EXPECT_LE(pos.max_ulp, bound) << name << " worst at " << pos.worst_x;
  EXPECT_LE(neg.max_ulp, bound) << name << " worst at " << neg.worst_x;
}

TEST(DetMath, ExpAccuracy) {
  check_both_signs(
      "exp", 88.72283f, -103.97f, 1.5, [](float x) { return det::exp(x); }, [](long double x) { return std::exp(x); });
}

TEST(DetMath, Expm1Accuracy) {
  check_both_signs(
      "expm1", 88.7f, -20.0f, 3.0, [](float x) { return det::expm1(x); }, [](long double x) { return std::expm1(x); });
}

TEST(DetMath, TanhAccuracy) {
  check_both_signs(
      "tanh", 12.0f, -12.0f, 3.0, [](float x) { return det::tanh(x); }, [](long double x) { return std::tanh(x); });
}

TEST(DetMath, SigmoidAccuracy) {
  check_both_signs(
      "sigmoid", 20.0f, -88.0f, 3.0, [](float x) { return det::sigmoid(x); },
      [](long double x) { return 1.0L / (1.0L + std::exp(-x)); });
}

TEST(DetMath, LogAccuracy) {
  auto f = [](float x) { return det::log(x); };
  auto o = [](long double x) { return std::log(x); };
  Sweep all = sweep(from_bits(1), std::numeric_limits<float>::max(), kStride, f, o);
  report("log", all);
  EXPECT_LE(all.max_ulp, 2.0);
  // Dense around 1, where cancellation would show.
  Sweep near_one = sweep(0.5f, 2.0f, 7, f, o);
  report("log [0.5,2]", near_one);
  EXPECT_LE(near_one.max_ulp, 2.0);
}

TEST(DetMath, ErfAccuracy) {
  // Every float in [0, 4.5] and [-4.5, -0] at the usual stride, and densely around the pieces'
  // joins (0.5, 0.75, ..., 3.75), where a wrong piece would show.
  check_both_signs(
      "erf", 4.5f, -4.5f, 1.5, [](float x) { return det::erf(x); }, [](long double x) { return std::erf(x); });
  for (int join = 2; join < 16; ++join) {
    const float at = 0.25f * static_cast<float>(join);
    const Sweep s = sweep(
        std::nextafter(at, 0.0f) - 2000 * std::numeric_limits<float>::epsilon(),
        at + 2000 * std::numeric_limits<float>::epsilon(), 1, [](float x) { return det::erf(x); },
        [](long double x) { return std::erf(x); });
    EXPECT_LE(s.max_ulp, 1.5) << "around " << at << " worst at " << s.worst_x;
  }
}

TEST(DetMath, AcosAccuracy) {
  auto f = [](float x) { return det::acos(x); };
  auto o = [](long double x) { return std::acos(x); };
  check_both_signs("acos", 1.0f, -1.0f, 1.5, f, o);
  // Dense near +-1 (the square-root branch, tiny or near-pi results) and near +-0.5 (the switch).
  for (const float edge : {1.0f, -1.0f, 0.5f, -0.5f}) {
    const float inside = edge * (1.0f - 4000 * std::numeric_limits<float>::epsilon());
    const Sweep s = sweep(inside, std::fabs(edge) == 1.0f ? edge : edge * (1.0f + 4000 * 1.2e-7f), 1, f, o);
    EXPECT_LE(s.max_ulp, 1.5) << "near " << edge << " worst at " << s.worst_x;
  }
}

TEST(DetMath, SinCosTurnsAccuracy) {
  constexpr long double kTwoPi = 6.283185307179586476925286766559L;
  auto fs = [](float t) {
    float s, c;
    det::sincos_turns(t, &s, &c);
    return s;
  };
  auto fc = [](float t) {
    float s, c;
    det::sincos_turns(t, &s, &c);
    return c;
  };
  // The oracle reduces t exactly (t - round(t) is exact in long double too) before scaling.
  auto os = [&](long double t) { return std::sin(kTwoPi * (t - std::nearbyint(t))); };
  auto oc = [&](long double t) { return std::cos(kTwoPi * (t - std::nearbyint(t))); };
  for (const float hi : {1.0f, -1.0f, 4096.5f, -4096.5f}) {
    const std::uint32_t stride = std::fabs(hi) > 2.0f ? 99991u : 307u;
    Sweep s = sweep(0.0f * hi, hi, stride, fs, os);
    Sweep c = sweep(0.0f * hi, hi, stride, fc, oc);
    report(hi > 0 ? "sin_turns +" : "sin_turns -", s);
    report(hi > 0 ? "cos_turns +" : "cos_turns -", c);
    EXPECT_LE(s.max_ulp, 2.0) << "range up to " << hi;
    EXPECT_LE(c.max_ulp, 2.0) << "range up to " << hi;
  }
}

// exp_n against exp, bit for bit: every kStride-th float bit pattern, every 31st one with
// 0.5 <= |x| <= 88 (where the reduction and scaling do their work), every float near the edges of exp_n's four-lane
// range (-87, 88) and of exp's own thresholds, and the special values, shuffled so vectors mix lanes inside and outside
// the range; odd counts leave a scalar tail.
TEST(DetMath, ExpNIsExp) {
  std::vector<float> x;
  for (std::uint64_t bits = 0; bits <= 0xffffffffu; bits += kStride)
    x.push_back(from_bits(static_cast<std::uint32_t>(bits)));
  for (std::uint32_t bits = to_bits(0.5f); bits <= to_bits(88.0f); bits += 31) {
    x.push_back(from_bits(bits));
    x.push_back(-from_bits(bits));
  }
  for (const float edge : {-87.0f, 88.0f, 88.72283935546875f, -103.97208404541015625f, -87.33654f, 0.0f}) {
    for (int d = -300; d <= 300; ++d) x.push_back(from_bits(to_bits(edge) + static_cast<std::uint32_t>(d)));
  }
  const float inf = std::numeric_limits<float>::infinity();
  for (const float special : {inf, -inf, std::numeric_limits<float>::quiet_NaN(), -0.0f,
                              std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::max()}) {
    x.push_back(special);
  }
  std::mt19937 rng(3);
  std::shuffle(x.begin(), x.end(), rng);
  x.push_back(1.0f);  // an odd count: the last lanes take the scalar tail
  std::vector<float> got(x.size());
  det::exp_n(x.data(), got.data(), static_cast<int>(x.size()));
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < x.size(); ++i) mismatches += to_bits(got[i]) != to_bits(det::exp(x[i]));
  EXPECT_EQ(mismatches, 0u) << "of " << x.size();
  std::vector<float> in_place(x.begin(), x.begin() + 1001);
  det::exp_n(in_place.data(), in_place.data(), 1001);
  for (int i = 0; i < 1001; ++i) ASSERT_EQ(to_bits(in_place[i]), to_bits(det::exp(x[i]))) << x[i];
}

// log_n against log, bit for bit: every kStride-th bit pattern, every 7th float in [1, 3] (soft-DTW's
// sums, the kernel that calls it), every float near the ends of the vector path (the least normal,
// the largest finite, sqrt(2)'s halving threshold and 1), the special values, shuffled so vectors
// mix lanes on and off the vector path; an odd count leaves a scalar tail.
TEST(DetMath, LogNIsLog) {
  std::vector<float> x;
  for (std::uint64_t bits = 0; bits <= 0xffffffffu; bits += kStride)
    x.push_back(from_bits(static_cast<std::uint32_t>(bits)));
  for (std::uint32_t bits = to_bits(1.0f); bits <= to_bits(3.0f); bits += 7) x.push_back(from_bits(bits));
  for (const float edge : {std::numeric_limits<float>::min(), std::numeric_limits<float>::max(),
                           1.41421353816986083984375f, 1.0f, 0.70710678f}) {
    for (int d = -300; d <= 300; ++d) x.push_back(from_bits(to_bits(edge) + static_cast<std::uint32_t>(d)));
  }
  const float inf = std::numeric_limits<float>::infinity();
  for (const float special : {inf, -inf, std::numeric_limits<float>::quiet_NaN(), 0.0f, -0.0f, -1.0f,
                              std::numeric_limits<float>::denorm_min()}) {
    x.push_back(special);
  }
  std::mt19937 rng(5);
  std::shuffle(x.begin(), x.end(), rng);
  x.push_back(2.0f);
  std::vector<float> got(x.size());
  det::log_n(x.data(), got.data(), static_cast<int>(x.size()));
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < x.size(); ++i) mismatches += to_bits(got[i]) != to_bits(det::log(x[i]));
  EXPECT_EQ(mismatches, 0u) << "of " << x.size();
  std::vector<float> in_place(x.begin(), x.begin() + 1001);
  det::log_n(in_place.data(), in_place.data(), 1001);
  for (int i = 0; i < 1001; ++i) ASSERT_EQ(to_bits(in_place[i]), to_bits(det::log(x[i]))) << x[i];
}

// erf_n against erf, bit for bit: every kStride-th bit pattern, every 997th float of [0, 4.5] and
// every 31st of [0.25, 4] (the pieces), both signs (the Taylor range, all fifteen pieces and the
// constant tail), every float near the range ends, the special values, shuffled; an odd count
// leaves a scalar tail.
TEST(DetMath, ErfNIsErf) {
  std::vector<float> x;
  for (std::uint64_t bits = 0; bits <= 0xffffffffu; bits += kStride)
    x.push_back(from_bits(static_cast<std::uint32_t>(bits)));
  for (std::uint32_t bits = 0; bits <= to_bits(4.5f); bits += 997) {
    x.push_back(from_bits(bits));
    x.push_back(-from_bits(bits));
  }
  for (std::uint32_t bits = to_bits(0.25f); bits <= to_bits(4.0f); bits += 31) {
    x.push_back(from_bits(bits));
    x.push_back(-from_bits(bits));
  }
  for (const float edge : {0.25f, 4.0f, 3.75f, 1.0f}) {
    for (int d = -300; d <= 300; ++d) x.push_back(from_bits(to_bits(edge) + static_cast<std::uint32_t>(d)));
  }
  const float inf = std::numeric_limits<float>::infinity();
  for (const float special : {inf, -inf, std::numeric_limits<float>::quiet_NaN(), 0.0f, -0.0f,
                              std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::max()}) {
    x.push_back(special);
  }
  std::mt19937 rng(6);
  std::shuffle(x.begin(), x.end(), rng);
  x.push_back(0.5f);
  std::vector<float> got(x.size());
  det::erf_n(x.data(), got.data(), static_cast<int>(x.size()));
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < x.size(); ++i) mismatches += to_bits(got[i]) != to_bits(det::erf(x[i]));
  EXPECT_EQ(mismatches, 0u) << "of " << x.size();
  std::vector<float> in_place(x.begin(), x.begin() + 1001);
  det::erf_n(in_place.data(), in_place.data(), 1001);
  for (int i = 0; i < 1001; ++i) ASSERT_EQ(to_bits(in_place[i]), to_bits(det::erf(x[i]))) << x[i];
}

TEST(DetMath, SpecialValues) {
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float denorm = std::numeric_limits<float>::denorm_min();
  // exp
  EXPECT_EQ(det::exp(0.0f), 1.0f);
  EXPECT_EQ(det::exp(-0.0f), 1.0f);
  EXPECT_EQ(det::exp(inf), inf);
  EXPECT_EQ(det::exp(-inf), 0.0f);
  EXPECT_TRUE(std::isnan(det::exp(nan)));
  EXPECT_EQ(det::exp(89.0f), inf);
  EXPECT_EQ(det::exp(-104.0f), 0.0f);
  EXPECT_GT(det::exp(-100.0f), 0.0f);  // subnormal result, not flushed
  EXPECT_LT(det::exp(-100.0f), std::numeric_limits<float>::min());
  // expm1
  EXPECT_EQ(det::expm1(0.0f), 0.0f);
  EXPECT_TRUE(std::signbit(det::expm1(-0.0f)));
  EXPECT_EQ(det::expm1(-inf), -1.0f);
  EXPECT_EQ(det::expm1(inf), inf);
  EXPECT_EQ(det::expm1(denorm), denorm);
  EXPECT_TRUE(std::isnan(det::expm1(nan)));
  // log
  EXPECT_EQ(det::log(1.0f), 0.0f);
  EXPECT_EQ(det::log(0.0f), -inf);
  EXPECT_EQ(det::log(-0.0f), -inf);
  EXPECT_EQ(det::log(inf), inf);
  EXPECT_TRUE(std::isnan(det::log(-1.0f)));
  EXPECT_TRUE(std::isnan(det::log(-inf)));
  EXPECT_TRUE(std::isnan(det::log(nan)));
  EXPECT_LE(ulp_error(det::log(denorm), std::log(static_cast<long double>(denorm))), 1.0);
  // tanh
  EXPECT_EQ(det::tanh(0.0f), 0.0f);
  EXPECT_TRUE(std::signbit(det::tanh(-0.0f)));
  EXPECT_EQ(det::tanh(inf), 1.0f);
  EXPECT_EQ(det::tanh(-inf), -1.0f);
  EXPECT_EQ(det::tanh(denorm), denorm);
  EXPECT_TRUE(std::isnan(det::tanh(nan)));
  // sigmoid
  EXPECT_EQ(det::sigmoid(0.0f), 0.5f);
  EXPECT_EQ(det::sigmoid(inf), 1.0f);
  EXPECT_EQ(det::sigmoid(-inf), 0.0f);
  EXPECT_EQ(det::sigmoid(-120.0f), 0.0f);  // true value 8e-53: below the smallest subnormal
  EXPECT_TRUE(std::isnan(det::sigmoid(nan)));
  // erf
  EXPECT_EQ(det::erf(0.0f), 0.0f);
  EXPECT_TRUE(std::signbit(det::erf(-0.0f)));
  EXPECT_EQ(det::erf(inf), 1.0f);
  EXPECT_EQ(det::erf(-inf), -1.0f);
  EXPECT_EQ(det::erf(4.0f), 1.0f);
  EXPECT_LT(det::erf(3.9f), 1.0f);  // 1 - erf(3.9) = 3.5e-8: above half an ulp of 1
  EXPECT_GT(det::erf(denorm), 0.0f);
  EXPECT_TRUE(std::isnan(det::erf(nan)));
  // acos
  EXPECT_EQ(det::acos(1.0f), 0.0f);
  EXPECT_EQ(det::acos(-1.0f), 3.14159274101257324219f);  // pi rounded to float
  EXPECT_EQ(det::acos(0.0f), 1.57079637050628662109f);
  EXPECT_TRUE(std::isnan(det::acos(1.0000001f)));
  EXPECT_TRUE(std::isnan(det::acos(-inf)));
  EXPECT_TRUE(std::isnan(det::acos(nan)));
  // sincos_turns
  float s, c;
  det::sincos_turns(0.0f, &s, &c);
  EXPECT_EQ(s, 0.0f);
  EXPECT_EQ(c, 1.0f);
  det::sincos_turns(0.25f, &s, &c);
  EXPECT_EQ(s, 1.0f);
  EXPECT_EQ(c, 0.0f);
  det::sincos_turns(0.5f, &s, &c);
  EXPECT_EQ(s, 0.0f);
  EXPECT_EQ(c, -1.0f);
  det::sincos_turns(1.0e9f, &s, &c);  // an integer number of turns
  EXPECT_EQ(s, 0.0f);
  EXPECT_EQ(c, 1.0f);
  det::sincos_turns(nan, &s, &c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
  det::sincos_turns(inf, &s, &c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

}  // namespace
}  // namespace trajmicro

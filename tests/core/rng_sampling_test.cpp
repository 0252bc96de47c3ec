#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

#include "../support/scene_builders.hpp"
#include "trajmicro/constant_velocity.hpp"
#include "trajmicro/rng.hpp"
#include "trajmicro/sampling.hpp"

namespace trajmicro {
namespace {

// Known-answer vectors of Philox4x32-10 from the Random123 distribution (kat_vectors).
TEST(Philox, KnownAnswerVectors) {
  struct Kat {
    Philox4x32Block counter;
    std::uint32_t k0, k1;
    Philox4x32Block expected;
  };
  const Kat kats[] = {
      {{{0, 0, 0, 0}}, 0, 0, {{0x6627e8d5u, 0xe169c58du, 0xbc57ac4cu, 0x9b00dbd8u}}},
      {{{0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu}},
       0xffffffffu,
       0xffffffffu,
       {{0x408f276du, 0x41c83b0eu, 0xa20bc7c6u, 0x6d5451fdu}}},
      {{{0x243f6a88u, 0x85a308d3u, 0x13198a2eu, 0x03707344u}},
       0xa4093822u,
       0x299f31d0u,
       {{0xd16cfe09u, 0x94fdccebu, 0x5001e420u, 0x24126ea1u}}},
  };
  for (const Kat& k : kats) {
    const Philox4x32Block got = philox4x32_10(k.counter, k.k0, k.k1);
    for (int w = 0; w < 4; ++w) EXPECT_EQ(got.v[w], k.expected.v[w]) << "word " << w;
  }
}

TEST(Philox, UniformRanges) {
  EXPECT_EQ(uniform_co(0u), 0.0f);
  EXPECT_LT(uniform_co(0xffffffffu), 1.0f);
  EXPECT_GT(uniform_oc(0u), 0.0f);
  EXPECT_EQ(uniform_oc(0xffffffffu), 1.0f);
}

TEST(Sampling, StandardNormalMoments) {
  constexpr int kDraws = 200000;
  double sum0 = 0, sum1 = 0, sq0 = 0, sq1 = 0, cross = 0;
  for (int i = 0; i < kDraws; ++i) {
    float z0, z1;
    standard_normal_pair(draw_block(42, SampleCounter{0, 0, 0, static_cast<std::uint32_t>(i)}), &z0, &z1);
    sum0 += z0;
    sum1 += z1;
    sq0 += static_cast<double>(z0) * z0;
    sq1 += static_cast<double>(z1) * z1;
    cross += static_cast<double>(z0) * z1;
  }
  // Standard errors at 2e5 draws: mean 0.0022, variance 0.0032; bounds are ~5 sigma.
  EXPECT_NEAR(sum0 / kDraws, 0.0, 0.012);
  EXPECT_NEAR(sum1 / kDraws, 0.0, 0.012);
  EXPECT_NEAR(sq0 / kDraws, 1.0, 0.016);
  EXPECT_NEAR(sq1 / kDraws, 1.0, 0.016);
  EXPECT_NEAR(cross / kDraws, 0.0, 0.012);
}

constexpr int kCap = 16;
constexpr int kSamples = 20;
using TestScene = Scene<kCap>;
using TestPrediction = Prediction<kCap, kSamples>;

std::unique_ptr<TestPrediction> predict_with(const TestScene& scene, float log_sigma, float rho_raw) {
  auto p = std::make_unique<TestPrediction>();
  float ls[kPredLen];
  for (float& v : ls) v = log_sigma;
  EXPECT_EQ(ConstantVelocity(ls).predict(scene, *p), Status::kOk);
  for (int t = 0; t < kPredLen; ++t) {
    for (int i = 0; i < scene.num_agents; ++i) p->head[t][i].rho_raw = rho_raw;
  }
  return p;
}

TEST(Sampling, ZeroSpreadEqualsMeanTrajectoryBitwise) {
  const TestScene scene = test::make_linear_scene<kCap>(5);
  auto p = std::make_unique<TestPrediction>();
  ASSERT_EQ(ConstantVelocity().predict(scene, *p), Status::kOk);
  ASSERT_EQ(sample_futures(scene, *p, kSamples, SampleKey{7, 3}), Status::kOk);
  Point mean[kCap][kPredLen];
  ASSERT_EQ(mean_trajectory(scene, *p, mean), Status::kOk);
  for (int k = 0; k < kSamples; ++k) {
    for (int i = 0; i < 5; ++i) {
      for (int t = 0; t < kPredLen; ++t) {
        EXPECT_EQ(p->samples[k][i][t].x, mean[i][t].x);
        EXPECT_EQ(p->samples[k][i][t].y, mean[i][t].y);
      }
    }
  }
}

TEST(Sampling, DisplacementCovarianceMatchesHead) {
  // One agent, many samples: the first step's displacement must have the head's covariance.
  TestScene scene = test::make_linear_scene<kCap>(1);
  const float log_sigma = std::log(0.5f);
  const float rho_raw = 0.6f;  // rho = tanh(0.6) = 0.537
  auto p = predict_with(scene, log_sigma, rho_raw);
  const double rho = std::tanh(0.6);
  double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  int count = 0;
  for (std::uint32_t window = 0; window < 2000; ++window) {
    ASSERT_EQ(sample_futures(scene, *p, kSamples, SampleKey{11, window}), Status::kOk);
    for (int k = 0; k < kSamples; ++k) {
      const double dx = p->samples[k][0][0].x - scene.positions[0][kObsLen - 1].x - p->head[0][0].mean_dx;
      const double dy = p->samples[k][0][0].y - scene.positions[0][kObsLen - 1].y - p->head[0][0].mean_dy;
      sx += dx;
      sy += dy;
      sxx += dx * dx;
      syy += dy * dy;
      sxy += dx * dy;
      ++count;
    }
  }
  EXPECT_NEAR(sx / count, 0.0, 0.02);
  EXPECT_NEAR(sy / count, 0.0, 0.02);
  EXPECT_NEAR(sxx / count, 0.25, 0.01);
  EXPECT_NEAR(syy / count, 0.25, 0.01);
  EXPECT_NEAR(sxy / count, rho * 0.25, 0.01);
}

TEST(Sampling, IndependentOfEvaluationOrderAndSampleCount) {
  const TestScene scene = test::make_linear_scene<kCap>(6);
  auto p = predict_with(scene, -1.0f, 0.3f);
  // Window 9 sampled directly ...
  ASSERT_EQ(sample_futures(scene, *p, kSamples, SampleKey{5, 9}), Status::kOk);
  auto direct = std::make_unique<TestPrediction>(*p);
  // ... equals window 9 sampled after other windows, and its first 7 samples equal a K = 7 run.
  for (std::uint32_t w = 0; w < 9; ++w) ASSERT_EQ(sample_futures(scene, *p, kSamples, SampleKey{5, w}), Status::kOk);
  ASSERT_EQ(sample_futures(scene, *p, 7, SampleKey{5, 9}), Status::kOk);
  EXPECT_EQ(p->num_samples, 7);
  for (int k = 0; k < 7; ++k) {
    for (int i = 0; i < 6; ++i) {
      for (int t = 0; t < kPredLen; ++t) {
        EXPECT_EQ(p->samples[k][i][t].x, direct->samples[k][i][t].x);
        EXPECT_EQ(p->samples[k][i][t].y, direct->samples[k][i][t].y);
      }
    }
  }
  // A different seed or window changes the draws.
  ASSERT_EQ(sample_futures(scene, *p, kSamples, SampleKey{6, 9}), Status::kOk);
  EXPECT_NE(p->samples[0][0][0].x, direct->samples[0][0][0].x);
}

// The fixed regression digest of the sampler's bits is one of the target checks
// (tests/target/target_checks.cpp), so every target, bare metal included, proves it.

TEST(Sampling, RejectsBadArgumentsAndLeavesSamplesUntouched) {
  const TestScene scene = test::make_linear_scene<kCap>(3);
  auto p = predict_with(scene, -1.0f, 0.0f);
  p->samples[0][0][0] = Point{123.0f, 456.0f};
  p->num_samples = 0;
  EXPECT_EQ(sample_futures(scene, *p, 0, SampleKey{}), Status::kInvalidArgument);
  EXPECT_EQ(sample_futures(scene, *p, kSamples + 1, SampleKey{}), Status::kInvalidArgument);
  TestScene empty = scene;
  empty.num_agents = 0;
  EXPECT_EQ(sample_futures(empty, *p, 5, SampleKey{}), Status::kNoAgents);
  TestScene nan_scene = scene;
  nan_scene.positions[0][7].x = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(sample_futures(nan_scene, *p, 5, SampleKey{}), Status::kNonFiniteInput);
  TestScene fewer = scene;
  fewer.num_agents = 2;
  EXPECT_EQ(sample_futures(fewer, *p, 5, SampleKey{}), Status::kInvalidArgument);
  auto bad_head = std::make_unique<TestPrediction>(*p);
  bad_head->head[4][2].mean_dx = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(sample_futures(scene, *bad_head, 5, SampleKey{}), Status::kNonFiniteInput);
  bad_head = std::make_unique<TestPrediction>(*p);
  bad_head->head[4][2].log_sy = std::numeric_limits<float>::infinity();
  EXPECT_EQ(sample_futures(scene, *bad_head, 5, SampleKey{}), Status::kNonFiniteInput);
  bad_head->head[4][2].log_sy = 81.0f;  // finite, but exp() would overflow the spread
  EXPECT_EQ(sample_futures(scene, *bad_head, 5, SampleKey{}), Status::kNonFiniteInput);
  bad_head->head[4][2].log_sy = kMaxLogSigma;  // the bound itself is accepted
  EXPECT_EQ(sample_futures(scene, *bad_head, 5, SampleKey{}), Status::kOk);
  EXPECT_EQ(p->samples[0][0][0].x, 123.0f);
  EXPECT_EQ(p->samples[0][0][0].y, 456.0f);
  EXPECT_EQ(p->num_samples, 0);
}

}  // namespace
}  // namespace trajmicro

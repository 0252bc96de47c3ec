#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "../support/scene_builders.hpp"
#include "trajmicro/constant_velocity.hpp"
#include "trajmicro/metrics.hpp"
#include "trajmicro/sampling.hpp"

namespace trajmicro {
namespace {

constexpr int kCap = 4;
constexpr int kSamples = 3;
using TestPrediction = Prediction<kCap, kSamples>;

// One agent, truth at the origin for every step, three hand-made samples:
//   k=0: every step at distance 1            -> ADE 1,   FDE 1
//   k=1: steps 0..10 at distance 0, last at 6 -> ADE 0.5, FDE 6
//   k=2: every step at distance 2, last at 0.5 -> ADE (22 + 0.5) / 12, FDE 0.5
// Best-of-K takes the minima separately: min ADE 0.5 (k=1), min FDE 0.5 (k=2).
TEST(Metrics, BestOfKTakesMinimaSeparately) {
  auto p = std::make_unique<TestPrediction>();
  p->num_agents = 1;
  p->num_samples = kSamples;
  GroundTruth<kCap> truth{};
  truth.num_agents = 1;
  Point mean[kCap][kPredLen];
  for (int t = 0; t < kPredLen; ++t) {
    truth.future[0][t] = Point{0.0f, 0.0f};
    p->samples[0][0][t] = Point{0.0f, 1.0f};
    p->samples[1][0][t] = t == kPredLen - 1 ? Point{6.0f, 0.0f} : Point{0.0f, 0.0f};
    p->samples[2][0][t] = t == kPredLen - 1 ? Point{0.3f, 0.4f} : Point{1.2f, 1.6f};
    mean[0][t] = Point{3.0f, 4.0f};  // distance 5 everywhere
  }
  AgentErrors errors[kCap];
  ASSERT_EQ(compute_agent_errors(*p, mean, truth, 1.0f, errors), Status::kOk);
  const float ade2 = (11 * 2.0f + 0.5f) / 12.0f;
  EXPECT_FLOAT_EQ(errors[0].best_ade, 0.5f);
  EXPECT_FLOAT_EQ(errors[0].best_fde, 0.5f);
  EXPECT_FLOAT_EQ(errors[0].mean_ade, (1.0f + 0.5f + ade2) / 3.0f);
  EXPECT_FLOAT_EQ(errors[0].mean_fde, (1.0f + 6.0f + 0.5f) / 3.0f);
  EXPECT_FLOAT_EQ(errors[0].traj_ade, 5.0f);
  EXPECT_FLOAT_EQ(errors[0].traj_fde, 5.0f);

  // SDD convention: errors in network units times 10.
  ASSERT_EQ(compute_agent_errors(*p, mean, truth, 10.0f, errors), Status::kOk);
  EXPECT_FLOAT_EQ(errors[0].best_ade, 5.0f);
  EXPECT_FLOAT_EQ(errors[0].traj_fde, 50.0f);
}

TEST(Metrics, RejectsMismatchedCounts) {
  auto p = std::make_unique<TestPrediction>();
  p->num_agents = 2;
  p->num_samples = 1;
  GroundTruth<kCap> truth{};
  truth.num_agents = 1;
  Point mean[kCap][kPredLen] = {};
  AgentErrors errors[kCap];
  EXPECT_EQ(compute_agent_errors(*p, mean, truth, 1.0f, errors), Status::kInvalidArgument);
  truth.num_agents = 2;
  p->num_samples = 0;
  EXPECT_EQ(compute_agent_errors(*p, mean, truth, 1.0f, errors), Status::kInvalidArgument);
}

// Issue 15: the true future was never checked, and one x of 1e30 gave an infinite minADE.
TEST(Metrics, RejectsUnusableTruthAndLeavesErrorsUntouched) {
  auto p = std::make_unique<TestPrediction>();
  p->num_agents = 2;
  p->num_samples = 1;
  GroundTruth<kCap> truth{};
  truth.num_agents = 2;
  Point mean[kCap][kPredLen] = {};
  AgentErrors errors[kCap] = {};
  errors[0].best_ade = -7.0f;  // a marker: errors must stay as they are on a rejection
  ASSERT_EQ(validate_truth(truth), Status::kOk);
  truth.future[1][11].x = 2.0e6f;
  ValidationDetail d;
  EXPECT_EQ(validate_truth(truth, &d), Status::kCoordinateOutOfRange);
  EXPECT_EQ(d.agent, 1);
  EXPECT_EQ(d.step, 11);
  EXPECT_EQ(compute_agent_errors(*p, mean, truth, 1.0f, errors), Status::kCoordinateOutOfRange);
  truth.future[1][3].y = std::numeric_limits<float>::infinity();  // an earlier bad point decides
  EXPECT_EQ(compute_agent_errors(*p, mean, truth, 1.0f, errors), Status::kNonFiniteInput);
  truth.future[0][0].x = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(validate_truth(truth, &d), Status::kNonFiniteInput);
  EXPECT_EQ(d.agent, 0);
  EXPECT_EQ(errors[0].best_ade, -7.0f);
  truth.num_agents = 0;
  EXPECT_EQ(validate_truth(truth), Status::kInvalidArgument);
}

TEST(ConstantVelocity, RepeatsLastDisplacement) {
  const Scene<kCap> scene = test::make_linear_scene<kCap>(3);
  auto p = std::make_unique<TestPrediction>();
  ASSERT_EQ(ConstantVelocity().predict(scene, *p), Status::kOk);
  EXPECT_EQ(p->num_agents, 3);
  for (int i = 0; i < 3; ++i) {
    const float vx = scene.positions[i][7].x - scene.positions[i][6].x;
    const float vy = scene.positions[i][7].y - scene.positions[i][6].y;
    for (int t = 0; t < kPredLen; ++t) {
      EXPECT_EQ(p->head[t][i].mean_dx, vx);
      EXPECT_EQ(p->head[t][i].mean_dy, vy);
      EXPECT_EQ(p->head[t][i].log_sx, -std::numeric_limits<float>::infinity());
      EXPECT_EQ(p->head[t][i].rho_raw, 0.0f);
    }
  }
}

TEST(ConstantVelocity, StationaryAgentStaysPut) {
  Scene<kCap> scene = test::make_linear_scene<kCap>(2);
  for (int t = 0; t < kObsLen; ++t) scene.positions[1][t] = Point{2.5f, -1.5f};
  auto p = std::make_unique<TestPrediction>();
  ASSERT_EQ(ConstantVelocity().predict(scene, *p), Status::kOk);
  ASSERT_EQ(sample_futures(scene, *p, kSamples, SampleKey{1, 0}), Status::kOk);
  for (int k = 0; k < kSamples; ++k) {
    for (int t = 0; t < kPredLen; ++t) {
      EXPECT_EQ(p->samples[k][1][t].x, 2.5f);
      EXPECT_EQ(p->samples[k][1][t].y, -1.5f);
    }
  }
}

TEST(ConstantVelocity, InvalidSceneLeavesOutputUntouched) {
  Scene<kCap> scene = test::make_linear_scene<kCap>(2);
  auto p = std::make_unique<TestPrediction>();
  p->num_agents = 77;
  p->head[0][0].mean_dx = 9.0f;
  scene.positions[0][3].y = std::numeric_limits<float>::infinity();
  EXPECT_EQ(ConstantVelocity().predict(scene, *p), Status::kNonFiniteInput);
  scene = test::make_linear_scene<kCap>(2);
  scene.num_agents = kCap + 1;
  EXPECT_EQ(ConstantVelocity().predict(scene, *p), Status::kTooManyAgents);
  scene.num_agents = 0;
  EXPECT_EQ(ConstantVelocity().predict(scene, *p), Status::kNoAgents);
  EXPECT_EQ(p->num_agents, 77);
  EXPECT_EQ(p->head[0][0].mean_dx, 9.0f);
}

}  // namespace
}  // namespace trajmicro

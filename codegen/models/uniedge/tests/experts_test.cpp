// The C++ expert set (experts.cpp) against the PyTorch side's (uniedge_goals.expert_set): the same
// size and the same float bits at 17 evenly spaced experts (tests/golden/uniedge-experts, written by
// training/trajmicro_train/expert_goldens.py); the database selection and tables.
#include "trajmicro/models/uniedge/experts.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/golden.hpp"

namespace trajmicro {
namespace {

TEST(UniEdgeExperts, TheExpertSetIsThePyTorchReferencesOne) {
  std::ifstream file(test::source_dir() / "tests/golden/uniedge-experts/eth.json");
  ASSERT_TRUE(file) << "tests/golden/uniedge-experts/eth.json";
  const nlohmann::json golden = nlohmann::json::parse(file);
  const std::filesystem::path train = test::source_dir() / ".." / "shared" / golden["train"].get<std::string>();
  if (!std::filesystem::exists(train)) GTEST_SKIP() << train << " is absent";
  const std::vector<host::ExpertTrack> experts = host::read_expert_set(train);
  ASSERT_EQ(experts.size(), golden["count"].get<std::size_t>());
  for (const auto& pick : golden["experts"]) {
    const std::size_t index = pick["index"].get<std::size_t>();
    const auto& values = pick["displacements"];
    ASSERT_EQ(values.size(), 2u * host::kSeqLen);
    for (int t = 0; t < host::kSeqLen; ++t) {
      const Point d = experts[index][static_cast<std::size_t>(t)];
      const auto value = [&](int k) {
        return static_cast<float>(
            std::strtod(values[static_cast<std::size_t>(2 * t + k)].get<std::string>().c_str(), nullptr));
      };
      EXPECT_EQ(d.x, value(0)) << "expert " << index << " step " << t;
      EXPECT_EQ(d.y, value(1)) << "expert " << index << " step " << t;
    }
  }
}

TEST(UniEdgeExperts, ADatabaseKeepsEvenlySpacedExperts) {
  EXPECT_EQ(host::database_experts(10, 0).size(), 10u);
  EXPECT_EQ(host::database_experts(10, 20).size(), 10u);
  const std::vector<std::size_t> kept = host::database_experts(727368, 862);
  ASSERT_EQ(kept.size(), 862u);
  EXPECT_EQ(kept.front(), 0u);
  EXPECT_EQ(kept[1], 843u);  // floor(727368 / 862)
  EXPECT_EQ(kept.back(), 861u * 727368u / 862u);
  for (std::size_t j = 1; j < kept.size(); ++j) EXPECT_GT(kept[j], kept[j - 1]);
}

TEST(UniEdgeExperts, TablesHoldTheFeatureTheSelfTermAndTheFinalStep) {
  std::vector<host::ExpertTrack> experts(3);
  for (int e = 0; e < 3; ++e) {
    for (int t = 1; t < host::kSeqLen; ++t) {
      experts[static_cast<std::size_t>(e)][static_cast<std::size_t>(t)] =
          Point{0.1f * static_cast<float>(e + t % 3), -0.05f * static_cast<float>(t)};
    }
  }
  for (const auto protocol : {host::GoalProtocol::kDeployable, host::GoalProtocol::kPublished}) {
    const host::GoalTables tables = host::goal_tables(experts, {2, 0}, protocol);
    ASSERT_EQ(tables.entries(), 2);
    EXPECT_EQ(tables.experts, (std::vector<std::size_t>{2, 0}));
    Point feature[goals::kFeatureSteps];
    const int steps = protocol == host::GoalProtocol::kPublished ? host::kSeqLen : kObsLen;
    ASSERT_EQ(goals::displacement_feature(experts[2].data(), steps, feature), Status::kOk);
    float self_term = 0.0f;
    ASSERT_EQ(goals::soft_dtw(feature, 8, feature, 8, goals::kGoalGamma, &self_term), Status::kOk);
    for (int t = 0; t < goals::kFeatureSteps; ++t) {
      EXPECT_EQ(tables.features[static_cast<std::size_t>(t)].x, feature[t].x);
      EXPECT_EQ(tables.features[static_cast<std::size_t>(t)].y, feature[t].y);
    }
    EXPECT_EQ(tables.self_terms[0], self_term);
    EXPECT_EQ(tables.finals[0].x, experts[2][host::kSeqLen - 1].x);
    EXPECT_EQ(tables.finals[1].y, experts[0][host::kSeqLen - 1].y);
  }
  // The published feature reads step 8; the deployable one does not.
  experts[2][8].x += 1.0f;
  EXPECT_NE(host::goal_tables(experts, {2}, host::GoalProtocol::kPublished).features[7].x,
            host::goal_tables(experts, {2}, host::GoalProtocol::kDeployable).features[7].x);
}

// The published goal: of the k-means centres of the retrieved entries' final steps, the one nearest
// to the agent's own true final step. Two groups of experts ending in (1, 0) and (-1, 0).
TEST(UniEdgeExperts, ThePublishedGoalIsTheCentreNearestTheTrueFinalStep) {
  std::vector<host::ExpertTrack> experts(40);
  for (int e = 0; e < 40; ++e) {
    const float end = e % 2 == 0 ? 1.0f : -1.0f;
    for (int t = 1; t < host::kSeqLen; ++t) {
      experts[static_cast<std::size_t>(e)][static_cast<std::size_t>(t)] =
          Point{t == host::kSeqLen - 1 ? end : 0.1f * static_cast<float>(e % 5), 0.01f * static_cast<float>(t)};
    }
  }
  const host::GoalTables tables =
      host::goal_tables(experts, host::database_experts(experts.size(), 0), host::GoalProtocol::kPublished);
  Point track[host::kSeqLen];
  for (int t = 0; t < host::kSeqLen; ++t) track[t] = Point{0.1f * static_cast<float>(t), 0.0f};
  for (const float truth : {1.0f, -1.0f}) {
    track[host::kSeqLen - 1] = Point{track[host::kSeqLen - 2].x + truth * 0.9f, 0.0f};
    Point goal{};
    ASSERT_EQ(host::published_goal(tables, track, 30, 2, &goal), Status::kOk);
    EXPECT_EQ(goal.x, truth) << "true final step " << truth;
    EXPECT_NEAR(goal.y, 0.19f, 1e-6f);
  }
  Point goal{};
  EXPECT_EQ(host::published_goal(tables, track, 41, 2, &goal), Status::kInvalidArgument);  // more than the entries
}

}  // namespace
}  // namespace trajmicro

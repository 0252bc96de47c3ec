// Every bad-input class of docs/contracts.md "Bad input" at the Scene level, plus the valid edge cases.
#include "trajmicro/validate.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <set>
#include <string>

#include "../support/scene_builders.hpp"

namespace trajmicro {
namespace {

constexpr int kCap = 8;
using TestScene = Scene<kCap>;

TEST(ValidateScene, AcceptsWellFormedScene) {
  const TestScene s = test::make_linear_scene<kCap>(3);
  EXPECT_EQ(validate_scene(s), Status::kOk);
}

TEST(ValidateScene, AcceptsFullCapacity) {
  const TestScene s = test::make_linear_scene<kCap>(kCap);
  EXPECT_EQ(validate_scene(s), Status::kOk);
}

TEST(ValidateScene, RejectsZeroAgents) {
  TestScene s = test::make_linear_scene<kCap>(2);
  s.num_agents = 0;
  EXPECT_EQ(validate_scene(s), Status::kNoAgents);
}

TEST(ValidateScene, RejectsMoreAgentsThanCapacity) {
  TestScene s = test::make_linear_scene<kCap>(kCap);
  s.num_agents = kCap + 1;
  EXPECT_EQ(validate_scene(s), Status::kTooManyAgents);
}

TEST(ValidateScene, RejectsNegativeCount) {
  TestScene s = test::make_linear_scene<kCap>(2);
  s.num_agents = -1;
  EXPECT_EQ(validate_scene(s), Status::kInvalidArgument);
}

TEST(ValidateScene, RejectsNaNAndInfWithLocation) {
  const float bad_values[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                              -std::numeric_limits<float>::infinity()};
  for (const float bad : bad_values) {
    for (const bool in_x : {true, false}) {
      TestScene s = test::make_linear_scene<kCap>(3);
      (in_x ? s.positions[2][5].x : s.positions[2][5].y) = bad;
      ValidationDetail d;
      EXPECT_EQ(validate_scene(s, &d), Status::kNonFiniteInput);
      EXPECT_EQ(d.agent, 2);
      EXPECT_EQ(d.step, 5);
    }
  }
}

TEST(ValidateScene, IgnoresGarbageBeyondLiveAgents) {
  TestScene s = test::make_linear_scene<kCap>(kCap);
  s.num_agents = 2;
  s.positions[5][0].x = std::numeric_limits<float>::quiet_NaN();
  s.agent_ids[6] = s.agent_ids[0];
  s.observed_mask[7] = 0;
  EXPECT_EQ(validate_scene(s), Status::kOk);
}

TEST(ValidateScene, RejectsAbsurdCoordinates) {
  TestScene s = test::make_linear_scene<kCap>(2);
  s.positions[1][0].x = kMaxAbsCoordinate;  // the bound itself is allowed
  s.positions[1][1].y = -kMaxAbsCoordinate;
  EXPECT_EQ(validate_scene(s), Status::kOk);
  s.positions[1][3].y = -1.0000001e6f;
  ValidationDetail d;
  EXPECT_EQ(validate_scene(s, &d), Status::kCoordinateOutOfRange);
  EXPECT_EQ(d.agent, 1);
  EXPECT_EQ(d.step, 3);
  s.positions[1][3].y = 0.0f;
  s.positions[0][7].x = 3.0e7f;
  EXPECT_EQ(validate_scene(s), Status::kCoordinateOutOfRange);
}

TEST(ValidateScene, RejectsTrackGap) {
  TestScene s = test::make_linear_scene<kCap>(3);
  s.observed_mask[1] = static_cast<std::uint8_t>(TestScene::kAllObserved & ~(1u << 4));
  ValidationDetail d;
  EXPECT_EQ(validate_scene(s, &d), Status::kTrackGap);
  EXPECT_EQ(d.agent, 1);
  EXPECT_EQ(d.step, 4);
}

TEST(ValidateScene, RejectsDuplicatedAgentId) {
  TestScene s = test::make_linear_scene<kCap>(4);
  s.agent_ids[3] = s.agent_ids[1];
  ValidationDetail d;
  EXPECT_EQ(validate_scene(s, &d), Status::kDuplicateAgentId);
  EXPECT_EQ(d.agent, 3);
  EXPECT_EQ(d.other_agent, 1);
}

TEST(ValidateScene, RejectsInvalidClassId) {
  TestScene s = test::make_linear_scene<kCap>(2);
  s.class_ids[0] = static_cast<std::int8_t>(AgentClass::kBiker);
  EXPECT_EQ(validate_scene(s), Status::kOk);
  s.class_ids[1] = kNumAgentClasses;
  EXPECT_EQ(validate_scene(s), Status::kInvalidClassId);
  s.class_ids[1] = -2;
  EXPECT_EQ(validate_scene(s), Status::kInvalidClassId);
}

// The documented order (validate.hpp): count, gaps, then the points scanned agent by agent and
// step by step, the first bad point deciding between kNonFiniteInput and kCoordinateOutOfRange,
// then class ids, then duplicate ids. (Issue 15: the comment once said NaN/Inf always came first,
// while the code let the first bad point decide; the comment now says what the code does.)
TEST(ValidateScene, ReportsTheFirstClassInTheDocumentedOrder) {
  TestScene s = test::make_linear_scene<kCap>(5);
  s.agent_ids[0] = s.agent_ids[1];                                                // duplicate id
  s.class_ids[1] = kNumAgentClasses;                                              // invalid class
  s.positions[2][6].x = 2.0f * kMaxAbsCoordinate;                                 // out of range
  s.positions[3][0].y = std::numeric_limits<float>::quiet_NaN();                  // non-finite
  s.observed_mask[4] = static_cast<std::uint8_t>(TestScene::kAllObserved & ~1u);  // gap
  ValidationDetail d;
  EXPECT_EQ(validate_scene(s, &d), Status::kTrackGap);
  EXPECT_EQ(d.agent, 4);
  s.observed_mask[4] = TestScene::kAllObserved;
  EXPECT_EQ(validate_scene(s, &d), Status::kCoordinateOutOfRange);  // agent 2's point comes first
  EXPECT_EQ(d.agent, 2);
  EXPECT_EQ(d.step, 6);
  s.positions[2][6].x = 0.0f;
  EXPECT_EQ(validate_scene(s, &d), Status::kNonFiniteInput);
  EXPECT_EQ(d.agent, 3);
  EXPECT_EQ(d.step, 0);
  s.positions[3][0].y = 0.0f;
  EXPECT_EQ(validate_scene(s, &d), Status::kInvalidClassId);
  EXPECT_EQ(d.agent, 1);
  s.class_ids[1] = kNoClass;
  EXPECT_EQ(validate_scene(s, &d), Status::kDuplicateAgentId);
  EXPECT_EQ(d.agent, 1);
  EXPECT_EQ(d.other_agent, 0);
}

// The case both ways round: the first bad point decides.
TEST(ValidateScene, FirstBadPointDecidesBetweenNonFiniteAndOutOfRange) {
  TestScene s = test::make_linear_scene<kCap>(2);
  s.positions[0][7].x = 2.0f * kMaxAbsCoordinate;
  s.positions[1][0].x = std::numeric_limits<float>::quiet_NaN();
  ValidationDetail d;
  EXPECT_EQ(validate_scene(s, &d), Status::kCoordinateOutOfRange);
  EXPECT_EQ(d.agent, 0);
  s = test::make_linear_scene<kCap>(2);
  s.positions[0][3].y = -std::numeric_limits<float>::infinity();
  s.positions[1][0].y = 2.0f * kMaxAbsCoordinate;
  EXPECT_EQ(validate_scene(s, &d), Status::kNonFiniteInput);
  EXPECT_EQ(d.agent, 0);
  EXPECT_EQ(d.step, 3);
}

TEST(ValidateScene, AcceptsStationaryAndCoincidentAgents) {
  TestScene s = test::make_linear_scene<kCap>(3);
  for (int t = 0; t < kObsLen; ++t) {
    s.positions[0][t] = Point{4.0f, 4.0f};  // stationary: zero velocity
    s.positions[1][t] = Point{4.0f, 4.0f};  // on top of agent 0
  }
  EXPECT_EQ(validate_scene(s), Status::kOk);
}

TEST(StatusName, NamesEveryCode) {
  EXPECT_STREQ(status_name(Status::kOk), "ok");
  EXPECT_STREQ(status_name(Status::kTrackGap), "track_gap");
  EXPECT_STREQ(status_name(Status::kMisalignedBuffer), "misaligned_buffer");
  EXPECT_STREQ(status_name(Status::kOutsideModelRange), "outside_model_range");
  EXPECT_STREQ(status_name(Status::kStaleUpdate), "stale_update");
  std::set<std::string> names;
  for (int code = 0; code <= static_cast<int>(Status::kStaleUpdate); ++code) {
    const std::string name = status_name(static_cast<Status>(code));
    EXPECT_NE(name, "unknown") << code;
    EXPECT_TRUE(names.insert(name).second) << name;
  }
  EXPECT_STREQ(status_name(static_cast<Status>(static_cast<int>(Status::kStaleUpdate) + 1)), "unknown");
  EXPECT_STREQ(status_name(static_cast<Status>(200)), "unknown");
}

}  // namespace
}  // namespace trajmicro

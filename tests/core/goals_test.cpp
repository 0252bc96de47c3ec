// Goal retrieval's soft-DTW and k-means (core/goals.hpp): values against a double-precision
// textbook implementation and hand-worked cases, limits, bad input, determinism, and no heap.
#include "trajmicro/goals.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "../support/alloc_guard.hpp"

namespace trajmicro {
namespace {

// The same recurrence in double with the library's exp and log; gamma == 0 gives DTW (a hard min).
double soft_dtw_double(const std::vector<Point>& a, const std::vector<Point>& b, double gamma) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> r(a.size() + 1, std::vector<double>(b.size() + 1, inf));
  r[0][0] = 0.0;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const double dx = double(a[i - 1].x) - b[j - 1].x, dy = double(a[i - 1].y) - b[j - 1].y;
      const double v[3] = {r[i - 1][j - 1], r[i - 1][j], r[i][j - 1]};
      const double m = std::min({v[0], v[1], v[2]});
      double sum = 0.0;
      for (double x : v) sum += x == inf || gamma == 0.0 ? 0.0 : std::exp((m - x) / gamma);
      r[i][j] = dx * dx + dy * dy + (gamma == 0.0 ? m : m - gamma * std::log(sum));
    }
  }
  return r[a.size()][b.size()];
}

std::vector<Point> walk(std::mt19937& rng, int len) {
  std::normal_distribution<float> step(0.0f, 0.5f);
  std::vector<Point> p(static_cast<std::size_t>(len));
  float x = step(rng) * 4.0f, y = step(rng) * 4.0f;
  for (Point& q : p) {
    x += step(rng);
    y += step(rng);
    q = Point{x, y};
  }
  return p;
}

float soft_dtw_of(const std::vector<Point>& a, const std::vector<Point>& b, float gamma) {
  float value = -1.0f;
  EXPECT_EQ(goals::soft_dtw(a.data(), static_cast<int>(a.size()), b.data(), static_cast<int>(b.size()), gamma, &value),
            Status::kOk);
  return value;
}

TEST(SoftDtw, HandWorkedValues) {
  const std::vector<Point> origin = {{0.0f, 0.0f}}, one = {{1.0f, 0.0f}};
  EXPECT_EQ(soft_dtw_of(origin, one, 2.0f), 1.0f);
  // R(1,1) = 0, R(1,2) = R(2,1) = 1, R(2,2) = 0 + softmin(0, 1, 1) = -log(1 + 2 / e) with gamma 1.
  const std::vector<Point> ab = {{0.0f, 0.0f}, {1.0f, 0.0f}};
  EXPECT_NEAR(soft_dtw_of(ab, ab, 1.0f), -std::log(1.0 + 2.0 / std::exp(1.0)), 1e-6);
}

TEST(SoftDtw, MatchesDoublePrecisionOnRandomWalks) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const int la = 1 + trial % goals::kMaxSequence, lb = 1 + (trial * 7) % goals::kMaxSequence;
    const auto a = walk(rng, la), b = walk(rng, lb);
    for (float gamma : {0.1f, 2.0f}) {
      const double want = soft_dtw_double(a, b, gamma);
      EXPECT_NEAR(soft_dtw_of(a, b, gamma), want, 1e-5 * (std::abs(want) + 1.0)) << la << " x " << lb;
    }
  }
}

// softmin lies in [min - gamma log 3, min], so soft-DTW is within gamma log 3 per step of DTW.
TEST(SoftDtw, SmallGammaApproachesDtw) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 50; ++trial) {
    const auto a = walk(rng, 8), b = walk(rng, 8);
    const float gamma = 0.01f;
    const double dtw = soft_dtw_double(a, b, 0.0), value = soft_dtw_of(a, b, gamma);
    EXPECT_LE(value, dtw + 1e-4 * (dtw + 1.0));
    EXPECT_GE(value, dtw - gamma * std::log(3.0) * 15 - 1e-4 * (dtw + 1.0));
  }
}

TEST(SoftDtw, DivergenceIsZeroOnItselfAndNonNegative) {
  std::mt19937 rng(13);
  for (int trial = 0; trial < 50; ++trial) {
    const auto a = walk(rng, 8), b = walk(rng, 8);
    float self = -1.0f, other = -1.0f;
    ASSERT_EQ(goals::soft_dtw_divergence(a.data(), 8, a.data(), 8, 2.0f, &self), Status::kOk);
    EXPECT_EQ(self, 0.0f);
    ASSERT_EQ(goals::soft_dtw_divergence(a.data(), 8, b.data(), 8, 2.0f, &other), Status::kOk);
    EXPECT_GE(other, -1e-3f);
  }
}

TEST(SoftDtw, RefusesBadInputAndLeavesTheValue) {
  std::vector<Point> a(goals::kMaxSequence + 1, Point{0.0f, 0.0f});
  float value = 7.0f;
  const Point* p = a.data();
  EXPECT_EQ(goals::soft_dtw(nullptr, 1, p, 1, 2.0f, &value), Status::kInvalidArgument);
  EXPECT_EQ(goals::soft_dtw(p, 1, p, 1, 2.0f, nullptr), Status::kInvalidArgument);
  EXPECT_EQ(goals::soft_dtw(p, 0, p, 1, 2.0f, &value), Status::kInvalidArgument);
  EXPECT_EQ(goals::soft_dtw(p, 1, p, goals::kMaxSequence + 1, 2.0f, &value), Status::kInvalidArgument);
  for (float gamma : {0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()})
    EXPECT_EQ(goals::soft_dtw(p, 1, p, 1, gamma, &value), Status::kInvalidArgument) << gamma;
  a[3].y = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(goals::soft_dtw_divergence(p, 4, p, 1, 2.0f, &value), Status::kNonFiniteInput);
  a[3].y = 2.0e6f;
  EXPECT_EQ(goals::soft_dtw_divergence(p, 1, p, 4, 2.0f, &value), Status::kCoordinateOutOfRange);
  EXPECT_EQ(value, 7.0f);
}

// Three blobs of 40 points around well-separated means.
std::vector<Point> blobs(std::mt19937& rng, const std::vector<Point>& means) {
  std::normal_distribution<float> noise(0.0f, 0.3f);
  std::vector<Point> p;
  for (int i = 0; i < 40; ++i) {
    for (const Point& m : means) p.push_back(Point{m.x + noise(rng), m.y + noise(rng)});
  }
  return p;
}

TEST(KMeans, FindsSeparatedClustersForEverySeed) {
  std::mt19937 rng(14);
  const std::vector<Point> means = {{-5.0f, 0.0f}, {0.0f, 5.0f}, {6.0f, -1.0f}};
  const auto p = blobs(rng, means);
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    Point centres[3];
    std::vector<int> owner(p.size());
    ASSERT_EQ(goals::kmeans(p.data(), static_cast<int>(p.size()), {3, 100, seed}, centres, owner.data()), Status::kOk);
    for (const Point& m : means) {
      double nearest = 1e9;
      for (const Point& c : centres) nearest = std::min(nearest, std::hypot(double(c.x) - m.x, double(c.y) - m.y));
      EXPECT_LT(nearest, 0.2) << "seed " << seed;
    }
    for (std::size_t i = 3; i < p.size(); ++i) EXPECT_EQ(owner[i], owner[i % 3]) << "seed " << seed;
  }
}

TEST(KMeans, DeterministicAndDegenerateCases) {
  std::mt19937 rng(15);
  const auto p = blobs(rng, {{0.0f, 0.0f}, {1.0f, 1.0f}, {2.0f, 0.0f}});
  const int n = static_cast<int>(p.size());
  Point first[20], second[20];
  ASSERT_EQ(goals::kmeans(p.data(), n, {}, first, nullptr), Status::kOk);
  ASSERT_EQ(goals::kmeans(p.data(), n, {}, second, nullptr), Status::kOk);
  for (int k = 0; k < 20; ++k) {
    EXPECT_EQ(std::memcmp(&first[k], &second[k], sizeof(Point)), 0) << k;
  }
  // As many centres as points: every point is a centre.
  Point own[5];
  ASSERT_EQ(goals::kmeans(p.data(), 5, {5, 10, 3}, own, nullptr), Status::kOk);
  for (int i = 0; i < 5; ++i) {
    EXPECT_TRUE(std::any_of(own, own + 5, [&](const Point& c) { return c.x == p[i].x && c.y == p[i].y; })) << i;
  }
  // One distinct point: every centre lands on it.
  const std::vector<Point> same(10, Point{1.5f, -2.0f});
  Point centres[3];
  ASSERT_EQ(goals::kmeans(same.data(), 10, {3, 10, 0}, centres, nullptr), Status::kOk);
  for (const Point& c : centres) EXPECT_TRUE(c.x == 1.5f && c.y == -2.0f);
}

TEST(KMeans, RefusesBadInput) {
  std::vector<Point> p(goals::kMaxPoints + 1, Point{0.0f, 0.0f});
  Point centres[goals::kMaxCentres + 1];
  centres[0] = Point{9.0f, 9.0f};
  EXPECT_EQ(goals::kmeans(nullptr, 4, {}, centres, nullptr), Status::kInvalidArgument);
  EXPECT_EQ(goals::kmeans(p.data(), 4, {}, nullptr, nullptr), Status::kInvalidArgument);
  EXPECT_EQ(goals::kmeans(p.data(), 0, {1, 10, 0}, centres, nullptr), Status::kInvalidArgument);
  EXPECT_EQ(goals::kmeans(p.data(), goals::kMaxPoints + 1, {1, 10, 0}, centres, nullptr), Status::kInvalidArgument);
  EXPECT_EQ(goals::kmeans(p.data(), 4, {5, 10, 0}, centres, nullptr), Status::kInvalidArgument);  // centres > points
  EXPECT_EQ(goals::kmeans(p.data(), 100, {0, 10, 0}, centres, nullptr), Status::kInvalidArgument);
  EXPECT_EQ(goals::kmeans(p.data(), 100, {goals::kMaxCentres + 1, 10, 0}, centres, nullptr), Status::kInvalidArgument);
  EXPECT_EQ(goals::kmeans(p.data(), 100, {2, 0, 0}, centres, nullptr), Status::kInvalidArgument);
  p[50].x = std::numeric_limits<float>::infinity();
  EXPECT_EQ(goals::kmeans(p.data(), 100, {2, 10, 0}, centres, nullptr), Status::kNonFiniteInput);
  p[50].x = -3.0e6f;
  EXPECT_EQ(goals::kmeans(p.data(), 100, {2, 10, 0}, centres, nullptr), Status::kCoordinateOutOfRange);
  EXPECT_EQ(centres[0].x, 9.0f);
}

// The goal math at its largest sizes allocates nothing.
TEST(GoalsNoAllocation, GoalMathAllocatesNothing) {
  std::mt19937 rng(16);
  const auto a = walk(rng, goals::kMaxSequence), b = walk(rng, goals::kMaxSequence);
  std::vector<Point> points(goals::kMaxPoints);
  for (Point& q : points) q = walk(rng, 1)[0];
  std::vector<Point> centres(goals::kMaxCentres);
  std::vector<int> owner(points.size());
  float value = 0.0f;
  Status results[2];
  std::size_t allocations = 0;
  {
    test::NoAllocationScope guard;
    results[0] = goals::soft_dtw_divergence(a.data(), goals::kMaxSequence, b.data(), goals::kMaxSequence, 2.0f, &value);
    results[1] =
        goals::kmeans(points.data(), goals::kMaxPoints, {goals::kMaxCentres, 100, 1}, centres.data(), owner.data());
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(results[0], Status::kOk);
  EXPECT_EQ(results[1], Status::kOk);
}

}  // namespace
}  // namespace trajmicro

namespace trajmicro {
namespace {

// numpy.gradient of the displacements, written out (spacing 0.6): a constant-velocity track has
// zero gradient inside and the jump from d[0] = 0 at both ends of the first step.
TEST(GoalRetrieval, MatchingFeatureIsNumpysGradientOfTheDisplacements) {
  Point track[20];
  for (int t = 0; t < 20; ++t) track[t] = Point{0.5f * static_cast<float>(t), -0.25f * static_cast<float>(t)};
  Point f[goals::kFeatureSteps];
  ASSERT_EQ(goals::matching_feature(track, 8, f), Status::kOk);
  EXPECT_EQ(f[0].x, 0.5f / 0.6f);
  EXPECT_EQ(f[1].x, 0.5f / 1.2f);  // (d[2] - d[0]) / 1.2
  for (int t = 2; t < 8; ++t) EXPECT_EQ(f[t].x, 0.0f) << t;
  EXPECT_EQ(f[0].y, -0.25f / 0.6f);
  // Published (20 steps): step 7 is a central difference reading step 8.
  track[8].x += 1.0f;
  ASSERT_EQ(goals::matching_feature(track, 20, f), Status::kOk);
  EXPECT_GT(f[7].x, 0.0f);
  Point observed[goals::kFeatureSteps];
  ASSERT_EQ(goals::matching_feature(track, 8, observed), Status::kOk);
  EXPECT_EQ(observed[7].x, 0.0f);  // the deployable feature never sees it
  EXPECT_EQ(goals::matching_feature(track, 1, observed), Status::kInvalidArgument);
  EXPECT_EQ(goals::matching_feature(track, goals::kMaxSequence + 1, observed), Status::kInvalidArgument);
  EXPECT_EQ(goals::matching_feature(nullptr, 8, observed), Status::kInvalidArgument);
}

// From stored displacements: the same bits as from the positions they were taken of.
TEST(GoalRetrieval, DisplacementFeatureEqualsTheFeatureOfThePositions) {
  Point track[20], d[20];
  for (int t = 0; t < 20; ++t) {
    track[t] = Point{0.37f * static_cast<float>(t * t % 7), -0.21f * static_cast<float>(t % 5)};
    d[t] = t == 0 ? Point{0.0f, 0.0f} : Point{track[t].x - track[t - 1].x, track[t].y - track[t - 1].y};
  }
  for (int steps : {2, 8, 20}) {
    Point from_positions[goals::kFeatureSteps], from_displacements[goals::kFeatureSteps];
    ASSERT_EQ(goals::matching_feature(track, steps, from_positions), Status::kOk);
    ASSERT_EQ(goals::displacement_feature(d, steps, from_displacements), Status::kOk);
    for (int t = 0; t < (steps < 8 ? steps : 8); ++t) {
      EXPECT_EQ(from_positions[t].x, from_displacements[t].x) << steps << " " << t;
      EXPECT_EQ(from_positions[t].y, from_displacements[t].y) << steps << " " << t;
    }
  }
  Point f[goals::kFeatureSteps];
  EXPECT_EQ(goals::displacement_feature(d, 1, f), Status::kInvalidArgument);
  EXPECT_EQ(goals::displacement_feature(nullptr, 8, f), Status::kInvalidArgument);
}

struct RandomDatabase {
  std::vector<Point> features, finals;
  std::vector<float> self_terms;
  goals::GoalDatabase view() const {
    return {static_cast<int>(finals.size()), features.data(), self_terms.data(), finals.data()};
  }
};

RandomDatabase random_database(std::mt19937& rng, int entries) {
  std::normal_distribution<float> v(0.0f, 0.4f);
  RandomDatabase db;
  for (int e = 0; e < entries; ++e) {
    for (int t = 0; t < goals::kFeatureSteps; ++t) db.features.push_back(Point{v(rng), v(rng)});
    // Repeat some entries exactly: ties must keep index order.
    if (e % 7 == 6) {
      for (int t = 0; t < goals::kFeatureSteps; ++t) db.features[db.features.size() - 8 + t] = db.features[t];
    }
    db.finals.push_back(Point{v(rng), v(rng)});
    float self = 0;
    EXPECT_EQ(goals::soft_dtw(&db.features[db.features.size() - 8], 8, &db.features[db.features.size() - 8], 8,
                              goals::kGoalGamma, &self),
              Status::kOk);
    db.self_terms.push_back(self);
  }
  return db;
}

TEST(GoalRetrieval, NearestEntriesAreTheSortedDivergences) {
  std::mt19937 rng(16);
  const RandomDatabase db = random_database(rng, 400);
  const goals::GoalDatabase view = db.view();
  for (int trial = 0; trial < 5; ++trial) {
    const Point* query = &db.features[static_cast<std::size_t>(trial * 8)];
    std::vector<std::pair<float, int>> all;
    for (int e = 0; e < view.entries; ++e) {
      float ab = 0, aa = 0;
      ASSERT_EQ(goals::soft_dtw(query, 8, &db.features[static_cast<std::size_t>(e) * 8], 8, 2.0f, &ab), Status::kOk);
      ASSERT_EQ(goals::soft_dtw(query, 8, query, 8, 2.0f, &aa), Status::kOk);
      all.push_back({ab - 0.5f * (aa + db.self_terms[static_cast<std::size_t>(e)]), e});
    }
    std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    int nearest[100];
    ASSERT_EQ(goals::nearest_entries(view, query, 100, nearest), Status::kOk);
    for (int k = 0; k < 100; ++k) ASSERT_EQ(nearest[k], all[static_cast<std::size_t>(k)].second) << k;
    EXPECT_EQ(nearest[0], trial);  // itself (divergence 0), or its first exact copy
  }
  int nearest[4];
  EXPECT_EQ(goals::nearest_entries(view, db.features.data(), 0, nearest), Status::kInvalidArgument);
  EXPECT_EQ(goals::nearest_entries(view, db.features.data(), goals::kMaxRetrieved + 1, nearest),
            Status::kInvalidArgument);
  Point bad[8] = {};
  bad[3].y = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(goals::nearest_entries(view, bad, 4, nearest), Status::kNonFiniteInput);
  Point huge[8] = {};
  huge[5].x = -2.0f * goals::kMaxFeatureMagnitude;  // would overflow the squared distances
  EXPECT_EQ(goals::nearest_entries(view, huge, 4, nearest), Status::kCoordinateOutOfRange);
  huge[5].x = -goals::kMaxFeatureMagnitude;  // the bound itself is accepted
  EXPECT_EQ(goals::nearest_entries(view, huge, 4, nearest), Status::kOk);
}

TEST(GoalRetrieval, HypothesesAreCentresLargestClusterFirst) {
  // Finals in three tight groups of 50, 30 and 20: the centres come out by group size.
  RandomDatabase db;
  std::mt19937 rng(3);
  std::normal_distribution<float> jitter(0.0f, 0.01f);
  const Point group[3] = {{1.0f, 0.0f}, {-1.0f, 1.0f}, {0.0f, -2.0f}};
  const int size_of[3] = {20, 50, 30};
  std::vector<int> nearest;
  for (int g = 0; g < 3; ++g) {
    for (int i = 0; i < size_of[g]; ++i) {
      db.finals.push_back(Point{group[g].x + jitter(rng), group[g].y + jitter(rng)});
      nearest.push_back(static_cast<int>(nearest.size()));
    }
  }
  db.features.assign(db.finals.size() * 8, Point{0, 0});
  db.self_terms.assign(db.finals.size(), 0.0f);
  goals::KMeansOptions options;
  options.centres = 3;
  Point goals_out[3];
  int sizes[3];
  ASSERT_EQ(goals::goal_hypotheses(db.view(), nearest.data(), 100, options, goals_out, sizes), Status::kOk);
  EXPECT_EQ(sizes[0], 50);
  EXPECT_EQ(sizes[1], 30);
  EXPECT_EQ(sizes[2], 20);
  EXPECT_NEAR(goals_out[0].x, -1.0f, 0.01f);
  EXPECT_NEAR(goals_out[1].y, -2.0f, 0.01f);
  EXPECT_NEAR(goals_out[2].x, 1.0f, 0.01f);
  int bad_index[1] = {100};
  options.centres = 1;
  EXPECT_EQ(goals::goal_hypotheses(db.view(), bad_index, 1, options, goals_out, sizes), Status::kInvalidArgument);
}

}  // namespace
}  // namespace trajmicro

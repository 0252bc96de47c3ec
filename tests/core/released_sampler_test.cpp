// The released sampler in our deterministic form (released_sampler.hpp) and k-means' inits.
#include "trajmicro/released_sampler.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/golden.hpp"
#include "support/scene_builders.hpp"

namespace trajmicro {
namespace {

float inertia(const Point* points, int count, const Point* centres, int k) {
  float total = 0.0f;
  for (int i = 0; i < count; ++i) {
    float best = INFINITY;
    for (int c = 0; c < k; ++c) {
      const float dx = points[i].x - centres[c].x, dy = points[i].y - centres[c].y;
      best = std::fmin(best, dx * dx + dy * dy);
    }
    total += best;
  }
  return total;
}

// More inits never end worse than the first alone, and one init is the plain k-means.
TEST(KMeansInits, TheBestOfSeveralInitsIsKept) {
  std::uint32_t state = 3;
  Point points[300];
  for (Point& p : points) p = Point{test::xorshift_value(&state, 2000u), test::xorshift_value(&state, 2000u)};
  auto scratch = std::make_unique<goals::KMeansLargeScratch>();
  goals::KMeansOptions one;
  one.centres = 12;
  goals::KMeansOptions ten = one;
  ten.inits = 10;
  Point a[goals::kMaxCentres], b[goals::kMaxCentres], c[goals::kMaxCentres];
  ASSERT_EQ(goals::kmeans_large(points, 300, one, a, *scratch), Status::kOk);
  ASSERT_EQ(goals::kmeans(points, 256, one, c, nullptr), Status::kOk);  // the stack variant, its limit
  ASSERT_EQ(goals::kmeans_large(points, 300, ten, b, *scratch), Status::kOk);
  EXPECT_LE(inertia(points, 300, b, 12), inertia(points, 300, a, 12));
  Point d[goals::kMaxCentres];
  ASSERT_EQ(goals::kmeans_large(points, 256, one, d, *scratch), Status::kOk);
  EXPECT_EQ(std::memcmp(c, d, sizeof(Point) * 12), 0);  // the same algorithm and bits
  ten.inits = 0;
  EXPECT_EQ(goals::kmeans_large(points, 300, ten, b, *scratch), Status::kInvalidArgument);
  EXPECT_EQ(goals::kmeans(points, 257, one, c, nullptr), Status::kInvalidArgument);
  EXPECT_EQ(goals::kmeans_large(points, goals::kMaxLargePoints + 1, one, c, *scratch), Status::kInvalidArgument);
}

// K points of standard-normal scale (k-means centres of N(0, I) draws, x 0.8): deterministic in the
// key, spread around the origin, different for another window.
TEST(ReleasedSampler, PointsAreCentresOfNormalDrawsAndDependOnTheKey) {
  auto scratch = std::make_unique<ReleasedSamplerScratch>();
  Point p[20], q[20], r[20];
  ASSERT_EQ(released_sampler_points(SampleKey{5, 9}, 20, p, *scratch), Status::kOk);
  ASSERT_EQ(released_sampler_points(SampleKey{5, 9}, 20, q, *scratch), Status::kOk);
  ASSERT_EQ(released_sampler_points(SampleKey{5, 10}, 20, r, *scratch), Status::kOk);
  EXPECT_EQ(std::memcmp(p, q, sizeof p), 0);
  EXPECT_NE(std::memcmp(p, r, sizeof p), 0);
  float mx = 0.0f, my = 0.0f, spread = 0.0f;
  for (const Point& v : p) {
    mx += v.x / 20.0f;
    my += v.y / 20.0f;
    spread += (v.x * v.x + v.y * v.y) / 20.0f;
    EXPECT_LT(std::fabs(v.x), 0.8f * 4.0f);
  }
  EXPECT_LT(std::fabs(mx), 0.2f);
  EXPECT_LT(std::fabs(my), 0.2f);
  // Mean squared radius: scikit-learn's centres of 1000 numpy normals (K = 20, 10 inits, x 0.8)
  // give 1.52, 1.71 and 1.72 for seeds 0, 1, 2; collapsed centres would give about 0.
  EXPECT_GT(spread, 1.0f);
  EXPECT_LT(spread, 2.5f);
  EXPECT_EQ(released_sampler_points(SampleKey{5, 9}, 0, p, *scratch), Status::kInvalidArgument);
  EXPECT_EQ(released_sampler_points(SampleKey{5, 9}, goals::kMaxCentres + 1, p, *scratch), Status::kInvalidArgument);
}

// A sample is the mean trajectory shifted by chol(Sigma) r at every step: with rho = 0 and a unit
// spread, step t moves by mean + r, so sample k's position after t + 1 steps is the mean
// trajectory's plus (t + 1) r_k.
TEST(ReleasedSampler, EachSampleIsOneCoherentShiftOfTheMeanTrajectory) {
  const Scene<4> scene = test::make_linear_scene<4>(2);
  auto prediction = std::make_unique<Prediction<4, 3>>();
  prediction->num_agents = 2;
  for (int t = 0; t < kPredLen; ++t) {
    for (int i = 0; i < 2; ++i) prediction->head[t][i] = StepGaussian{0.5f, -0.25f, 0.0f, 0.0f, 0.0f};
  }
  const Point points[3] = {{1.0f, 0.0f}, {0.0f, 2.0f}, {-0.5f, 0.5f}};
  ASSERT_EQ(sample_futures_points(scene, prediction->head, 2, prediction->samples, 0, 3, points), Status::kOk);
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 2; ++i) {
      const Point last = scene.positions[i][kObsLen - 1];
      for (int t = 0; t < kPredLen; ++t) {
        const float steps = static_cast<float>(t + 1);
        EXPECT_FLOAT_EQ(prediction->samples[k][i][t].x, last.x + steps * (0.5f + points[k].x));
        EXPECT_FLOAT_EQ(prediction->samples[k][i][t].y, last.y + steps * (-0.25f + points[k].y));
      }
    }
  }
  EXPECT_EQ(sample_futures_points(scene, prediction->head, 2, prediction->samples, 1, 3, points),
            Status::kInvalidArgument);  // past MaxSamples
  EXPECT_EQ(sample_futures_points(scene, prediction->head, 3, prediction->samples, 0, 1, points),
            Status::kInvalidArgument);  // a head of another scene
  prediction->head[4][1].mean_dx = NAN;
  EXPECT_EQ(sample_futures_points(scene, prediction->head, 2, prediction->samples, 0, 1, points),
            Status::kNonFiniteInput);
}

// The PyTorch side's port of our k-means (training/trajmicro_train/ours_kmeans.py, which lets the
// reference pick the C++'s goals) gives these bits: tests/golden/kmeans/cases.json.
TEST(CoreKMeans, EqualsTheNumpyPort) {
  std::ifstream file(test::source_dir() / "tests/golden/kmeans/cases.json");
  ASSERT_TRUE(file) << "tests/golden/kmeans/cases.json";
  const nlohmann::json golden = nlohmann::json::parse(file);
  const auto floats = [](const nlohmann::json& list) {
    std::vector<float> out;
    for (const auto& v : list) out.push_back(static_cast<float>(std::strtod(v.get<std::string>().c_str(), nullptr)));
    return out;
  };
  auto scratch = std::make_unique<goals::KMeansLargeScratch>();
  int checked = 0;
  for (const auto& c : golden["cases"]) {
    const std::vector<float> xy = floats(c["points"]), want = floats(c["centres"]);
    std::vector<Point> points;
    for (std::size_t i = 0; i < xy.size(); i += 2) points.push_back(Point{xy[i], xy[i + 1]});
    goals::KMeansOptions options;
    options.centres = c["k"].get<int>();
    options.inits = c["inits"].get<int>();
    options.seed = c["seed"].get<std::uint64_t>();
    options.max_iterations = c["max_iterations"].get<int>();
    Point got[goals::kMaxCentres];
    const int n = static_cast<int>(points.size());
    ASSERT_EQ(n <= goals::kMaxPoints ? goals::kmeans(points.data(), n, options, got, nullptr)
                                     : goals::kmeans_large(points.data(), n, options, got, *scratch),
              Status::kOk);
    for (int k = 0; k < options.centres; ++k) {
      EXPECT_EQ(got[k].x, want[static_cast<std::size_t>(2 * k)]) << "case " << checked << " centre " << k;
      EXPECT_EQ(got[k].y, want[static_cast<std::size_t>(2 * k + 1)]) << "case " << checked << " centre " << k;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 4);
}

// The float32 retrieval of the PyTorch side (philox.det_exp, uniedge_goals.soft_dtw_f32) is core's:
// det::exp over a sweep and soft-DTW on random 8-step pairs, bit for bit.
TEST(CoreKMeans, RetrievalArithmeticEqualsTheNumpyPort) {
  std::ifstream file(test::source_dir() / "tests/golden/kmeans/cases.json");
  ASSERT_TRUE(file);
  const nlohmann::json golden = nlohmann::json::parse(file);
  const auto floats = [](const nlohmann::json& list) {
    std::vector<float> out;
    for (const auto& v : list) out.push_back(static_cast<float>(std::strtod(v.get<std::string>().c_str(), nullptr)));
    return out;
  };
  const std::vector<float> x = floats(golden["det_exp"]["x"]), y = floats(golden["det_exp"]["y"]);
  ASSERT_EQ(x.size(), y.size());
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_EQ(det::exp(x[i]), y[i]) << "exp(" << x[i] << ")";
  const std::vector<float> a = floats(golden["soft_dtw"]["a"]), b = floats(golden["soft_dtw"]["b"]);
  const std::vector<float> value = floats(golden["soft_dtw"]["value"]);
  for (std::size_t m = 0; m < value.size(); ++m) {
    Point pa[8], pb[8];
    for (int t = 0; t < 8; ++t) {
      pa[t] = Point{a[(m * 8 + static_cast<std::size_t>(t)) * 2], a[(m * 8 + static_cast<std::size_t>(t)) * 2 + 1]};
      pb[t] = Point{b[(m * 8 + static_cast<std::size_t>(t)) * 2], b[(m * 8 + static_cast<std::size_t>(t)) * 2 + 1]};
    }
    float got = 0.0f;
    ASSERT_EQ(goals::soft_dtw(pa, 8, pb, 8, 2.0f, &got), Status::kOk);
    EXPECT_EQ(got, value[m]) << "pair " << m;
  }
}

}  // namespace
}  // namespace trajmicro

// The footprint contract: validation, prediction, sampling and metrics never touch the heap.
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <vector>

#include "../support/alloc_guard.hpp"
#include "../support/scene_builders.hpp"
#include "trajmicro/constant_velocity.hpp"
#include "trajmicro/metrics.hpp"
#include "trajmicro/sampling.hpp"

namespace trajmicro {
namespace {

// Keeps the optimiser from removing a deliberate allocation.
void* volatile g_sink;

TEST(NoAllocationGuard, CatchesOperatorNew) {
  test::NoAllocationScope guard;
  g_sink = new int(5);
  EXPECT_EQ(guard.allocations(), 1u);
  delete static_cast<int*>(g_sink);
}

TEST(NoAllocationGuard, CatchesStandardContainers) {
  test::NoAllocationScope guard;
  std::vector<float> v(100);
  g_sink = v.data();
  EXPECT_GE(guard.allocations(), 1u);
}

TEST(NoAllocationGuard, CatchesMallocFamily) {
  if (!test::malloc_family_trapped()) GTEST_SKIP() << "AddressSanitizer owns malloc in this build";
  test::NoAllocationScope guard;
  void* a = std::malloc(16);
  g_sink = a;
  void* b = std::calloc(4, 4);
  g_sink = b;
  a = std::realloc(a, 64);
  g_sink = a;
  EXPECT_EQ(guard.allocations(), 3u);
  std::free(a);
  std::free(b);
}

TEST(NoAllocationGuard, QuietOutsideAndInsideCleanCode) {
  test::NoAllocationScope guard;
  int local[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  g_sink = local;
  EXPECT_EQ(guard.allocations(), 0u);
}

constexpr int kCap = 64;
constexpr int kSamples = 20;

TEST(NoAllocation, ValidationPredictionSamplingAndMetrics) {
  // Buffers are set up before the guarded scope, as firmware would place them statically.
  struct Buffers {
    Scene<kCap> scene;
    Scene<kCap> empty_scene;
    Prediction<kCap, kSamples> prediction;
    GroundTruth<kCap> truth;
    Point mean_traj[kCap][kPredLen];
    AgentErrors errors[kCap];
  };
  const auto b = std::make_unique<Buffers>();
  b->scene = test::make_linear_scene<kCap>(kCap);
  b->empty_scene = b->scene;
  b->empty_scene.num_agents = 0;
  b->truth.num_agents = kCap;
  float log_sigma[kPredLen];
  for (float& s : log_sigma) s = -2.0f;
  const ConstantVelocity model(log_sigma);

  Status results[6];
  std::size_t allocations = 0;
  {
    test::NoAllocationScope guard;
    results[0] = validate_scene(b->scene);
    results[1] = model.predict(b->scene, b->prediction);
    results[2] = sample_futures(b->scene, b->prediction, kSamples, SampleKey{3, 4});
    results[3] = mean_trajectory(b->scene, b->prediction, b->mean_traj);
    results[4] = compute_agent_errors(b->prediction, b->mean_traj, b->truth, 1.0f, b->errors);
    results[5] = model.predict(b->empty_scene, b->prediction);  // error paths allocate nothing either
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(results[i], Status::kOk) << "call " << i;
  EXPECT_EQ(results[5], Status::kNoAgents);
}

}  // namespace
}  // namespace trajmicro

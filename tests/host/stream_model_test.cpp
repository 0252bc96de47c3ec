// Generated models fed by a TrackBuffer (docs/streaming.md): a scene of tracks 5,000 km away (a
// multiple of the origin quantum) gives the model the same bits as the same tracks near the
// origin, so the same predictions; and the predicted futures map back to the far coordinates.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <memory>

#include "sgcn_eth_16.hpp"
#include "trajmicro/track_buffer.hpp"
#ifdef TRAJMICRO_HAVE_MODEL_uniedge_official_16
#include "uniedge_official_16.hpp"
#endif

namespace trajmicro {
namespace {

constexpr double kShift = 5.0e6;

// Four pedestrians at 10 Hz for 3.2 s on curved paths, positions multiples of 2^-12 m (exact at
// 5,000 km too), every input shifted by `shift`.
template <int MaxTracks>
void walk(TrackBuffer<MaxTracks>& buffer, double shift) {
  for (int k = 0; k <= 32; ++k) {
    Detection d[4];
    for (int a = 0; a < 4; ++a) {
      const double x = (4096.0 * a + 5.0 * k * (a + 1) + 0.25 * k * k) / 4096.0;
      const double y = (2048.0 * (a % 2) - 3.0 * k * a) / 4096.0;
      d[a] = Detection{1000u + static_cast<std::uint64_t>(a), x + shift, y + shift, kNoClass};
    }
    ASSERT_EQ(buffer.update(1.7e9 + 0.1 * k, d, 4), Status::kOk) << k;
  }
}

template <typename Predict>
void expect_translation_invariant(Predict predict) {
  auto near = std::make_unique<TrackBuffer<8>>(), far = std::make_unique<TrackBuffer<8>>();
  walk(*near, 0.0);
  walk(*far, kShift);
  auto a = std::make_unique<StreamScene<16>>(), b = std::make_unique<StreamScene<16>>();
  ASSERT_EQ(near->scene(*a), Status::kOk);
  ASSERT_EQ(far->scene(*b), Status::kOk);
  ASSERT_EQ(a->scene.num_agents, 4);
  auto pa = std::make_unique<Prediction<16, 20>>(), pb = std::make_unique<Prediction<16, 20>>();
  ASSERT_EQ(predict(a->scene, *pa, SampleKey{1u, static_cast<std::uint32_t>(a->step)}), Status::kOk);
  ASSERT_EQ(predict(b->scene, *pb, SampleKey{1u, static_cast<std::uint32_t>(b->step)}), Status::kOk);
  EXPECT_EQ(std::memcmp(pa->head, pb->head, sizeof pa->head), 0);
  EXPECT_EQ(std::memcmp(pa->samples, pb->samples, sizeof pa->samples), 0);
  for (int k = 0; k < 20; ++k) {
    for (int i = 0; i < 4; ++i) {
      const WorldPoint wa = a->to_world(pa->samples[k][i][kPredLen - 1]);
      const WorldPoint wb = b->to_world(pb->samples[k][i][kPredLen - 1]);
      EXPECT_EQ(wb.x - wa.x, kShift);
      EXPECT_EQ(wb.y - wa.y, kShift);
    }
  }
}

TEST(StreamModel, SgcnPredictsTheSameFiveThousandKilometresAway) {
  namespace m = models::sgcn_eth_16;
  auto workspace = std::make_unique<m::Workspace>();
  expect_translation_invariant([&](const Scene<16>& s, Prediction<16, 20>& p, SampleKey key) {
    const Status status = m::predict(s, p, *workspace);
    return status != Status::kOk ? status : m::sample(s, p, 20, key, *workspace);
  });
}

#ifdef TRAJMICRO_HAVE_MODEL_uniedge_official_16
TEST(StreamModel, UniEdgePredictsTheSameFiveThousandKilometresAway) {
  namespace m = models::uniedge_official_16;
  auto workspace = std::make_unique<m::Workspace>();
  expect_translation_invariant([&](const Scene<16>& s, Prediction<16, 20>& p, SampleKey key) {
    return m::sample(s, p, 20, key, *workspace, Sampler::kReleased);
  });
}
#endif

}  // namespace
}  // namespace trajmicro

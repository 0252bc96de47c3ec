// Generated models fed by a TrackBuffer (docs/streaming.md): a scene of tracks 5,000 km away (a
// multiple of the origin quantum) gives the model the same bits as the same tracks near the
// origin, so the same predictions; and the predicted futures map back to the far coordinates.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <memory>

#include "sgcn_eth_16.hpp"
#include "sgcn_eth_16_c.h"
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

// The generated C track buffer (<name>_tracks_*, capacity 2 MaxAgents) is the C++ TrackBuffer.
TEST(StreamModel, TheCTrackBufferIsTheCxxOne) {
  auto c_tracks = std::make_unique<sgcn_eth_16_tracks>();  // zeroed, as a static C struct is
  auto c_scene = std::make_unique<sgcn_eth_16_tracked_scene>();
  auto cxx = std::make_unique<TrackBuffer<SGCN_ETH_16_MAX_TRACKS>>();
  auto cxx_scene = std::make_unique<StreamScene<16>>();
  const Detection one{1u, 0.0, 0.0, kNoClass};
  EXPECT_EQ(sgcn_eth_16_tracks_update(c_tracks.get(), 0.0, &one, 1, nullptr), TRAJMICRO_INVALID_ARGUMENT)
      << "a buffer never initialised has no grid";
  trajmicro_stream_config bad = trajmicro_stream_default_config();
  bad.step_seconds = -0.4;
  EXPECT_EQ(sgcn_eth_16_tracks_init(c_tracks.get(), &bad), TRAJMICRO_INVALID_ARGUMENT);
  EXPECT_EQ(sgcn_eth_16_tracks_init(nullptr, nullptr), TRAJMICRO_INVALID_ARGUMENT);
  ASSERT_EQ(sgcn_eth_16_tracks_init(c_tracks.get(), nullptr), TRAJMICRO_OK);
  EXPECT_EQ(c_tracks->state.config.coordinate_divisor, 1.0);  // the model's divisor
  EXPECT_EQ(c_tracks->state.config.step_seconds, 0.4);
  EXPECT_EQ(sgcn_eth_16_tracks_scene(c_tracks.get(), c_scene.get()), TRAJMICRO_NO_AGENTS);
  EXPECT_EQ(sgcn_eth_16_tracks_scene(c_tracks.get(), nullptr), TRAJMICRO_INVALID_ARGUMENT);
  // 40 tracks (more than the 32 slots), a third of them leaving after a second.
  for (int k = 0; k <= 40; ++k) {
    Detection d[40];
    int n = 0;
    for (int a = 0; a < 40; ++a) {
      if (a % 3 == 0 && k > 10) continue;
      d[n++] = Detection{static_cast<std::uint64_t>(7 * a + 3), 100.0 * a + 0.1 * k, -50.0 + 0.003 * a * k, kNoClass};
    }
    trajmicro_update_report c_report{}, cxx_report{};
    ASSERT_EQ(sgcn_eth_16_tracks_update(c_tracks.get(), 0.1 * k, d, n, &c_report), TRAJMICRO_OK);
    ASSERT_EQ(cxx->update(0.1 * k, d, n, &cxx_report), Status::kOk);
    EXPECT_EQ(std::memcmp(&c_report, &cxx_report, sizeof c_report), 0) << k;
  }
  ASSERT_EQ(sgcn_eth_16_tracks_scene(c_tracks.get(), c_scene.get()), TRAJMICRO_OK);
  ASSERT_EQ(cxx->scene(*cxx_scene), Status::kOk);
  const int n = cxx_scene->scene.num_agents;
  ASSERT_EQ(c_scene->scene.num_agents, n);
  EXPECT_EQ(n, 16);
  EXPECT_GT(cxx_scene->omitted, 0);
  EXPECT_EQ(c_scene->omitted, cxx_scene->omitted);
  EXPECT_EQ(std::memcmp(c_scene->scene.positions, cxx_scene->scene.positions, sizeof c_scene->scene.positions[0] * n),
            0);
  EXPECT_EQ(std::memcmp(c_scene->track_ids, cxx_scene->track_ids, sizeof c_scene->track_ids[0] * n), 0);
  EXPECT_EQ(std::memcmp(c_scene->scene.agent_ids, cxx_scene->scene.agent_ids, sizeof c_scene->scene.agent_ids[0] * n),
            0);
  EXPECT_EQ(c_scene->origin.x, cxx_scene->origin.x);
  EXPECT_EQ(c_scene->origin.y, cxx_scene->origin.y);
  EXPECT_EQ(c_scene->time, cxx_scene->time);
  EXPECT_EQ(c_scene->step, cxx_scene->step);
  // The scene goes to the model as it is.
  auto prediction = std::make_unique<sgcn_eth_16_prediction>();
  auto workspace = std::make_unique<sgcn_eth_16_workspace>();
  EXPECT_EQ(sgcn_eth_16_predict(&c_scene->scene, prediction.get(), workspace.get()), TRAJMICRO_OK);
  const Detection late{3u, 0.0, 0.0, kNoClass};
  EXPECT_EQ(sgcn_eth_16_tracks_update(c_tracks.get(), 4.0, &late, 1, nullptr), TRAJMICRO_STALE_UPDATE);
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

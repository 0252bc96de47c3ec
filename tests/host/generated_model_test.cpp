// Generated models (trajmicro-codegen, built by tests/CMakeLists.txt) against the float reference:
// bit for bit on every golden scene that fits and on random valid scenes of random size; zero heap
// use in forward + sampling; documented Status and untouched outputs on bad input; and a digest of
// the outputs that every build flavour (-O0, -O3, sanitizers, clang, cross) must reproduce.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include "../support/alloc_guard.hpp"
#include "../support/golden.hpp"
#include "../support/output_digest.hpp"
#include "../support/scene_builders.hpp"
#include "sgcn_eth_16.hpp"
#include "sgcn_eth_16_c.h"
#include "sgcn_eth_16_ref.hpp"
#include "sgcn_eth_64.hpp"
#include "trained_sgcn_headers.inc"  // the other trained SGCN-family models (tests/CMakeLists.txt)
#include "trajmicro/models/sgcn/reference.hpp"
#include "trajmicro/sampling.hpp"
#ifdef TRAJMICRO_HAVE_OFFICIAL_MODEL
#include "mcsgcn_official_16.hpp"
#include "mcsgcn_official_64.hpp"
#endif

namespace trajmicro {
namespace {

using host::SgcnReference;

#ifndef TRAJMICRO_RANDOM_SCENES
#define TRAJMICRO_RANDOM_SCENES 1000
#endif

// A generated model's entry points, so one test body serves every model.
#define TRAJMICRO_MODEL_API(api, ns, spec_file)                                                     \
  struct api {                                                                                      \
    static constexpr int kMaxAgents = models::ns::kMaxAgents;                                       \
    using Workspace = models::ns::Workspace;                                                        \
    using Output = Prediction<kMaxAgents, 1>; /* the head; no samples */                            \
    [[maybe_unused]] static constexpr const char* kSpec = spec_file;                                \
    static Status forward(const Scene<kMaxAgents>& s, Output& o, Workspace& w) {                    \
      return models::ns::predict(s, o, w);                                                          \
    }                                                                                               \
    template <int S>                                                                                \
    static Status predict(const Scene<kMaxAgents>& s, Prediction<kMaxAgents, S>& p, Workspace& w) { \
      return models::ns::predict(s, p, w);                                                          \
    }                                                                                               \
  }

TRAJMICRO_MODEL_API(SgcnEth16, sgcn_eth_16, "weights/sgcn_eth.json");
TRAJMICRO_MODEL_API(SgcnEth64, sgcn_eth_64, "weights/sgcn_eth.json");
TRAJMICRO_MODEL_API(SgcnEth16Ref, sgcn_eth_16_ref, "weights/sgcn_eth.json");
#ifdef TRAJMICRO_HAVE_OFFICIAL_MODEL
TRAJMICRO_MODEL_API(McsgcnOfficial16, mcsgcn_official_16, "codegen/specs/mcsgcn_sdd_official.json");
TRAJMICRO_MODEL_API(McsgcnOfficial64, mcsgcn_official_64, "codegen/specs/mcsgcn_sdd_official.json");
#endif

const SgcnReference& reference_for(const char* spec_file) {
  static std::map<std::string, std::unique_ptr<SgcnReference>> cache;
  auto& slot = cache[spec_file];
  if (!slot) {
    const auto spec = host::SgcnSpec::load(test::source_dir() / spec_file);
    slot = std::make_unique<SgcnReference>(host::load_sgcn_weights(spec, host::SafetensorsFile::load(spec.weights)));
  }
  return *slot;
}

std::uint32_t bits(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// A random valid scene: n agents on noisy walks around the origin, random classes.
template <int MaxAgents>
Scene<MaxAgents> random_scene(std::mt19937& rng, int n) {
  std::uniform_real_distribution<float> start(-15.0f, 15.0f), speed(-0.8f, 0.8f), jitter(-0.05f, 0.05f);
  std::uniform_int_distribution<int> cls(0, kNumAgentClasses - 1);
  Scene<MaxAgents> s{};
  s.num_agents = n;
  for (int i = 0; i < n; ++i) {
    float x = start(rng), y = start(rng);
    const float vx = speed(rng), vy = speed(rng);
    // Every fifth agent stands still: zero displacements are a real edge case.
    const bool still = i % 5 == 4;
    for (int t = 0; t < kObsLen; ++t) {
      s.positions[i][t] = Point{x, y};
      if (!still) {
        x += vx + jitter(rng);
        y += vy + jitter(rng);
      }
    }
    s.observed_mask[i] = Scene<MaxAgents>::kAllObserved;
    s.agent_ids[i] = 1000 + i;
    s.class_ids[i] = static_cast<std::int8_t>(cls(rng));
  }
  return s;
}

// Runs the generated model on a dirty workspace and the float reference on the same scene; returns
// the number of output floats whose bits differ.
template <typename Api>
int bit_differences(const Scene<Api::kMaxAgents>& scene, typename Api::Workspace& ws, typename Api::Output& out) {
  std::memset(ws.arena, 0xA5, sizeof ws.arena);  // the contents on entry must not matter
  EXPECT_EQ(Api::forward(scene, out, ws), Status::kOk);
  const SgcnReference& ref = reference_for(Api::kSpec);
  const int n = scene.num_agents;
  const auto want = ref.forward(host::sgcn_input(scene, ref.weights().class_features), n);
  int differ = 0;
  for (int p = 0; p < kPredLen; ++p) {
    for (int i = 0; i < n; ++i) {
      const StepGaussian& g = out.head[p][i];
      const float got[5] = {g.mean_dx, g.mean_dy, g.log_sx, g.log_sy, g.rho_raw};
      for (int c = 0; c < 5; ++c) differ += bits(got[c]) != bits(want[static_cast<std::size_t>((p * n + i) * 5 + c)]);
    }
  }
  return differ;
}

template <typename Api>
void check_random_scenes(int count) {
  auto ws = std::make_unique<typename Api::Workspace>();
  auto out = std::make_unique<typename Api::Output>();
  std::mt19937 rng(20261214u + Api::kMaxAgents);
  std::uniform_int_distribution<int> size(1, Api::kMaxAgents);
  int differing_scenes = 0;
  for (int k = 0; k < count; ++k) {
    const int n = size(rng);
    differing_scenes += bit_differences<Api>(random_scene<Api::kMaxAgents>(rng, n), *ws, *out) != 0;
  }
  EXPECT_EQ(differing_scenes, 0) << "of " << count << " random scenes";
}

template <typename Api>
void check_goldens_and_random_scenes(const char* set_name) {
  auto ws = std::make_unique<typename Api::Workspace>();
  auto out = std::make_unique<typename Api::Output>();
  // Golden scenes (real windows and synthetic edge cases), rebuilt as Scenes from their positions.
  const test::GoldenIndex index = test::load_golden_index();
  int golden_scenes = 0;
  for (const auto& set : index.sets) {
    if (set.name != set_name) continue;
    for (const auto& g : set.scenes) {
      if (g.num_agents > Api::kMaxAgents) continue;
      const auto file = host::SafetensorsFile::load(g.file);
      const auto positions = file.f32("positions");  // (n, 20, 2)
      const auto classes = file.contains("class_ids") ? file.i32("class_ids") : std::vector<std::int32_t>();
      Scene<Api::kMaxAgents> s{};
      s.num_agents = g.num_agents;
      for (int i = 0; i < g.num_agents; ++i) {
        for (int t = 0; t < kObsLen; ++t) {
          s.positions[i][t] = Point{positions[static_cast<std::size_t>((i * 20 + t) * 2)],
                                    positions[static_cast<std::size_t>((i * 20 + t) * 2 + 1)]};
        }
        s.observed_mask[i] = Scene<Api::kMaxAgents>::kAllObserved;
        s.agent_ids[i] = i;
        s.class_ids[i] = classes.empty() ? kNoClass : static_cast<std::int8_t>(classes[static_cast<std::size_t>(i)]);
      }
      EXPECT_EQ(bit_differences<Api>(s, *ws, *out), 0) << set_name << " " << g.name;
      ++golden_scenes;
    }
  }
  EXPECT_GE(golden_scenes, 4) << "too few golden scenes fit MaxAgents " << Api::kMaxAgents;
  check_random_scenes<Api>(TRAJMICRO_RANDOM_SCENES);
}

// The generated models of every other trained SGCN-family weights file (tests/CMakeLists.txt
// writes the list; empty where they are not built): one model API and one test each.
#define TRAJMICRO_TRAINED_MODEL(id, ns, spec_file)  \
  TRAJMICRO_MODEL_API(Trained_##id, ns, spec_file); \
  TEST(GeneratedTrainedModel, id##_16_BitExactWithFloatReference) { check_random_scenes<Trained_##id>(200); }
#include "trained_sgcn_models.inc"
#undef TRAJMICRO_TRAINED_MODEL

TEST(GeneratedModel, SgcnEth16BitExactWithFloatReference) {
  check_goldens_and_random_scenes<SgcnEth16>("sgcn_eth-ours");
}
TEST(GeneratedModel, SgcnEth64BitExactWithFloatReference) {
  check_goldens_and_random_scenes<SgcnEth64>("sgcn_eth-ours");
}
#ifdef TRAJMICRO_HAVE_OFFICIAL_MODEL
TEST(GeneratedModel, McsgcnOfficial16BitExactWithFloatReference) {
  check_goldens_and_random_scenes<McsgcnOfficial16>("mcsgcn-sdd-official");
}
TEST(GeneratedModel, McsgcnOfficial64BitExactWithFloatReference) {
  check_goldens_and_random_scenes<McsgcnOfficial64>("mcsgcn-sdd-official");
}
#endif

// Bad input: the documented Status, and the output left exactly as it was.
template <typename Api>
void check_bad_input() {
  auto ws = std::make_unique<typename Api::Workspace>();
  auto out = std::make_unique<typename Api::Output>();
  std::mt19937 rng(7);
  std::memset(static_cast<void*>(out.get()), 0x5A, sizeof *out);
  const auto before = std::make_unique<typename Api::Output>(*out);
  auto expect = [&](Scene<Api::kMaxAgents> s, Status want) {
    EXPECT_EQ(Api::forward(s, *out, *ws), want);
    EXPECT_EQ(std::memcmp(out.get(), before.get(), sizeof *out), 0) << "output touched on error";
  };
  auto s = random_scene<Api::kMaxAgents>(rng, 3);
  s.num_agents = 0;
  expect(s, Status::kNoAgents);
  s.num_agents = Api::kMaxAgents + 1;
  expect(s, Status::kTooManyAgents);
  s.num_agents = -1;
  expect(s, Status::kInvalidArgument);
  s = random_scene<Api::kMaxAgents>(rng, 3);
  s.positions[1][4].x = __builtin_nanf("");
  expect(s, Status::kNonFiniteInput);
  s = random_scene<Api::kMaxAgents>(rng, 3);
  s.positions[2][7].y = __builtin_inff();
  expect(s, Status::kNonFiniteInput);
  s = random_scene<Api::kMaxAgents>(rng, 3);
  s.positions[0][0].x = 2.0e6f;
  expect(s, Status::kCoordinateOutOfRange);
  s = random_scene<Api::kMaxAgents>(rng, 3);
  s.observed_mask[1] = 0x7f;
  expect(s, Status::kTrackGap);
  s = random_scene<Api::kMaxAgents>(rng, 3);
  s.agent_ids[2] = s.agent_ids[0];
  expect(s, Status::kDuplicateAgentId);
  s = random_scene<Api::kMaxAgents>(rng, 3);
  s.class_ids[1] = 6;
  expect(s, Status::kInvalidClassId);
  // A single agent and coincident agents are valid scenes with finite output.
  s = random_scene<Api::kMaxAgents>(rng, 2);
  for (int t = 0; t < kObsLen; ++t) s.positions[1][t] = s.positions[0][t];
  EXPECT_EQ(Api::forward(s, *out, *ws), Status::kOk);
  s = random_scene<Api::kMaxAgents>(rng, 1);
  EXPECT_EQ(Api::forward(s, *out, *ws), Status::kOk);
  for (int p = 0; p < kPredLen; ++p) EXPECT_TRUE(std::isfinite(out->head[p][0].log_sx));
}

TEST(GeneratedModel, BadInputLeavesOutputUntouched) {
  check_bad_input<SgcnEth16>();
#ifdef TRAJMICRO_HAVE_OFFICIAL_MODEL
  check_bad_input<McsgcnOfficial16>();
#endif
}

// FNV-1a over the output bits on 64 pseudo-random scenes (n = 1..16, four times). The committed
// value is what release (g++ -O3), debug (-O0), ASan+UBSan and clang++ -O3 builds all print, for
// the fast kernels and the reference kernels alike. If an arithmetic change is deliberate, update
// it with docs/results.md.
constexpr std::uint32_t kSgcnEth16OutputDigest = 0xb1984fafu;

template <typename Api>
std::uint32_t output_digest() {
  auto ws = std::make_unique<typename Api::Workspace>();
  auto out = std::make_unique<typename Api::Output>();
  std::uint32_t state = 0x9e3779b9u;
  test::OutputDigest digest;
  for (int k = 0; k < 64; ++k) {
    const int n = 1 + k % Api::kMaxAgents;
    const auto scene = test::make_pseudo_random_scene<Api::kMaxAgents>(n, &state);
    EXPECT_EQ(Api::forward(scene, *out, *ws), Status::kOk);
    digest.add(out->head, n);
  }
  return digest.value();
}

TEST(GeneratedModel, OutputDigestIsTheCommittedOne) {
  const std::uint32_t fast = output_digest<SgcnEth16>(), reference = output_digest<SgcnEth16Ref>();
  std::printf("[digest] sgcn_eth_16 outputs 0x%08x (fast kernels), 0x%08x (reference kernels)\n", fast, reference);
  EXPECT_EQ(fast, kSgcnEth16OutputDigest);
  EXPECT_EQ(reference, kSgcnEth16OutputDigest);
}

// The installed-package consumer (tests/consumer) runs weights/sgcn_eth at MaxAgents 8 on this
// 3-agent scene and must print the same digest: capacity never changes bits.
constexpr std::uint32_t kConsumerSceneDigest = 0x88f089ebu;

TEST(GeneratedModel, ConsumerSceneDigest) {
  auto ws = std::make_unique<SgcnEth16::Workspace>();
  auto out = std::make_unique<SgcnEth16::Output>();
  ASSERT_EQ(SgcnEth16::forward(test::make_linear_scene<16>(3), *out, *ws), Status::kOk);
  test::OutputDigest digest;
  digest.add(out->head, 3);
  std::printf("[digest] sgcn_eth_16, 3-agent linear scene: 0x%08x\n", digest.value());
  EXPECT_EQ(digest.value(), kConsumerSceneDigest);
}

// Forward + sampling of a generated model under the allocation trap.
TEST(GeneratedModel, ForwardAndSamplingDoNotAllocate) {
  constexpr int kSamples = 20;
  auto ws = std::make_unique<SgcnEth64::Workspace>();
  auto prediction = std::make_unique<Prediction<64, kSamples>>();
  std::mt19937 rng(11);
  const auto scene = std::make_unique<Scene<64>>(random_scene<64>(rng, 40));
  test::NoAllocationScope guard;
  const Status forward_status = SgcnEth64::predict(*scene, *prediction, *ws);
  const Status sample_status = sample_futures(*scene, *prediction, kSamples, SampleKey{1, 2});
  const std::size_t allocations = guard.allocations();
  EXPECT_EQ(forward_status, Status::kOk);
  EXPECT_EQ(sample_status, Status::kOk);
  EXPECT_EQ(allocations, 0u);
}

// The C interface (sgcn_eth_16_c.h) gives the C++ interface's bits, head and samples alike, and
// reports null pointers and bad input as a status without touching the prediction.
TEST(GeneratedModelCApi, SameBitsAsCxx) {
  constexpr int kSamples = 20;
  auto c_scene = std::make_unique<sgcn_eth_16_scene>();
  auto c_prediction = std::make_unique<sgcn_eth_16_prediction>();
  auto c_workspace = std::make_unique<sgcn_eth_16_workspace>();
  auto cxx_prediction = std::make_unique<Prediction<16, kSamples>>();
  auto cxx_workspace = std::make_unique<SgcnEth16::Workspace>();
  std::uint32_t state = 77u;
  for (int n = 1; n <= 16; ++n) {
    const Scene<16> scene = test::make_pseudo_random_scene<16>(n, &state);
    test::copy_to_c_scene(scene, *c_scene);
    ASSERT_EQ(sgcn_eth_16_predict(c_scene.get(), c_prediction.get(), c_workspace.get()), TRAJMICRO_OK);
    ASSERT_EQ(sgcn_eth_16_sample(c_scene.get(), c_prediction.get(), kSamples, 5u, static_cast<std::uint32_t>(n),
                                 c_workspace.get()),
              TRAJMICRO_OK);
    ASSERT_EQ(SgcnEth16::predict(scene, *cxx_prediction, *cxx_workspace), Status::kOk);
    ASSERT_EQ(sample_futures(scene, *cxx_prediction, kSamples, SampleKey{5u, static_cast<std::uint32_t>(n)}),
              Status::kOk);
    EXPECT_EQ(c_prediction->num_agents, n);
    EXPECT_EQ(c_prediction->num_samples, kSamples);
    EXPECT_EQ(std::memcmp(c_prediction->head, cxx_prediction->head, sizeof c_prediction->head), 0) << "n = " << n;
    EXPECT_EQ(std::memcmp(c_prediction->samples, cxx_prediction->samples, sizeof c_prediction->samples), 0)
        << "n = " << n;
  }
}

TEST(GeneratedModelCApi, BadInputIsAStatusAndLeavesThePredictionUntouched) {
  auto c_scene = std::make_unique<sgcn_eth_16_scene>();
  auto c_prediction = std::make_unique<sgcn_eth_16_prediction>();
  auto c_workspace = std::make_unique<sgcn_eth_16_workspace>();
  const Scene<16> scene = test::make_linear_scene<16>(3);
  test::copy_to_c_scene(scene, *c_scene);
  std::memset(c_prediction.get(), 0xab, sizeof *c_prediction);
  const auto before = std::make_unique<sgcn_eth_16_prediction>(*c_prediction);
  auto untouched = [&] { return std::memcmp(c_prediction.get(), before.get(), sizeof *c_prediction) == 0; };

  EXPECT_EQ(sgcn_eth_16_predict(nullptr, c_prediction.get(), c_workspace.get()), TRAJMICRO_INVALID_ARGUMENT);
  EXPECT_EQ(sgcn_eth_16_predict(c_scene.get(), nullptr, c_workspace.get()), TRAJMICRO_INVALID_ARGUMENT);
  EXPECT_EQ(sgcn_eth_16_predict(c_scene.get(), c_prediction.get(), nullptr), TRAJMICRO_INVALID_ARGUMENT);
  EXPECT_EQ(sgcn_eth_16_sample(nullptr, c_prediction.get(), 20, 1u, 0u, c_workspace.get()), TRAJMICRO_INVALID_ARGUMENT);
  EXPECT_EQ(sgcn_eth_16_sample(c_scene.get(), nullptr, 20, 1u, 0u, c_workspace.get()), TRAJMICRO_INVALID_ARGUMENT);
  EXPECT_EQ(sgcn_eth_16_sample(c_scene.get(), c_prediction.get(), 20, 1u, 0u, nullptr), TRAJMICRO_INVALID_ARGUMENT);
  c_scene->num_agents = 17;
  EXPECT_EQ(sgcn_eth_16_predict(c_scene.get(), c_prediction.get(), c_workspace.get()), TRAJMICRO_TOO_MANY_AGENTS);
  c_scene->num_agents = 0;
  EXPECT_EQ(sgcn_eth_16_predict(c_scene.get(), c_prediction.get(), c_workspace.get()), TRAJMICRO_NO_AGENTS);
  c_scene->num_agents = 3;
  c_scene->positions[1][2].y = std::nanf("");
  EXPECT_EQ(sgcn_eth_16_predict(c_scene.get(), c_prediction.get(), c_workspace.get()), TRAJMICRO_NON_FINITE_INPUT);
  // Sampling: the invalid scene first, then a head never predicted for it (num_agents 0xabababab).
  EXPECT_EQ(sgcn_eth_16_sample(c_scene.get(), c_prediction.get(), 20, 1u, 0u, c_workspace.get()),
            TRAJMICRO_NON_FINITE_INPUT);
  c_scene->positions[1][2].y = 0.0f;
  EXPECT_EQ(sgcn_eth_16_sample(c_scene.get(), c_prediction.get(), 20, 1u, 0u, c_workspace.get()),
            TRAJMICRO_INVALID_ARGUMENT);
  EXPECT_TRUE(untouched());
  // A valid prediction, then sample counts outside [1, 20].
  ASSERT_EQ(sgcn_eth_16_predict(c_scene.get(), c_prediction.get(), c_workspace.get()), TRAJMICRO_OK);
  EXPECT_EQ(sgcn_eth_16_sample(c_scene.get(), c_prediction.get(), 0, 1u, 0u, c_workspace.get()),
            TRAJMICRO_INVALID_ARGUMENT);
  EXPECT_EQ(
      sgcn_eth_16_sample(c_scene.get(), c_prediction.get(), SGCN_ETH_16_MAX_SAMPLES + 1, 1u, 0u, c_workspace.get()),
      TRAJMICRO_INVALID_ARGUMENT);
  EXPECT_EQ(c_prediction->num_samples, 0);
  EXPECT_STREQ(trajmicro_status_name(TRAJMICRO_TRACK_GAP), "track_gap");
  // (C code may pass any int; C++ may only name values within the enum's bit range.)
  EXPECT_STREQ(trajmicro_status_name(TRAJMICRO_MISALIGNED_BUFFER), "misaligned_buffer");
  EXPECT_STREQ(trajmicro_status_name(TRAJMICRO_STALE_UPDATE), "stale_update");
  EXPECT_STREQ(trajmicro_status_name(static_cast<trajmicro_status>(12)), "unknown");
  EXPECT_STREQ(trajmicro_status_name(static_cast<trajmicro_status>(15)), "unknown");
}

// Issue 15: a workspace a few bytes off its 16-byte alignment used to run (UBSan flagged the
// vector loads). Each struct moved off its alignment, the others valid, is now refused before
// anything is read through it, and the prediction stays as it was. The structs sit in one raw
// buffer, as firmware that carves memory by hand would have them.
TEST(GeneratedModelCApi, MisalignedBuffersAreRefusedBeforeAnythingIsRead) {
  struct Memory {
    alignas(16) unsigned char scene[sizeof(sgcn_eth_16_scene) + 16];
    alignas(16) unsigned char prediction[sizeof(sgcn_eth_16_prediction) + 16];
    alignas(16) unsigned char workspace[sizeof(sgcn_eth_16_workspace) + 16];
  };
  static_assert(alignof(sgcn_eth_16_workspace) == 16 && alignof(sgcn_eth_16_scene) == 4 &&
                alignof(sgcn_eth_16_prediction) == 4);
  auto memory = std::make_unique<Memory>();
  const Scene<16> scene = test::make_linear_scene<16>(3);
  sgcn_eth_16_scene valid{};
  test::copy_to_c_scene(scene, valid);
  // Pointers at `offset` bytes into each buffer; the scene's bytes are copied there, so only the
  // address is wrong.
  auto scene_at = [&](std::size_t offset) {
    std::memcpy(memory->scene + offset, &valid, sizeof valid);
    return reinterpret_cast<const sgcn_eth_16_scene*>(memory->scene + offset);
  };
  auto prediction_at = [&](std::size_t offset) {
    return reinterpret_cast<sgcn_eth_16_prediction*>(memory->prediction + offset);
  };
  auto workspace_at = [&](std::size_t offset) {
    return reinterpret_cast<sgcn_eth_16_workspace*>(memory->workspace + offset);
  };
  std::memset(memory->prediction, 0xab, sizeof memory->prediction);
  const auto before = std::make_unique<Memory>(*memory);
  auto prediction_untouched = [&] {
    return std::memcmp(memory->prediction, before->prediction, sizeof memory->prediction) == 0;
  };
  for (const std::size_t off : {4u, 8u, 12u, 1u}) {
    EXPECT_EQ(sgcn_eth_16_predict(scene_at(0), prediction_at(0), workspace_at(off)), TRAJMICRO_MISALIGNED_BUFFER)
        << "workspace +" << off;
  }
  for (const std::size_t off : {1u, 2u, 3u}) {
    EXPECT_EQ(sgcn_eth_16_predict(scene_at(off), prediction_at(0), workspace_at(0)), TRAJMICRO_MISALIGNED_BUFFER)
        << "scene +" << off;
    EXPECT_EQ(sgcn_eth_16_predict(scene_at(0), prediction_at(off), workspace_at(0)), TRAJMICRO_MISALIGNED_BUFFER)
        << "prediction +" << off;
    EXPECT_EQ(sgcn_eth_16_sample(scene_at(off), prediction_at(0), 20, 1u, 0u, workspace_at(0)),
              TRAJMICRO_MISALIGNED_BUFFER);
    EXPECT_EQ(sgcn_eth_16_sample(scene_at(0), prediction_at(off), 20, 1u, 0u, workspace_at(0)),
              TRAJMICRO_MISALIGNED_BUFFER);
    EXPECT_EQ(sgcn_eth_16_sample(scene_at(0), prediction_at(0), 20, 1u, 0u, workspace_at(off)),
              TRAJMICRO_MISALIGNED_BUFFER);
  }
  EXPECT_TRUE(prediction_untouched());
  // The same buffers at their alignment work.
  ASSERT_EQ(sgcn_eth_16_predict(scene_at(0), prediction_at(0), workspace_at(0)), TRAJMICRO_OK);
  EXPECT_EQ(sgcn_eth_16_sample(scene_at(0), prediction_at(0), 20, 1u, 0u, workspace_at(0)), TRAJMICRO_OK);
}

// Issue 15, item 11: at +-1e6 coordinates the forward returned OK with log sigmas near 8.7e5 and
// sample() then NON_FINITE_INPUT for finite input. Steps longer than the model's trained range
// (kMaxStepDisplacement, from its spec) are now refused by predict and sample alike, C and C++.
TEST(GeneratedModel, StepsBeyondTheTrainedRangeAreRefusedByPredictAndSample) {
  namespace m = models::sgcn_eth_16;
  static_assert(m::kMaxStepDisplacement > 1.0f && m::kMaxStepDisplacement < 10.0f, "ETH: metres per 0.4 s");
  auto ws = std::make_unique<m::Workspace>();
  auto prediction = std::make_unique<Prediction<16, 20>>();
  Scene<16> s = test::make_linear_scene<16>(3);
  for (int t = 0; t < kObsLen; ++t) s.positions[1][t].x = (t % 2 == 0 ? 1.0e6f : -1.0e6f);
  ASSERT_EQ(validate_scene(s), Status::kOk);  // every point finite and in range
  std::memset(static_cast<void*>(prediction.get()), 0xab, sizeof *prediction);
  const auto before = std::make_unique<Prediction<16, 20>>(*prediction);
  EXPECT_EQ(m::predict(s, *prediction, *ws), Status::kOutsideModelRange);
  EXPECT_EQ(m::sample(s, *prediction, 20, SampleKey{1, 0}, *ws), Status::kOutsideModelRange);
  EXPECT_EQ(std::memcmp(prediction.get(), before.get(), sizeof *prediction), 0);
  ValidationDetail d;
  EXPECT_EQ(validate_step_range(s, m::kMaxStepDisplacement, &d), Status::kOutsideModelRange);
  EXPECT_EQ(d.agent, 1);
  EXPECT_EQ(d.step, 1);
  // The bound itself is accepted, the next float above it is not (a y step this time).
  s = test::make_linear_scene<16>(3);
  for (int t = 0; t < kObsLen; ++t) s.positions[2][t] = Point{0.0f, t == 0 ? 0.0f : m::kMaxStepDisplacement};
  ASSERT_EQ(m::predict(s, *prediction, *ws), Status::kOk);
  EXPECT_EQ(m::sample(s, *prediction, 20, SampleKey{1, 0}, *ws), Status::kOk);
  s.positions[2][1].y = std::nextafter(m::kMaxStepDisplacement, 1e9f);
  EXPECT_EQ(m::predict(s, *prediction, *ws), Status::kOutsideModelRange);
  // The C entry points agree.
  auto c_scene = std::make_unique<sgcn_eth_16_scene>();
  auto c_prediction = std::make_unique<sgcn_eth_16_prediction>();
  auto c_workspace = std::make_unique<sgcn_eth_16_workspace>();
  test::copy_to_c_scene(s, *c_scene);
  EXPECT_EQ(sgcn_eth_16_predict(c_scene.get(), c_prediction.get(), c_workspace.get()), TRAJMICRO_OUTSIDE_MODEL_RANGE);
  EXPECT_EQ(sgcn_eth_16_sample(c_scene.get(), c_prediction.get(), 20, 1u, 0u, c_workspace.get()),
            TRAJMICRO_OUTSIDE_MODEL_RANGE);
  EXPECT_EQ(SGCN_ETH_16_MAX_STEP_DISPLACEMENT, m::kMaxStepDisplacement);
}

// An SGCN-family model samples its head i.i.d. per step only: the released sampler is refused, the
// prediction left as it was.
TEST(GeneratedModel, TheReleasedSamplerIsRefusedByIidModels) {
  namespace m = models::sgcn_eth_16;
  auto ws = std::make_unique<m::Workspace>();
  auto prediction = std::make_unique<Prediction<16, 20>>();
  const Scene<16> s = test::make_linear_scene<16>(3);
  ASSERT_EQ(m::predict(s, *prediction, *ws), Status::kOk);
  const auto before = std::make_unique<Prediction<16, 20>>(*prediction);
  EXPECT_EQ(m::sample(s, *prediction, 20, SampleKey{1, 0}, *ws, Sampler::kReleased), Status::kInvalidArgument);
  EXPECT_EQ(std::memcmp(prediction.get(), before.get(), sizeof *prediction), 0);
  EXPECT_EQ(m::sample(s, *prediction, 20, SampleKey{1, 0}, *ws, Sampler::kIid), Status::kOk);
}

#if defined(__SANITIZE_ADDRESS__)
#define TRAJMICRO_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(undefined_behavior_sanitizer)
#define TRAJMICRO_SANITIZED 1
#endif
#endif

// The C++ entry point refuses a misaligned workspace too. Binding the reference is itself the
// caller's undefined behaviour, which UBSan rightly reports: checked in the other builds only.
TEST(GeneratedModel, MisalignedWorkspaceIsRefused) {
#if defined(TRAJMICRO_SANITIZED)
  GTEST_SKIP() << "UBSan reports the misaligned reference at the call (the C test covers these builds)";
#else
  struct alignas(16) Memory {
    unsigned char bytes[sizeof(SgcnEth16::Workspace) + 16];
  };
  auto memory = std::make_unique<Memory>();
  auto prediction = std::make_unique<Prediction<16, 20>>();
  std::memset(static_cast<void*>(prediction.get()), 0xab, sizeof *prediction);
  const auto before = std::make_unique<Prediction<16, 20>>(*prediction);
  auto& misaligned = *reinterpret_cast<models::sgcn_eth_16::Workspace*>(memory->bytes + 4);
  EXPECT_EQ(models::sgcn_eth_16::predict(test::make_linear_scene<16>(3), *prediction, misaligned),
            Status::kMisalignedBuffer);
  EXPECT_EQ(std::memcmp(prediction.get(), before.get(), sizeof *prediction), 0);
  auto& aligned = *reinterpret_cast<models::sgcn_eth_16::Workspace*>(memory->bytes);
  EXPECT_EQ(models::sgcn_eth_16::predict(test::make_linear_scene<16>(3), *prediction, aligned), Status::kOk);
#endif
}

}  // namespace
}  // namespace trajmicro

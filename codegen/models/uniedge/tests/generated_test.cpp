// UniEdge through trajmicro-codegen: the authors' ETH checkpoint generated at MaxAgents 16, 32 and
// 64 (fast kernels) gives the float reference's bits on pseudo-random scenes, on the edge cases of
// issue 16 (an agent with no edges, every node within 2 m of every other, coincident agents, a full
// scene) and on the golden ETH windows; the same scene gives the same bits at every capacity; no
// heap; bad conditions are refused with the prediction untouched; the C entry point is the C++ one.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>

#include "support/alloc_guard.hpp"
#include "support/golden.hpp"
#include "support/scene_builders.hpp"
#include "trajmicro/models/uniedge/reference.hpp"

#if defined(TRAJMICRO_HAVE_MODEL_uniedge_official_16) && defined(TRAJMICRO_HAVE_MODEL_uniedge_official_32) && \
    defined(TRAJMICRO_HAVE_MODEL_uniedge_official_64)
#include "uniedge_official_16.hpp"
#include "uniedge_official_16_c.h"
#include "uniedge_official_32.hpp"
#include "uniedge_official_64.hpp"
#define TRAJMICRO_UNIEDGE_MODELS 1
#endif

namespace trajmicro {
namespace {

#ifdef TRAJMICRO_UNIEDGE_MODELS

std::uint32_t bits(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

const host::UniEdgeReference& reference() {
  static const host::UniEdgeReference model = [] {
    const host::UniEdgeSpec spec =
        host::UniEdgeSpec::load(test::source_dir() / "codegen/specs/uniedge_eth_official.json");
    return host::UniEdgeReference(host::load_uniedge_weights(spec, host::SafetensorsFile::load(spec.weights)));
  }();
  return model;
}

// One scene and its conditions at the capacity of the largest model; smaller models take a copy.
struct Case {
  Scene<64> scene{};
  ForwardConditions<64> conditions{};
  std::string what;
};

template <int M>
void narrow(const Case& c, Scene<M>& scene, ForwardConditions<M>& conditions) {
  scene = Scene<M>{};
  scene.num_agents = c.scene.num_agents;
  for (int i = 0; i < c.scene.num_agents && i < M; ++i) {
    for (int t = 0; t < kObsLen; ++t) scene.positions[i][t] = c.scene.positions[i][t];
    scene.observed_mask[i] = c.scene.observed_mask[i];
    scene.agent_ids[i] = c.scene.agent_ids[i];
    scene.class_ids[i] = c.scene.class_ids[i];
    conditions.goals[i] = c.conditions.goals[i];
  }
  conditions.key = c.conditions.key;
  conditions.forward = c.conditions.forward;
}

std::vector<float> reference_head(const Case& c) {
  const int n = c.scene.num_agents;
  host::UniEdgeInput in;
  in.agents = n;
  in.placeholder.resize(static_cast<std::size_t>(n) * kUniEdgeWidth);
  for (int i = 0; i < n; ++i) {
    for (int t = 0; t < kObsLen; ++t) {
      in.xy.push_back(c.scene.positions[i][t].x);
      in.xy.push_back(c.scene.positions[i][t].y);
    }
    in.goals.push_back(c.conditions.goals[i].x);
    in.goals.push_back(c.conditions.goals[i].y);
    uniedge_placeholder(c.conditions.key.seed, c.conditions.key.window, static_cast<std::uint32_t>(i),
                        c.conditions.forward, in.placeholder.data() + static_cast<std::size_t>(i) * kUniEdgeWidth);
  }
  return reference().forward(in);
}

// The generated model of capacity M on the case: bits equal to `expected` (12, n, 5), no heap.
template <typename Model>
void expect_generated_equals(const Case& c, const std::vector<float>& expected) {
  constexpr int M = Model::kMaxAgents;
  if (c.scene.num_agents > M) return;
  Scene<M> scene;
  ForwardConditions<M> conditions;
  narrow(c, scene, conditions);
  auto workspace = std::make_unique<typename Model::Workspace>();
  auto prediction = std::make_unique<Prediction<M, 1>>();
  std::memset(workspace->arena, 0xA5, sizeof workspace->arena);
  Status status;
  std::size_t allocations;
  {
    test::NoAllocationScope guard;
    status = Model::predict_given(scene, conditions, *prediction, *workspace);
    allocations = guard.allocations();
  }
  ASSERT_EQ(status, Status::kOk) << c.what;
  EXPECT_EQ(allocations, 0u) << c.what;
  const int n = c.scene.num_agents;
  ASSERT_EQ(prediction->num_agents, n);
  for (int p = 0; p < kPredLen; ++p) {
    for (int i = 0; i < n; ++i) {
      const StepGaussian& g = prediction->head[p][i];
      const float got[] = {g.mean_dx, g.mean_dy, g.log_sx, g.log_sy, g.rho_raw};
      for (int k = 0; k < kStepGaussianFloats; ++k) {
        ASSERT_EQ(bits(got[k]), bits(expected[static_cast<std::size_t>((p * n + i) * kStepGaussianFloats + k)]))
            << c.what << ", MaxAgents " << M << ", step " << p << " agent " << i << " number " << k;
      }
    }
  }
}

// The three capacities as types with the generated entry points.
#define TRAJMICRO_UNIEDGE_MODEL(type, ns)                                                    \
  struct type {                                                                              \
    static constexpr int kMaxAgents = models::ns::kMaxAgents;                                \
    using Workspace = models::ns::Workspace;                                                 \
    static Status predict_given(const models::ns::Input& s, const models::ns::Conditions& c, \
                                Prediction<kMaxAgents, 1>& p, Workspace& w) {                \
      return models::ns::predict_given(s, c, p, w);                                          \
    }                                                                                        \
  }
TRAJMICRO_UNIEDGE_MODEL(UniEdge16, uniedge_official_16);
TRAJMICRO_UNIEDGE_MODEL(UniEdge32, uniedge_official_32);
TRAJMICRO_UNIEDGE_MODEL(UniEdge64, uniedge_official_64);

void check_case(const Case& c) {
  const std::vector<float> expected = reference_head(c);
  expect_generated_equals<UniEdge16>(c, expected);
  expect_generated_equals<UniEdge32>(c, expected);
  expect_generated_equals<UniEdge64>(c, expected);
}

// n agents of make_pseudo_random_scene (a 30 m box) with every coordinate times `scale` (<= 1, so
// steps stay in the model's input range), goals within +-3 m, a pseudo-random key and forward.
Case random_case(int n, float scale, std::uint32_t* state, const std::string& what) {
  Case c;
  c.scene = test::make_pseudo_random_scene<64>(n, state);
  for (int i = 0; i < n; ++i) {
    for (int t = 0; t < kObsLen; ++t) {
      c.scene.positions[i][t].x *= scale;
      c.scene.positions[i][t].y *= scale;
    }
    c.conditions.goals[i] = Point{test::xorshift_value(state, 768u), test::xorshift_value(state, 768u)};
  }
  c.conditions.key = SampleKey{test::xorshift32(state), test::xorshift32(state)};
  c.conditions.forward = test::xorshift32(state) % 20u;
  c.what = what + " (n " + std::to_string(n) + ")";
  return c;
}

TEST(GeneratedUniEdge, BitExactWithTheFloatReferenceOnPseudoRandomScenes) {
  std::uint32_t state = 2026;
  for (int n = 1; n <= 16; ++n) check_case(random_case(n, 1.0f, &state, "sparse scene"));
  for (int n : {2, 5, 9, 17, 32, 40, 64}) check_case(random_case(n, 0.1f, &state, "3 m box"));
}

TEST(GeneratedUniEdge, BitExactOnTheEdgeCases) {
  std::uint32_t state = 7;
  // Every node within 2 m of every other: the edge list at its capacity, 3n (3n - 1).
  for (int n : {3, 16, 64}) check_case(random_case(n, 0.04f, &state, "all within 2 m"));
  // One agent 20 m from the rest: its nodes have no edges (GATv2 gives the bias, the scatter zero).
  Case isolated = random_case(8, 0.1f, &state, "an isolated agent");
  for (int t = 0; t < kObsLen; ++t) isolated.scene.positions[3][t].x += 20.0f;
  check_case(isolated);
  // Two agents on the same points, and two standing still on the same spot.
  Case coincident = random_case(6, 0.1f, &state, "coincident agents");
  for (int t = 0; t < kObsLen; ++t) {
    coincident.scene.positions[1][t] = coincident.scene.positions[0][t];
    coincident.scene.positions[4][t] = coincident.scene.positions[3][0];
    coincident.scene.positions[5][t] = coincident.scene.positions[3][0];
  }
  check_case(coincident);
  // A goal equal to every observed step (u = 0 at every step: the angle's eps path).
  Case still = random_case(4, 0.0f, &state, "goal zero, agents still");
  for (int i = 0; i < 4; ++i) still.conditions.goals[i] = Point{0.0f, 0.0f};
  check_case(still);
}

// The golden ETH windows and synthetic scenes of the PyTorch reference (tests/golden), with the
// goldens' key (seed 0, window = the scene's index, forward 0). A scene whose steps are longer than
// the checkpoint's input range (the isolated agent's 2.5 m) is refused by the generated code; the
// bits of such a forward are still checked on the pseudo-random edge cases above.
TEST(GeneratedUniEdge, BitExactOnTheGoldenScenes) {
  const test::GoldenIndex index = test::load_golden_index();
  int checked = 0;
  for (const auto& set : index.sets) {
    if (set.family != "uniedge") continue;
    for (std::size_t s = 0; s < set.scenes.size(); ++s) {
      const host::SafetensorsFile golden = host::SafetensorsFile::load(set.scenes[s].file);
      const int n = set.scenes[s].num_agents;
      const auto positions = golden.f32("positions");  // (n, 20, 2)
      const auto goals = golden.f32("goals");
      Case c;
      c.scene.num_agents = n;
      for (int i = 0; i < n; ++i) {
        for (int t = 0; t < kObsLen; ++t) {
          c.scene.positions[i][t] = Point{positions[static_cast<std::size_t>((i * 20 + t) * 2)],
                                          positions[static_cast<std::size_t>((i * 20 + t) * 2 + 1)]};
        }
        c.scene.observed_mask[i] = Scene<64>::kAllObserved;
        c.scene.agent_ids[i] = i;
        c.scene.class_ids[i] = kNoClass;
        c.conditions.goals[i] =
            Point{goals[static_cast<std::size_t>(2 * i)], goals[static_cast<std::size_t>(2 * i + 1)]};
      }
      c.conditions.key = SampleKey{0, static_cast<std::uint32_t>(s)};
      c.what = set.name + "/" + set.scenes[s].name;
      // A synthetic scene may step farther than the checkpoint's training data: refused, as it must be.
      if (validate_step_range(c.scene, models::uniedge_official_64::kMaxStepDisplacement) != Status::kOk) {
        auto workspace = std::make_unique<models::uniedge_official_64::Workspace>();
        auto prediction = std::make_unique<Prediction<64, 1>>();
        EXPECT_EQ(models::uniedge_official_64::predict_given(c.scene, c.conditions, *prediction, *workspace),
                  Status::kOutsideModelRange)
            << c.what;
        continue;
      }
      check_case(c);
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
}

TEST(GeneratedUniEdge, RefusesBadConditionsAndLeavesThePredictionUntouched) {
  namespace m = models::uniedge_official_16;
  std::uint32_t state = 5;
  const Case c = random_case(4, 0.1f, &state, "bad conditions");
  Scene<16> scene;
  ForwardConditions<16> conditions;
  narrow(c, scene, conditions);
  auto workspace = std::make_unique<m::Workspace>();
  auto prediction = std::make_unique<Prediction<16, 1>>();
  prediction->num_agents = -7;
  const auto expect_refused = [&](ForwardConditions<16> bad, Status status) {
    EXPECT_EQ(m::predict_given(scene, bad, *prediction, *workspace), status);
    EXPECT_EQ(prediction->num_agents, -7);
  };
  ForwardConditions<16> bad = conditions;
  bad.goals[2].y = __builtin_nanf("");
  expect_refused(bad, Status::kNonFiniteInput);
  bad = conditions;
  bad.goals[3].x = 2.0f * kMaxAbsCoordinate;
  expect_refused(bad, Status::kCoordinateOutOfRange);
  bad = conditions;
  bad.forward = kMaxForwards;
  expect_refused(bad, Status::kInvalidArgument);
  // A bad goal of a row past num_agents is never read.
  bad = conditions;
  bad.goals[10].x = __builtin_inff();
  EXPECT_EQ(m::predict_given(scene, bad, *prediction, *workspace), Status::kOk);
}

TEST(GeneratedUniEdge, TheCEntryPointIsTheCxxOne) {
  namespace m = models::uniedge_official_16;
  std::uint32_t state = 11;
  const Case c = random_case(12, 0.1f, &state, "C API");
  Scene<16> scene;
  ForwardConditions<16> conditions;
  narrow(c, scene, conditions);
  auto workspace = std::make_unique<m::Workspace>();
  auto cxx = std::make_unique<Prediction<16, 1>>();
  ASSERT_EQ(m::predict_given(scene, conditions, *cxx, *workspace), Status::kOk);
  auto c_scene = std::make_unique<uniedge_official_16_scene>();
  auto c_conditions = std::make_unique<uniedge_official_16_conditions>();
  auto c_prediction = std::make_unique<uniedge_official_16_prediction>();
  auto c_workspace = std::make_unique<uniedge_official_16_workspace>();
  test::copy_to_c_scene(scene, *c_scene);
  std::memcpy(c_conditions->goals, conditions.goals, sizeof c_conditions->goals);
  c_conditions->seed = conditions.key.seed;
  c_conditions->window = conditions.key.window;
  c_conditions->forward = conditions.forward;
  ASSERT_EQ(uniedge_official_16_predict_given(c_scene.get(), c_conditions.get(), c_prediction.get(), c_workspace.get()),
            TRAJMICRO_OK);
  EXPECT_EQ(std::memcmp(c_prediction->head, cxx->head, sizeof cxx->head), 0);
  EXPECT_EQ(uniedge_official_16_predict_given(c_scene.get(), nullptr, c_prediction.get(), c_workspace.get()),
            TRAJMICRO_INVALID_ARGUMENT);
}

#else

TEST(GeneratedUniEdge, NeedsTheAuthorsCheckpoint) {
  GTEST_SKIP() << "../shared/checkpoints/uniedge-eth is absent: the UniEdge models were not generated";
}

#endif

}  // namespace
}  // namespace trajmicro

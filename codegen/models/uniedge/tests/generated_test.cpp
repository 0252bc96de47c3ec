// UniEdge through trajmicro-codegen: the authors' ETH checkpoint generated at MaxAgents 16, 32 and
// 64 (fast kernels) gives the float reference's bits on pseudo-random scenes, on the edge cases of
// issue 16 (an agent with no edges, every node within 2 m of every other, coincident agents, a full
// scene) and on the golden ETH windows; the same scene gives the same bits at every capacity; no
// heap; bad conditions are refused with the prediction untouched; the C entry point is the C++ one.
// The deployable entry points: the generated goal database is the host's derivation, predict is
// the forward with the largest cluster's goals, sample one forward and one draw per hypothesis.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <string>

#include "support/alloc_guard.hpp"
#include "support/golden.hpp"
#include "support/scene_builders.hpp"
#include "trajmicro/goals.hpp"
#include "trajmicro/models/uniedge/experts.hpp"
#include "trajmicro/models/uniedge/reference.hpp"

#if defined(TRAJMICRO_HAVE_MODEL_uniedge_official_16) && defined(TRAJMICRO_HAVE_MODEL_uniedge_official_32) && \
    defined(TRAJMICRO_HAVE_MODEL_uniedge_official_64)
#include "uniedge_official_16.hpp"
#include "uniedge_official_16_c.h"
#include "uniedge_official_32.hpp"
#include "uniedge_official_64.hpp"
#define TRAJMICRO_UNIEDGE_MODELS 1
#endif
#include "trained_uniedge_headers.inc"  // our trained UniEdge models at 16 (tests/CMakeLists.txt)

namespace trajmicro {
namespace {

std::uint32_t bits(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// The float reference of a spec (relative to the source tree), loaded once.
const host::UniEdgeReference& reference(const char* spec_file = "codegen/specs/uniedge_eth_official.json") {
  static std::map<std::string, std::unique_ptr<host::UniEdgeReference>> cache;
  auto& slot = cache[spec_file];
  if (!slot) {
    const host::UniEdgeSpec spec = host::UniEdgeSpec::load(test::source_dir() / spec_file);
    slot = std::make_unique<host::UniEdgeReference>(
        host::load_uniedge_weights(spec, host::SafetensorsFile::load(spec.weights)));
  }
  return *slot;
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

std::vector<float> reference_head(const Case& c, const host::UniEdgeReference& model = reference()) {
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
  return model.forward(in);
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

// Our trained UniEdge models (weights/uniedge_<split>.json), generated at MaxAgents 16: the float
// reference's bits on pseudo-random scenes in a 30 m and a 3 m box (tests/CMakeLists.txt writes
// the list; empty where they are not built).
template <typename Model>
void check_trained(const char* spec_file) {
  const host::UniEdgeReference& model = reference(spec_file);
  std::uint32_t state = 2027;
  for (int n = 1; n <= 16; ++n) {
    const Case sparse = random_case(n, 1.0f, &state, "sparse scene");
    expect_generated_equals<Model>(sparse, reference_head(sparse, model));
    const Case dense = random_case(n, 0.1f, &state, "3 m box");
    expect_generated_equals<Model>(dense, reference_head(dense, model));
  }
}
#define TRAJMICRO_TRAINED_MODEL(id, ns, spec_file) \
  TRAJMICRO_UNIEDGE_MODEL(Trained_##id, ns);       \
  TEST(GeneratedTrainedUniEdge, id##_16_BitExactWithFloatReference) { check_trained<Trained_##id>(spec_file); }
#include "trained_uniedge_models.inc"
#undef TRAJMICRO_TRAINED_MODEL

#ifdef TRAJMICRO_UNIEDGE_MODELS
TRAJMICRO_UNIEDGE_MODEL(UniEdge16, uniedge_official_16);
TRAJMICRO_UNIEDGE_MODEL(UniEdge32, uniedge_official_32);
TRAJMICRO_UNIEDGE_MODEL(UniEdge64, uniedge_official_64);

void check_case(const Case& c) {
  const std::vector<float> expected = reference_head(c);
  expect_generated_equals<UniEdge16>(c, expected);
  expect_generated_equals<UniEdge32>(c, expected);
  expect_generated_equals<UniEdge64>(c, expected);
}

// A random_case in a 3 m box at the 16-agent capacity (the entry-point tests below).
struct Case16 {
  Scene<16> scene;
  ForwardConditions<16> conditions;
};
Case16 case16(int n, std::uint32_t* state, const std::string& what) {
  Case16 out;
  narrow(random_case(n, 0.1f, state, what), out.scene, out.conditions);
  return out;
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
  Case16 setup = case16(4, &state, "bad conditions");
  Scene<16>& scene = setup.scene;
  ForwardConditions<16>& conditions = setup.conditions;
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
  Case16 setup = case16(12, &state, "C API");
  Scene<16>& scene = setup.scene;
  ForwardConditions<16>& conditions = setup.conditions;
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

// ---- The deployable protocol: goals from the generated goal database --------------------------

// The host's derivation of the spec's database (experts.hpp), for the checks below.
const host::GoalTables& host_database() {
  static const host::GoalTables tables = [] {
    const host::UniEdgeSpec spec =
        host::UniEdgeSpec::load(test::source_dir() / "codegen/specs/uniedge_eth_official.json");
    const auto experts = host::read_expert_set(spec.goal_database.experts);
    return host::goal_tables(
        experts, host::database_experts(experts.size(), static_cast<std::size_t>(spec.goal_database.entries)),
        host::GoalProtocol::kDeployable);
  }();
  return tables;
}

// Every live agent's `count` goal hypotheses, computed here from the host tables with core's
// retrieval, hypothesis-major.
std::vector<std::vector<Point>> expected_hypotheses(const Scene<16>& scene, int count) {
  namespace m = models::uniedge_official_16;
  std::vector<std::vector<Point>> out(static_cast<std::size_t>(count), std::vector<Point>(16));
  goals::KMeansOptions options;
  options.centres = count;
  options.seed = m::kGoalSeed;
  for (int i = 0; i < scene.num_agents; ++i) {
    Point feature[goals::kFeatureSteps], centres[goals::kMaxCentres];
    int nearest[goals::kMaxRetrieved];
    EXPECT_EQ(goals::matching_feature(scene.positions[i], kObsLen, feature), Status::kOk);
    EXPECT_EQ(goals::nearest_entries(host_database().view(), feature, m::kRetrieved, nearest), Status::kOk);
    EXPECT_EQ(goals::goal_hypotheses(host_database().view(), nearest, m::kRetrieved, options, centres, nullptr),
              Status::kOk);
    for (int h = 0; h < count; ++h) out[static_cast<std::size_t>(h)][static_cast<std::size_t>(i)] = centres[h];
  }
  return out;
}

TEST(GeneratedUniEdge, TheGoalDatabaseIsTheHostsDerivationAndFits64KiB) {
  namespace m = models::uniedge_official_16;
  const goals::GoalDatabase& db = m::goal_database();
  const host::GoalTables& want = host_database();
  ASSERT_EQ(db.entries, want.entries());
  EXPECT_LE(m::kGoalDatabaseBytes, 64u * 1024u);
  EXPECT_EQ(std::memcmp(db.features, want.features.data(), want.features.size() * sizeof(Point)), 0);
  EXPECT_EQ(std::memcmp(db.self_terms, want.self_terms.data(), want.self_terms.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(db.finals, want.finals.data(), want.finals.size() * sizeof(Point)), 0);
  EXPECT_EQ(models::uniedge_official_64::goal_database().entries, db.entries);
  // The whole workspace: the arena, then the deployable entry points' own state (docs/results.md).
  std::printf("UniEdge workspace bytes: MaxAgents 16 %zu (arena %zu), 32 %zu (arena %zu), 64 %zu (arena %zu)\n",
              sizeof(models::uniedge_official_16::Workspace), models::uniedge_official_16::kArenaBytes,
              sizeof(models::uniedge_official_32::Workspace), models::uniedge_official_32::kArenaBytes,
              sizeof(models::uniedge_official_64::Workspace), models::uniedge_official_64::kArenaBytes);
  EXPECT_LE(models::uniedge_official_32::kArenaBytes, 256u * 1024u);  // issue 16's footprint target
}

// predict: one forward whose goals are hypothesis 0 of kPredictHypotheses, keyed (0, 0, 0).
TEST(GeneratedUniEdge, PredictIsTheForwardWithTheLargestClustersGoals) {
  namespace m = models::uniedge_official_16;
  std::uint32_t state = 31;
  auto workspace = std::make_unique<m::Workspace>();
  auto got = std::make_unique<Prediction<16, 1>>();
  auto want = std::make_unique<Prediction<16, 1>>();
  for (int n : {1, 4, 16}) {
    Case16 setup = case16(n, &state, "predict");
    Scene<16>& scene = setup.scene;
    ForwardConditions<16>& conditions = setup.conditions;
    const auto hypotheses = expected_hypotheses(scene, m::kPredictHypotheses);
    for (int i = 0; i < n; ++i) conditions.goals[i] = hypotheses[0][static_cast<std::size_t>(i)];
    conditions.key = SampleKey{0, 0};
    conditions.forward = 0;
    ASSERT_EQ(m::predict_given(scene, conditions, *want, *workspace), Status::kOk);
    std::size_t allocations;
    {
      test::NoAllocationScope guard;
      ASSERT_EQ(m::predict(scene, *got, *workspace), Status::kOk);
      allocations = guard.allocations();
    }
    EXPECT_EQ(allocations, 0u);
    EXPECT_EQ(got->num_agents, n);
    EXPECT_EQ(std::memcmp(got->head, want->head, sizeof got->head), 0) << "n " << n;
  }
}

// sample: hypothesis h's forward (goals h of K, keyed (seed, window, h)) gives sample h; the head
// left is hypothesis 0's; bad counts are refused with the prediction untouched.
TEST(GeneratedUniEdge, SampleDrawsOneFuturePerGoalHypothesis) {
  namespace m = models::uniedge_official_16;
  constexpr int kK = 6;
  std::uint32_t state = 41;
  Case16 setup = case16(5, &state, "sample");
  Scene<16>& scene = setup.scene;
  ForwardConditions<16>& conditions = setup.conditions;
  const SampleKey key{99u, 7u};
  auto workspace = std::make_unique<m::Workspace>();
  auto got = std::make_unique<Prediction<16, 20>>();
  std::size_t allocations;
  {
    test::NoAllocationScope guard;
    ASSERT_EQ(m::sample(scene, *got, kK, key, *workspace), Status::kOk);
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(got->num_samples, kK);
  EXPECT_EQ(got->num_agents, 5);
  const auto hypotheses = expected_hypotheses(scene, kK);
  auto one = std::make_unique<Prediction<16, 20>>();
  for (int h = kK - 1; h >= 0; --h) {
    for (int i = 0; i < 5; ++i)
      conditions.goals[i] = hypotheses[static_cast<std::size_t>(h)][static_cast<std::size_t>(i)];
    conditions.key = key;
    conditions.forward = static_cast<std::uint32_t>(h);
    ASSERT_EQ(m::predict_given(scene, conditions, *one, *workspace), Status::kOk);
    ASSERT_EQ(sample_futures_range(scene, one->head, 5, one->samples, h, 1, key), Status::kOk);
    EXPECT_EQ(std::memcmp(got->samples[h], one->samples[h], sizeof got->samples[h]), 0) << "hypothesis " << h;
  }
  EXPECT_EQ(std::memcmp(got->head, one->head, sizeof got->head), 0);  // hypothesis 0's, run last here too
  // The hypotheses differ, so the samples do.
  EXPECT_NE(std::memcmp(got->samples[0], got->samples[1], sizeof got->samples[0]), 0);
  const auto before = std::make_unique<Prediction<16, 20>>(*got);
  EXPECT_EQ(m::sample(scene, *got, 0, key, *workspace), Status::kInvalidArgument);
  EXPECT_EQ(m::sample(scene, *got, 21, key, *workspace), Status::kInvalidArgument);  // above MaxSamples
  auto wide = std::make_unique<Prediction<16, 40>>();
  EXPECT_EQ(m::sample(scene, *wide, m::kMaxHypotheses + 1, key, *workspace), Status::kInvalidArgument);
  Scene<16> bad = scene;
  bad.positions[2][3].x = __builtin_nanf("");
  EXPECT_EQ(m::sample(bad, *got, kK, key, *workspace), Status::kNonFiniteInput);
  EXPECT_EQ(std::memcmp(got.get(), before.get(), sizeof *got), 0);
}

// One scene of case16 for the C entry points, with the C++ and C structs beside it.
struct CApiCase {
  CApiCase(int agents, std::uint32_t seed, const char* label) {
    std::uint32_t state = seed;
    scene = case16(agents, &state, label).scene;
    test::copy_to_c_scene(scene, *c_scene);
  }
  Scene<16> scene;
  std::unique_ptr<models::uniedge_official_16::Workspace> workspace =
      std::make_unique<models::uniedge_official_16::Workspace>();
  std::unique_ptr<Prediction<16, 20>> cxx = std::make_unique<Prediction<16, 20>>();
  std::unique_ptr<uniedge_official_16_scene> c_scene = std::make_unique<uniedge_official_16_scene>();
  std::unique_ptr<uniedge_official_16_prediction> c_prediction = std::make_unique<uniedge_official_16_prediction>();
  std::unique_ptr<uniedge_official_16_workspace> c_workspace = std::make_unique<uniedge_official_16_workspace>();
};

TEST(GeneratedUniEdge, TheDeployableCEntryPointsAreTheCxxOnes) {
  namespace m = models::uniedge_official_16;
  CApiCase t(7, 53, "C API deployable");
  ASSERT_EQ(m::predict(t.scene, *t.cxx, *t.workspace), Status::kOk);
  ASSERT_EQ(uniedge_official_16_predict(t.c_scene.get(), t.c_prediction.get(), t.c_workspace.get()), TRAJMICRO_OK);
  EXPECT_EQ(std::memcmp(t.c_prediction->head, t.cxx->head, sizeof t.cxx->head), 0);
  ASSERT_EQ(m::sample(t.scene, *t.cxx, 20, SampleKey{3u, 4u}, *t.workspace), Status::kOk);
  ASSERT_EQ(uniedge_official_16_sample(t.c_scene.get(), t.c_prediction.get(), 20, 3u, 4u, t.c_workspace.get()),
            TRAJMICRO_OK);
  EXPECT_EQ(t.c_prediction->num_samples, 20);
  EXPECT_EQ(std::memcmp(t.c_prediction->samples, t.cxx->samples, sizeof t.cxx->samples), 0);
  EXPECT_EQ(std::memcmp(t.c_prediction->head, t.cxx->head, sizeof t.cxx->head), 0);
  EXPECT_EQ(uniedge_official_16_sample(t.c_scene.get(), t.c_prediction.get(), 20, 3u, 4u, nullptr),
            TRAJMICRO_INVALID_ARGUMENT);
  EXPECT_EQ(uniedge_official_16_predict(t.c_scene.get(), nullptr, t.c_workspace.get()), TRAJMICRO_INVALID_ARGUMENT);
}

TEST(GeneratedUniEdge, TheReleasedSamplerCEntryPointIsTheCxxOne) {
  namespace m = models::uniedge_official_16;
  CApiCase t(6, 59, "C API released sampler");
  // One spare 16-byte step, to place the scratch off its alignment.
  auto sampler_memory = std::make_unique<std::array<trajmicro_released_sampler_scratch, 2>>();
  trajmicro_released_sampler_scratch* sampler = sampler_memory->data();
  ASSERT_EQ(m::sample(t.scene, *t.cxx, 5, SampleKey{3u, 4u}, *t.workspace, Sampler::kReleased), Status::kOk);
  ASSERT_EQ(uniedge_official_16_sample_released(t.c_scene.get(), t.c_prediction.get(), 5, 3u, 4u, t.c_workspace.get(),
                                                sampler),
            TRAJMICRO_OK);
  EXPECT_EQ(t.c_prediction->num_samples, 5);
  EXPECT_EQ(std::memcmp(t.c_prediction->samples, t.cxx->samples, sizeof t.cxx->samples[0] * 5), 0);
  EXPECT_EQ(std::memcmp(t.c_prediction->head, t.cxx->head, sizeof t.cxx->head), 0);
  EXPECT_EQ(std::memcmp(sampler->points, t.workspace->sampler_points, sizeof(Point) * 5), 0);
  // Not the i.i.d. sampler's futures.
  ASSERT_EQ(m::sample(t.scene, *t.cxx, 5, SampleKey{3u, 4u}, *t.workspace), Status::kOk);
  EXPECT_NE(std::memcmp(t.c_prediction->samples, t.cxx->samples, sizeof t.cxx->samples[0] * 5), 0);

  const auto before = std::make_unique<uniedge_official_16_prediction>(*t.c_prediction);
  EXPECT_EQ(uniedge_official_16_sample_released(t.c_scene.get(), t.c_prediction.get(), 5, 3u, 4u, t.c_workspace.get(),
                                                nullptr),
            TRAJMICRO_INVALID_ARGUMENT);
  auto* misaligned = reinterpret_cast<trajmicro_released_sampler_scratch*>(reinterpret_cast<char*>(sampler) + 4);
  EXPECT_EQ(uniedge_official_16_sample_released(t.c_scene.get(), t.c_prediction.get(), 5, 3u, 4u, t.c_workspace.get(),
                                                misaligned),
            TRAJMICRO_MISALIGNED_BUFFER);
  EXPECT_EQ(uniedge_official_16_sample_released(t.c_scene.get(), t.c_prediction.get(), 0, 3u, 4u, t.c_workspace.get(),
                                                sampler),
            TRAJMICRO_INVALID_ARGUMENT);
  t.c_scene->positions[1][2].y = __builtin_inff();
  EXPECT_EQ(uniedge_official_16_sample_released(t.c_scene.get(), t.c_prediction.get(), 5, 3u, 4u, t.c_workspace.get(),
                                                sampler),
            TRAJMICRO_NON_FINITE_INPUT);
  EXPECT_EQ(std::memcmp(t.c_prediction.get(), before.get(), sizeof *before), 0);
}

#else

TEST(GeneratedUniEdge, NeedsTheAuthorsCheckpoint) {
  GTEST_SKIP() << "../shared/checkpoints/uniedge-eth is absent: the UniEdge models were not generated";
}

#endif

}  // namespace
}  // namespace trajmicro

// The C++ float reference against the PyTorch goldens, every named stage of every golden scene,
// from the golden input (the rule of tests/golden/index.json: |cpp - torch| <= 1e-5 |torch| + 1e-6).
#include "trajmicro/models/sgcn/reference.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "support/golden.hpp"
#ifdef TRAJMICRO_HAVE_SHA256
#include "trajmicro/host/sha256.hpp"
#endif

namespace trajmicro {
namespace {

using host::SafetensorsFile;
using host::SgcnReference;
using host::SgcnSpec;

// Stage outputs in forward order, and the golden inputs each stage is fed when run alone.
struct Stage {
  const char* name;
  std::vector<const char*> inputs;
};
const Stage kStages[] = {
    {"attention_spatial", {}},
    {"attention_temporal", {}},
    {"fused_spatial", {"attention_spatial"}},
    {"mask_spatial", {"fused_spatial", "attention_temporal"}},
    {"mask_temporal", {"fused_spatial", "attention_temporal"}},
    {"adjacency_spatial", {"attention_spatial", "attention_temporal", "mask_spatial", "mask_temporal"}},
    {"adjacency_temporal", {"attention_spatial", "attention_temporal", "mask_spatial", "mask_temporal"}},
    {"gcn_spatial_temporal", {"adjacency_spatial", "adjacency_temporal"}},
    {"gcn_temporal_spatial", {"adjacency_spatial", "adjacency_temporal"}},
    {"gcn_fused", {"adjacency_spatial", "adjacency_temporal"}},
    {"tcn_output", {"gcn_fused"}},
    {"head_per_head", {"tcn_output"}},
    {"output", {"tcn_output"}},
};

// Runs the one stage that produces `name`, on the golden values of its inputs.
host::SgcnTrace run_stage_alone(const SgcnReference& model, const Stage& stage, const std::vector<float>& input,
                                const SafetensorsFile& golden, int n) {
  host::SgcnTrace in, out;
  for (const char* name : stage.inputs) in[name] = golden.f32(name);
  const std::string s = stage.name;
  if (s.rfind("attention_", 0) == 0)
    model.attention_stage(input, n, out);
  else if (s == "fused_spatial")
    model.fusion_stage(in, n, out);
  else if (s.rfind("mask_", 0) == 0)
    model.mask_stage(in, n, out);
  else if (s.rfind("adjacency_", 0) == 0)
    model.adjacency_stage(in, n, out);
  else if (s.rfind("gcn_", 0) == 0)
    model.gcn_stage(input, in, n, out);
  else if (s == "tcn_output")
    model.tcn_stage(in, n, out);
  else
    model.head_stage(in, n, out);
  return out;
}

// Every stage alone must meet the index's rule, and so must the output of the whole chain. Inside
// the chain, intermediate stages inherit the rounding differences of everything before them;
// their end-to-end agreement is printed (docs/results.md) but only the final output is held to
// the rule, since a stage that cancels (e.g. a head output near zero made of larger terms)
// amplifies upstream differences no stage can remove.
void check_set(const std::string& set_name) {
  const test::GoldenIndex index = test::load_golden_index();
  const test::GoldenSet* set = nullptr;
  for (const auto& s : index.sets) {
    if (s.name == set_name) set = &s;
  }
  ASSERT_NE(set, nullptr) << set_name << " missing from tests/golden/index.json";
  const SgcnSpec spec = SgcnSpec::load(set->spec);
  if (!std::filesystem::exists(spec.weights)) GTEST_SKIP() << "weights not present: " << spec.weights;
  ASSERT_EQ(spec.sha256, set->weights_sha256) << "the goldens were made from other weights than " << set->spec;
#ifdef TRAJMICRO_HAVE_SHA256  // native builds; cross builds rely on the same check made natively
  ASSERT_EQ(host::sha256_of_file(spec.weights), spec.sha256) << spec.weights;
#endif
  const SgcnReference model(host::load_sgcn_weights(spec, SafetensorsFile::load(spec.weights)));

  for (const auto& scene : set->scenes) {
    const SafetensorsFile golden = SafetensorsFile::load(scene.file);
    const int n = scene.num_agents;
    const auto input = golden.f32("input");
    ASSERT_EQ(input.size(), static_cast<std::size_t>(8 * n * model.input_features()));
    host::SgcnTrace chain;
    model.forward(input, n, &chain);
    for (const Stage& stage : kStages) {
      const auto want = golden.f32(stage.name);
      const auto alone = run_stage_alone(model, stage, input, golden, n).at(stage.name);
      const auto& chained = chain.at(stage.name);
      ASSERT_EQ(alone.size(), want.size()) << scene.name << " " << stage.name;
      ASSERT_EQ(chained.size(), want.size()) << scene.name << " " << stage.name;
      const test::Agreement a = test::compare(alone, want, index.relative, index.absolute_floor);
      const test::Agreement c = test::compare(chained, want, index.relative, index.absolute_floor);
      std::printf("[golden] %-19s %-27s %-20s alone %.3f  chained %.3f (of the tolerance)\n", set_name.c_str(),
                  scene.name.c_str(), stage.name, a.worst_ratio, c.worst_ratio);
      if (!set->not_asserted.empty()) continue;  // printed only (the index says why)
      EXPECT_LE(a.worst_ratio, 1.0) << set_name << " " << scene.name << " " << stage.name << " alone, element "
                                    << a.worst_index << ": C++ " << a.got << " vs PyTorch " << a.want;
      if (std::string(stage.name) == "output") {
        EXPECT_LE(c.worst_ratio, 1.0) << set_name << " " << scene.name << " output end to end, element "
                                      << c.worst_index << ": C++ " << c.got << " vs PyTorch " << c.want;
      }
    }
  }
  if (!set->not_asserted.empty()) GTEST_SKIP() << set_name << ": printed, not asserted: " << set->not_asserted;
}

// The model input built on the device (build_sgcn_input: float positions, float differences)
// against PyTorch's (differences taken in float64, then rounded): equal up to the rounding of the
// positions themselves, at most 2 ulp of the largest coordinate of the scene.
TEST(SgcnReference, DeviceFeaturesMatchGoldenInput) {
  const test::GoldenIndex index = test::load_golden_index();
  int scenes = 0;
  for (const auto& set : index.sets) {
    if (set.family != "sgcn") continue;
    const bool classes = SgcnSpec::load(set.spec).class_features;
    for (const auto& g : set.scenes) {
      if (g.num_agents > 64) continue;
      const SafetensorsFile file = SafetensorsFile::load(g.file);
      const auto positions = file.f32("positions");
      const auto want = file.f32("input");
      const auto classes_of = file.contains("class_ids") ? file.i32("class_ids") : std::vector<std::int32_t>();
      auto scene = std::make_unique<Scene<64>>();
      scene->num_agents = g.num_agents;
      float largest = 0.0f;
      for (int i = 0; i < g.num_agents; ++i) {
        for (int t = 0; t < kObsLen; ++t) {
          const float x = positions[static_cast<std::size_t>((i * 20 + t) * 2)];
          const float y = positions[static_cast<std::size_t>((i * 20 + t) * 2 + 1)];
          scene->positions[i][t] = Point{x, y};
          largest = std::max({largest, std::fabs(x), std::fabs(y)});
        }
        scene->class_ids[i] =
            classes_of.empty() ? kNoClass : static_cast<std::int8_t>(classes_of[static_cast<std::size_t>(i)]);
      }
      const auto got = host::sgcn_input(*scene, classes);
      ASSERT_EQ(got.size(), want.size()) << g.name;
      const float allowed = 2.0f * (std::nextafter(largest, 2.0f * largest + 1.0f) - largest);
      for (std::size_t k = 0; k < got.size(); ++k) {
        ASSERT_LE(std::fabs(got[k] - want[k]), allowed) << set.name << " " << g.name << " element " << k;
      }
      ++scenes;
    }
  }
  EXPECT_GE(scenes, 14);
}

// Every SGCN-family set of tests/golden/index.json, one test each (a new set needs no code here).
class GoldenSets : public ::testing::TestWithParam<std::string> {};
TEST_P(GoldenSets, FloatReferenceMatchesPyTorch) { check_set(GetParam()); }
INSTANTIATE_TEST_SUITE_P(SgcnReference, GoldenSets, ::testing::ValuesIn(test::golden_set_names("sgcn")),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           return test::test_name_of_set(p.param);
                         });

}  // namespace
}  // namespace trajmicro

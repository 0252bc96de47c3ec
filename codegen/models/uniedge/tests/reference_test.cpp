// UniEdge's C++ float reference against the PyTorch goldens (tests/golden, family "uniedge"): the
// edge lists exactly; every named stage run alone on the golden values of its inputs, and the
// output end to end from the golden inputs (positions, goals, placeholder), within the index's rule
// (|cpp - torch| <= 1e-5 |torch| + 1e-6). Inside the chain, a stage inherits the rounding of all
// before it (the step angle near 0 is ill-conditioned: one ulp of its cosine moves it by a large
// fraction); the chained agreement is printed, only the output is held to the rule.
#include "trajmicro/models/uniedge/reference.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "support/golden.hpp"
#ifdef TRAJMICRO_HAVE_SHA256
#include "trajmicro/host/sha256.hpp"
#endif

namespace trajmicro {
namespace {

using host::SafetensorsFile;
using host::UniEdgeReference;
using host::UniEdgeSpec;

host::UniEdgeInput golden_input(const SafetensorsFile& golden, int n) {
  host::UniEdgeInput in;
  in.agents = n;
  const auto positions = golden.f32("positions");  // (n, 20, 2)
  for (int i = 0; i < n; ++i) {
    for (int t = 0; t < kObsLen; ++t) {
      in.xy.push_back(positions[static_cast<std::size_t>((i * 20 + t) * 2)]);
      in.xy.push_back(positions[static_cast<std::size_t>((i * 20 + t) * 2 + 1)]);
    }
  }
  in.goals = golden.f32("goals");
  in.placeholder = golden.f32("placeholder");
  return in;
}

void check_set(const std::string& set_name) {
  const test::GoldenIndex index = test::load_golden_index();
  const test::GoldenSet* set = nullptr;
  for (const auto& s : index.sets) {
    if (s.name == set_name) set = &s;
  }
  ASSERT_NE(set, nullptr) << set_name << " missing from tests/golden/index.json";
  const UniEdgeSpec spec = UniEdgeSpec::load(set->spec);
  if (!std::filesystem::exists(spec.weights)) GTEST_SKIP() << "weights not present: " << spec.weights;
  ASSERT_EQ(spec.sha256, set->weights_sha256) << "the goldens were made from other weights than " << set->spec;
#ifdef TRAJMICRO_HAVE_SHA256
  ASSERT_EQ(host::sha256_of_file(spec.weights), spec.sha256) << spec.weights;
#endif
  const UniEdgeReference model(host::load_uniedge_weights(spec, SafetensorsFile::load(spec.weights)));
  for (const auto& scene : set->scenes) {
    const SafetensorsFile golden = SafetensorsFile::load(scene.file);
    const int n = scene.num_agents;
    const host::UniEdgeInput input = golden_input(golden, n);
    host::UniEdgeTrace chain;
    model.forward(input, &chain);
    // Each stage alone, on the golden values of its inputs; the chain's stages printed beside.
    host::UniEdgeTrace alone;
    const auto motion = golden.f32("motion");
    alone["motion"] = model.motion_stage(input);
    std::vector<std::vector<float>> fused;
    for (int p = 0; p < host::kUniEdgePatches; ++p) {
      const std::string name = "patch" + std::to_string(p);
      const host::UniEdgePatchGraph g = model.graph_stage(input, motion, p);
      EXPECT_EQ(g.rows, golden.f32(name + ".rows")) << scene.name << " " << name;
      EXPECT_EQ(g.neighbours, golden.f32(name + ".neighbours")) << scene.name << " " << name;
      alone[name + ".gat"] = g.gat;
      const host::UniEdgePatchGraph given{g.rows, g.neighbours, golden.f32(name + ".gat")};
      alone[name + ".fused"] = model.fusion_stage(input, motion, p, given);
      fused.push_back(golden.f32(name + ".fused"));
    }
    alone["tokens"] = model.token_stage(input, fused);
    alone["encoded"] = model.encoder_stage(golden.f32("tokens"), n);
    alone["output"] = model.head_stage(golden.f32("encoded"), n);
    for (const auto& [stage, got] : alone) {
      const auto want = golden.f32(stage);
      ASSERT_EQ(got.size(), want.size()) << scene.name << " " << stage;
      const std::size_t row = stage == "motion" ? kUniEdgeMotionFloats : (stage == "output" ? 5 : kUniEdgeWidth);
      const test::Agreement a = test::compare_rows(got, want, row, index.relative, index.absolute_floor);
      const test::Agreement c = test::compare(chain.at(stage), want, index.relative, index.absolute_floor);
      const test::Agreement e = test::compare(got, want, index.relative, index.absolute_floor);
      std::printf("[golden] %-20s %-26s %-14s alone %.3f (elementwise %.3f)  chained %.3f (of the tolerance)\n",
                  set_name.c_str(), scene.name.c_str(), stage.c_str(), a.worst_ratio, e.worst_ratio, c.worst_ratio);
      EXPECT_LE(a.worst_ratio, 1.0) << set_name << " " << scene.name << " " << stage << " alone, element "
                                    << a.worst_index << ": C++ " << a.got << " vs PyTorch " << a.want;
      if (stage == "output") {
        EXPECT_LE(c.worst_ratio, 1.0) << set_name << " " << scene.name << " output end to end, element "
                                      << c.worst_index << ": C++ " << c.got << " vs PyTorch " << c.want;
      }
    }
  }
}

// The goldens' placeholders were drawn by the numpy port of the counter-based generator
// (philox.py): the firmware's draw must give the same bits, agent by agent.
TEST(UniEdgeReference, PlaceholderDrawIsTheGoldensBitForBit) {
  const test::GoldenIndex index = test::load_golden_index();
  int scenes = 0;
  for (const auto& set : index.sets) {
    if (set.family != "uniedge") continue;
    for (std::size_t k = 0; k < set.scenes.size(); ++k) {
      const auto want = SafetensorsFile::load(set.scenes[k].file).f32("placeholder");
      std::vector<float> got(want.size());
      for (int i = 0; i < set.scenes[k].num_agents; ++i) {
        uniedge_placeholder(0, static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(i), 0,
                            got.data() + static_cast<std::size_t>(i) * kUniEdgeWidth);
      }
      ASSERT_EQ(std::memcmp(got.data(), want.data(), want.size() * sizeof(float)), 0) << set.scenes[k].name;
      ++scenes;
    }
  }
  EXPECT_GE(scenes, 8);
}

class UniEdgeGoldenSets : public ::testing::TestWithParam<std::string> {};
TEST_P(UniEdgeGoldenSets, FloatReferenceMatchesPyTorch) { check_set(GetParam()); }
INSTANTIATE_TEST_SUITE_P(UniEdgeReference, UniEdgeGoldenSets, ::testing::ValuesIn(test::golden_set_names("uniedge")),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           return test::test_name_of_set(p.param);
                         });

}  // namespace
}  // namespace trajmicro

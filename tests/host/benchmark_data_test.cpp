// Window and agent counts of the benchmark test splits, when ../shared/data is present (CI has
// it beside the checkout). The reference counts come from the thesis' Table 4.9 (windows) and the hand-out
// specification (ETH agents); docs/models.md lists them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "trajmicro/host/dataset.hpp"

namespace trajmicro::host {
namespace {

std::filesystem::path data_root() {
  if (const char* env = std::getenv("TRAJMICRO_DATA_DIR")) return env;
  return TRAJMICRO_SOURCE_DIR "/../shared/data";
}

bool have_data() {
  return std::filesystem::is_directory(data_root() / "eth-ucy") && std::filesystem::is_directory(data_root() / "sdd");
}

struct SplitCount {
  const char* split;
  std::size_t windows;
  std::size_t agents;
};

TEST(BenchmarkData, EthUcyTestWindowCountsMatchThesis) {
  if (!have_data()) GTEST_SKIP() << "benchmark data not found at " << data_root();
  // Windows: Table 4.9 of the thesis. Agents: the specification gives ETH's 181; the other four are the
  // counts this reader recorded in docs/results.md (a regression check, not an outside figure).
  const SplitCount expected[] = {
      {"eth", 70, 181}, {"hotel", 301, 1053}, {"univ", 947, 24334}, {"zara1", 602, 2253}, {"zara2", 921, 5833}};
  for (const auto& e : expected) {
    const SplitData d = load_split(data_root() / "eth-ucy" / e.split / "test", e.split, DatasetFormat::kEthUcy,
                                   WindowOptions{}, MalformedPolicy::kFail);
    ASSERT_TRUE(d.ok) << e.split;
    EXPECT_EQ(d.stats.windows, e.windows) << e.split;
    EXPECT_EQ(d.stats.agents, e.agents) << e.split;
    EXPECT_TRUE(d.diagnostics.empty()) << e.split;
  }
}

TEST(BenchmarkData, SddTestSplitMatchesReferenceCounts) {
  if (!have_data()) GTEST_SKIP() << "benchmark data not found at " << data_root();
  WindowOptions options;
  options.coordinate_divisor = 10.0;
  const SplitData d =
      load_split(data_root() / "sdd" / "test", "sdd", DatasetFormat::kSdd, options, MalformedPolicy::kFail);
  ASSERT_TRUE(d.ok);
  EXPECT_EQ(d.files.size(), 17u);
  EXPECT_EQ(d.stats.windows, 9435u);
  EXPECT_EQ(d.stats.agents, 61205u);
  EXPECT_EQ(d.stats.max_agents, 26);
  EXPECT_TRUE(d.diagnostics.empty());
}

// Every shipped spec's input_range (issue 15, item 11) is what its training split says: the
// largest observed |dx|, |dy| of <dataset>/train in float, as training/trajmicro_train/input_range.py
// computes it, and max_step twice that. Recomputed here from the C++ windows.
TEST(BenchmarkData, SpecInputRangesFollowTheirTrainingSplits) {
  if (!have_data()) GTEST_SKIP() << "benchmark data not found at " << data_root();
  int specs = 0;
  for (const char* folder : {"weights", "codegen/specs"}) {
    for (const auto& entry :
         std::filesystem::directory_iterator(std::filesystem::path(TRAJMICRO_SOURCE_DIR) / folder)) {
      if (entry.path().extension() != ".json") continue;
      const nlohmann::json spec = nlohmann::json::parse(std::ifstream(entry.path()));
      const std::string dataset = spec.at("dataset").get<std::string>();  // "data/eth-ucy/eth"
      ASSERT_EQ(dataset.rfind("data/", 0), 0u) << entry.path();
      WindowOptions options;
      options.coordinate_divisor = spec.at("coordinate_divisor").get<double>();
      const bool sdd = options.coordinate_divisor != 1.0;
      const SplitData train =
          load_split(data_root() / dataset.substr(5) / "train", dataset,
                     sdd ? DatasetFormat::kSdd : DatasetFormat::kEthUcy, options, MalformedPolicy::kSkipAndReport);
      ASSERT_TRUE(train.ok) << dataset;
      float largest = 0.0f;
      for (const auto& w : train.windows) {
        for (int a = 0; a < w.num_agents(); ++a) {
          for (int t = 1; t < kObsLen; ++t) {
            const float dx = static_cast<float>(w.at(a, t).x) - static_cast<float>(w.at(a, t - 1).x);
            const float dy = static_cast<float>(w.at(a, t).y) - static_cast<float>(w.at(a, t - 1).y);
            largest = std::max({largest, std::fabs(dx), std::fabs(dy)});
          }
        }
      }
      const auto& range = spec.at("input_range");
      EXPECT_EQ(range.at("trained_max_step").get<float>(), largest) << entry.path();
      EXPECT_EQ(range.at("max_step").get<float>(), 2.0f * largest) << entry.path();
      ++specs;
    }
  }
  EXPECT_EQ(specs, 17);  // 10 trained here (SGCN x 5, Multiclass-SGCN, UniEdge hotel, univ, zara1 and zara2), 7 of the
                         // authors' checkpoints (SGCN x 5, Multiclass-SGCN, UniEdge)
}

}  // namespace
}  // namespace trajmicro::host

// Window and agent counts of the benchmark test splits, when ../shared/data is present (CI has
// it beside the checkout). The reference counts come from the thesis' Table 4.9 (windows) and the hand-out
// specification (ETH agents); docs/models.md lists them.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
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

}  // namespace
}  // namespace trajmicro::host

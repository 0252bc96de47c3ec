// The Hodge-Laguerre basis (kernels::ref::hodge_laguerre) against PyTorch's (training:
// uniedge.laguerre_basis) on random sparse edge graphs, tests/golden/hodge-laguerre (written by
// hodge_goldens.py), within the goldens' per-element rule; hand-worked values; the tuned twin's
// bits are the sweeps' (HodgeLaguerreCase in kernel_cases.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "support/golden.hpp"
#include "trajmicro/kernels/reference.hpp"

namespace trajmicro {
namespace {

std::vector<float> floats_of(const nlohmann::json& values) {
  std::vector<float> out;
  for (const auto& v : values) out.push_back(static_cast<float>(v.get<double>()));
  return out;
}

TEST(KernelHodgeLaguerre, MatchesPyTorch) {
  std::ifstream file(test::source_dir() / "tests/golden/hodge-laguerre/cases.json");
  ASSERT_TRUE(file) << "tests/golden/hodge-laguerre/cases.json";
  const auto golden = nlohmann::json::parse(file);
  ASSERT_FALSE(golden["cases"].empty());
  for (const auto& c : golden["cases"]) {
    const int count = c["edges"], width = c["width"], terms = c["terms"];
    const std::vector<float> rows = floats_of(c["rows"]), sources = floats_of(c["sources"]),
                             weights = floats_of(c["weights"]), x = floats_of(c["x"]), want = floats_of(c["basis"]);
    ASSERT_EQ(want.size(), static_cast<std::size_t>(terms * count * width));
    std::vector<float> basis(want.size(), __builtin_nanf(""));
    kernels::ref::hodge_laguerre(x.data(), count, width, rows.data(), sources.data(), weights.data(), terms,
                                 basis.data());
    for (std::size_t i = 0; i < want.size(); ++i) {
      ASSERT_LE(std::fabs(basis[i] - want[i]), 1e-5f * std::fabs(want[i]) + 1e-6f)
          << count << " edges, width " << width << ", K = " << terms << ": term "
          << i / static_cast<std::size_t>(count * width) << ", element " << i % static_cast<std::size_t>(count * width);
    }
  }
}

// Two edges, each the other's only neighbour with weight 1 (P swaps them), one channel:
// x = (1, 3): T_1 = x - Px = (-2, 2); T_2 = (-P T_1 + 3 T_1 - T_0) / 2 = ((-2 - 6 - 1) / 2, (2 + 6 - 3) / 2).
TEST(KernelHodgeLaguerre, HandWorkedSwap) {
  const float x[] = {1.0f, 3.0f}, rows[] = {0.0f, 1.0f, 2.0f}, sources[] = {1.0f, 0.0f}, weights[] = {1.0f, 1.0f};
  float basis[6];
  kernels::ref::hodge_laguerre(x, 2, 1, rows, sources, weights, 3, basis);
  const float want[] = {1.0f, 3.0f, -2.0f, 2.0f, -4.5f, 2.5f};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(basis[i], want[i]) << i;
}

// An edge with no neighbours: P gives +0, so every term is the Laguerre polynomial at 0 times x
// (T_k = x for all k: L_k(0) = 1).
TEST(KernelHodgeLaguerre, IsolatedEdgeKeepsItsFeatures) {
  const float x[] = {0.75f, -2.0f}, rows[] = {0.0f, 0.0f};
  float basis[8];
  kernels::ref::hodge_laguerre(x, 1, 2, rows, nullptr, nullptr, 4, basis);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(basis[2 * k], 0.75f) << k;
    EXPECT_EQ(basis[2 * k + 1], -2.0f) << k;
  }
}

}  // namespace
}  // namespace trajmicro

// The PyTorch golden vectors (tests/golden, written by training/trajmicro_train/goldens.py): the
// index, the spec each set's weights belong to, and the tolerance rule of the index.
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "trajmicro/host/safetensors.hpp"
#include "trajmicro/models/sgcn/spec.hpp"

namespace trajmicro::test {

inline std::filesystem::path source_dir() { return TRAJMICRO_SOURCE_DIR; }

struct GoldenScene {
  std::string name;
  int num_agents = 0;
  std::filesystem::path file;
};

struct GoldenSet {
  std::string name;
  std::string family;          // the model family whose tests take the set (codegen/models/<family>)
  std::filesystem::path spec;  // the model spec whose weights the set was generated with
  std::string weights_sha256;  // of the safetensors file the goldens were computed from
  std::string not_asserted;    // why the C++-vs-PyTorch rule is printed, not asserted ("" : asserted)
  std::vector<GoldenScene> scenes;
};

struct GoldenIndex {
  double relative = 0, absolute_floor = 0;
  std::vector<GoldenSet> sets;
};

// Each set names the spec its weights belong to (weights/<stem>.json for ours, codegen/specs/ for the
// authors' checkpoints, whose specs carry the name map) and the sha256 of the weights it was made from.
inline GoldenIndex load_golden_index() {
  const auto dir = source_dir() / "tests" / "golden";
  std::ifstream in(dir / "index.json");
  const auto j = nlohmann::json::parse(in);
  GoldenIndex index;
  index.relative = j["tolerance"]["relative"].get<double>();
  index.absolute_floor = j["tolerance"]["absolute_floor"].get<double>();
  for (const auto& s : j["sets"]) {
    GoldenSet set;
    set.name = s["name"].get<std::string>();
    set.family = s["family"].get<std::string>();
    set.spec = source_dir() / s["spec"].get<std::string>();
    set.not_asserted = s.value("cpp_rule_not_asserted", std::string());
    const auto& w = s["weights"];
    set.weights_sha256 = (w.contains("safetensors_sha256") ? w["safetensors_sha256"] : w["sha256"]).get<std::string>();
    for (const auto& c : s["scenes"]) {
      set.scenes.push_back(
          {c["name"].get<std::string>(), c["num_agents"].get<int>(), dir / c["file"].get<std::string>()});
    }
    index.sets.push_back(std::move(set));
  }
  return index;
}

// A set's name as a test name (letters and digits; the rest becomes '_').
inline std::string test_name_of_set(std::string name) {
  for (char& c : name) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name;
}

// The names of the sets of one family, in index order.
inline std::vector<std::string> golden_set_names(const std::string& family) {
  std::vector<std::string> names;
  for (const auto& s : load_golden_index().sets) {
    if (s.family == family) names.push_back(s.name);
  }
  return names;
}

// Worst element of |got - want| / (relative |want| + floor): <= 1 passes the index's rule.
struct Agreement {
  double worst_ratio = 0;
  std::size_t worst_index = 0;
  float got = 0, want = 0;
};

// The same rule with each element's scale taken as the largest |want| of its row of `row` values
// (the last axis): a norm-wise bound per row, for stages whose elements are sums that cancel.
inline Agreement compare_rows(const std::vector<float>& got, const std::vector<float>& want, std::size_t row,
                              double relative, double floor) {
  Agreement a;
  for (std::size_t start = 0; start < got.size() && start < want.size(); start += row) {
    double scale = 0;
    for (std::size_t i = start; i < start + row && i < want.size(); ++i)
      scale = std::max(scale, std::fabs(double{want[i]}));
    for (std::size_t i = start; i < start + row && i < got.size() && i < want.size(); ++i) {
      const double g = got[i], w = want[i];
      const double ratio = std::isfinite(g) ? std::fabs(g - w) / (relative * scale + floor) : 1e30;
      if (ratio > a.worst_ratio) a = {ratio, i, got[i], want[i]};
    }
  }
  return a;
}

inline Agreement compare(const std::vector<float>& got, const std::vector<float>& want, double relative, double floor) {
  Agreement a;
  for (std::size_t i = 0; i < got.size() && i < want.size(); ++i) {
    const double g = got[i], w = want[i];
    const double ratio = std::isfinite(g) ? std::fabs(g - w) / (relative * std::fabs(w) + floor) : 1e30;
    if (ratio > a.worst_ratio) a = {ratio, i, got[i], want[i]};
  }
  return a;
}

}  // namespace trajmicro::test

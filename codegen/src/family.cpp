// The family registry (written by CMake from codegen/models/*, one TRAJMICRO_FAMILY line each) and
// the spec fields every family shares.
#include "trajmicro/codegen/family.hpp"

#include <nlohmann/json.hpp>

#include <fstream>

namespace trajmicro::codegen {

#define TRAJMICRO_FAMILY(name) const Family& name##_family();
#include "trajmicro_families.inc"
#undef TRAJMICRO_FAMILY

const std::vector<Family>& families() {
  static const std::vector<Family> all = {
#define TRAJMICRO_FAMILY(name) name##_family(),
#include "trajmicro_families.inc"
#undef TRAJMICRO_FAMILY
  };
  return all;
}

const Family& family_for_model(const std::string& model) {
  std::string known;
  for (const Family& f : families()) {
    for (const auto& m : f.models) {
      if (m == model) return f;
      known += (known.empty() ? "" : ", ") + m;
    }
  }
  throw CodegenError("no model family reads model '" + model + "' (known: " + known + ")");
}

SpecHeader read_spec_header(const std::filesystem::path& spec) {
  auto fail = [&](const std::string& what) -> CodegenError { return CodegenError(spec.string() + ": " + what); };
  std::ifstream in(spec);
  if (!in) throw fail("cannot open");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw fail(std::string("not valid JSON: ") + e.what());
  }
  auto string_field = [&](const char* key) {
    if (!j.is_object() || !j.contains(key) || !j[key].is_string()) throw fail(std::string("needs a string '") + key + "'");
    return j[key].get<std::string>();
  };
  if (string_field("format") != "trajmicro-model-spec") throw fail("format is not trajmicro-model-spec");
  if (!j.contains("version") || !j["version"].is_number_integer()) throw fail("needs an integer 'version'");
  if (j["version"] != 1) throw fail("only spec version 1 is understood");
  SpecHeader header;
  header.model = string_field("model");
  header.weights = spec.parent_path() / string_field("weights");
  header.sha256 = string_field("sha256");
  return header;
}

}  // namespace trajmicro::codegen

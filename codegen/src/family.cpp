// The family registry, written by CMake from codegen/models/*: one TRAJMICRO_FAMILY line each.
#include "trajmicro/codegen/family.hpp"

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

}  // namespace trajmicro::codegen

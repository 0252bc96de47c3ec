// libFuzzer harness: spec loading through graph building and arena planning at every MaxAgents up
// to the generator's limit. The first byte picks the weights the spec is read against (the
// shipped SGCN ETH, Multiclass-SGCN SDD, or the constant-velocity test model); the rest is the
// spec's JSON, written to a temporary file as the generator reads it. A bad spec must end in an
// exception (SpecError, CodegenError, a JSON error) while loading; a spec the family accepts must
// plan at every capacity it builds, with a plan that check_plan accepts (an exception there ends
// the run as a finding) and an arena that never shrinks as MaxAgents grows.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "fuzz_check.hpp"
#include "trajmicro/codegen/emit.hpp"
#include "trajmicro/codegen/family.hpp"
#include "trajmicro/codegen/graph.hpp"
#include "trajmicro/host/model_spec.hpp"

namespace fs = std::filesystem;

namespace {
const fs::path& spec_path() {
  static const fs::path path =
      fs::temp_directory_path() / ("trajmicro_fuzz_spec_" + std::to_string(getpid()) + ".json");
  return path;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace trajmicro::codegen;
  if (size == 0) return 0;
  static const fs::path kWeights[] = {
      fs::path(TRAJMICRO_SOURCE_DIR) / "weights/sgcn_eth.safetensors",
      fs::path(TRAJMICRO_SOURCE_DIR) / "weights/mcsgcn_sdd.safetensors",
      fs::path(TRAJMICRO_SOURCE_DIR) / "codegen/models/linear/tests/constant_velocity.safetensors"};
  const fs::path& weights = kWeights[data[0] % 3];
  {
    std::ofstream out(spec_path(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  std::unique_ptr<ModelSource> source;
  try {
    std::string model;
    {
      const auto spec = trajmicro::host::ModelSpec::load(spec_path());
      model = spec.model;
    }
    source = family_for_model(model).load(spec_path(), weights);
  } catch (const std::exception&) {
    return 0;  // a refusal: what a malformed spec must get
  }
  // From here an exception is a finding (it ends the run): a spec the family accepted must plan at
  // every capacity it builds, and the plan must pass check_plan.
  std::size_t previous_arena = 0;
  for (int max_agents = 1; max_agents <= kMaxMaxAgents; ++max_agents) {
    std::optional<BuiltModel> built;
    try {
      built = source->build(max_agents, /*fast_kernels=*/true);
    } catch (const CodegenError&) {
      return 0;  // a capacity the family refuses (documented: build() throws CodegenError)
    }
    const MemoryPlan plan = plan_arena(built->graph, kArenaAlignFloats);
    check_plan(built->graph, plan);
    TRAJMICRO_FUZZ_CHECK(plan.arena_floats >= previous_arena);
    previous_arena = plan.arena_floats;
  }
  return 0;
}

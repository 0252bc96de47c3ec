#include "trajmicro/models/linear/spec.hpp"

#include "trajmicro/models/linear/features.hpp"
#include "trajmicro/prediction.hpp"

namespace trajmicro::host {

TensorShapes linear_parameters() {
  const std::int64_t outputs = kPredLen * kStepGaussianFloats;
  return {{"head.weight", {outputs, kLinearInputs}}, {"head.bias", {outputs}}};
}

ModelSpec load_linear_spec(const std::filesystem::path& path) {
  ModelSpec spec = ModelSpec::load(path);
  if (spec.model != kLinearModel) spec.fail("model '" + spec.model + "' is not " + kLinearModel);
  if (spec.config_int("obs_len") != kObsLen || spec.config_int("pred_len") != kPredLen) {
    spec.fail("config.obs_len and pred_len must be 8 and 12");
  }
  spec.expect_tensors(linear_parameters());
  return spec;
}

}  // namespace trajmicro::host

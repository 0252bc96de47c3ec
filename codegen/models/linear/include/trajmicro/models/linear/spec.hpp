// The linear family's spec (model "linear-displacement"): the shared spec (model_spec.hpp) with
// config {obs_len: 8, pred_len: 12} and two tensors, head.weight (60, 16) and head.bias (60).
#pragma once

#include "trajmicro/host/model_spec.hpp"

namespace trajmicro::host {

inline constexpr const char* kLinearModel = "linear-displacement";

TensorShapes linear_parameters();

// Reads and validates the spec; throws SpecError.
ModelSpec load_linear_spec(const std::filesystem::path& path);

}  // namespace trajmicro::host

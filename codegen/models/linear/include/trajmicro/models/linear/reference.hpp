// Float reference of the linear family (host only): build_displacement_rows, then the reference
// linear kernel, then each agent's 60 outputs as (12 steps, 5). The oracle the generated code must
// equal bit for bit.
#pragma once

#include <vector>

#include "trajmicro/host/model_spec.hpp"
#include "trajmicro/models/linear/features.hpp"
#include "trajmicro/scene.hpp"

namespace trajmicro::host {

// x: (n, 16) -> (12, n, 5).
std::vector<float> linear_reference(const ModelWeights& weights, const std::vector<float>& x, int n);

template <int MaxAgents>
std::vector<float> linear_input(const Scene<MaxAgents>& scene) {
  std::vector<float> x(static_cast<std::size_t>(scene.live_agents() * kLinearInputs));
  build_displacement_rows(scene, x.data());
  return x;
}

}  // namespace trajmicro::host

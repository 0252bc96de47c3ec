// The linear family's model input of a validated scene: per live agent, its 8 observed
// displacements (dx_0, dy_0, ..., dx_7, dy_7), (dx_t, dy_t) = p_t - p_{t-1}, zero at t = 0, in the
// scene's (model) units. Row i starts at x + i * kLinearInputs. Firmware-safe: no heap, no libm.
#pragma once

#include "trajmicro/scene.hpp"

namespace trajmicro {

inline constexpr int kLinearInputs = 2 * kObsLen;

template <int MaxAgents>
void build_displacement_rows(const Scene<MaxAgents>& scene, float* x) {
  for (int i = 0; i < scene.live_agents(); ++i) {
    float* row = x + i * kLinearInputs;
    for (int t = 0; t < kObsLen; ++t) {
      row[2 * t] = t > 0 ? scene.positions[i][t].x - scene.positions[i][t - 1].x : 0.0f;
      row[2 * t + 1] = t > 0 ? scene.positions[i][t].y - scene.positions[i][t - 1].y : 0.0f;
    }
  }
}

// Its FLOPs (two subtractions per step and agent), as the kernels declare theirs.
template <class N>
constexpr N build_displacement_rows_flops(N n) {
  return 2 * kObsLen * n;
}

}  // namespace trajmicro

// The SGCN-family model input V (8, n, F) of a validated scene, in the scene's (model) units:
// V[t][i] = (t + 1, dx, dy[, class one-hot]) with (dx, dy) = p_t - p_{t-1}, zero at t = 0
// (docs/models.md "SGCN and Multiclass-SGCN"); F = 9 with class features, 3 without. An agent without a
// class (kNoClass) gets all-zero class features. Rows are packed for the live agents: row (t, i)
// starts at v + (t * n + i) * F. Firmware-safe: no heap, no libm.
#pragma once

#include "trajmicro/scene.hpp"

namespace trajmicro {

inline constexpr int sgcn_input_features(bool class_features) { return class_features ? 3 + kNumAgentClasses : 3; }

// FLOPs of build_sgcn_input (the two subtractions per step and agent), as the kernels declare theirs.
template <class N>
constexpr N build_sgcn_input_flops(N n) {
  return 2 * kObsLen * n;
}

template <int MaxAgents>
void build_sgcn_input(const Scene<MaxAgents>& scene, bool class_features, float* v) {
  const int n = scene.live_agents();
  const int f = sgcn_input_features(class_features);
  for (int t = 0; t < kObsLen; ++t) {
    for (int i = 0; i < n; ++i) {
      float* row = v + (t * n + i) * f;
      row[0] = static_cast<float>(t + 1);
      row[1] = t > 0 ? scene.positions[i][t].x - scene.positions[i][t - 1].x : 0.0f;
      row[2] = t > 0 ? scene.positions[i][t].y - scene.positions[i][t - 1].y : 0.0f;
      if (class_features) {
        for (int c = 0; c < kNumAgentClasses; ++c) row[3 + c] = scene.class_ids[i] == c ? 1.0f : 0.0f;
      }
    }
  }
}

}  // namespace trajmicro

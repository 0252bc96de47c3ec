// Small scene factories shared by the tests (firmware-safe: the bare-metal target checks use them too).
#pragma once

#include <cstdint>

#include "trajmicro/scene.hpp"

namespace trajmicro::test {

// n agents walking straight lines: agent i starts at (i, -i) and moves (0.1 * (i + 1), 0.05) per step.
template <int MaxAgents>
Scene<MaxAgents> make_linear_scene(int n) {
  Scene<MaxAgents> s{};
  s.num_agents = n;
  for (int i = 0; i < n && i < MaxAgents; ++i) {
    for (int t = 0; t < kObsLen; ++t) {
      s.positions[i][t] = Point{static_cast<float>(i) + 0.1f * static_cast<float>((i + 1) * t),
                                -static_cast<float>(i) + 0.05f * static_cast<float>(t)};
    }
    s.observed_mask[i] = Scene<MaxAgents>::kAllObserved;
    s.agent_ids[i] = 100 + i;
    s.class_ids[i] = kNoClass;
  }
  return s;
}

}  // namespace trajmicro::test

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

// Deterministic pseudo-random scenes that every target builds bit for bit alike (integer
// xorshift, exact float conversions; no <random>, whose distributions differ between standard
// libraries). n agents on noisy walks in a 30 x 30 box, every fifth agent standing still, classes
// cycling through 0..5; `state` advances with each call.
inline std::uint32_t xorshift32(std::uint32_t* state) {
  std::uint32_t x = *state;
  x ^= x << 13;
  x ^= x >> 17;
  x ^= x << 5;
  *state = x;
  return x;
}
// A multiple of 1/128 in [-range/2, range/2] (range in 1/128 units, so the value is exact).
inline float xorshift_value(std::uint32_t* state, std::uint32_t range) {
  return static_cast<float>(static_cast<int>(xorshift32(state) % (range + 1u)) - static_cast<int>(range / 2u)) / 128.0f;
}

template <int MaxAgents>
Scene<MaxAgents> make_pseudo_random_scene(int n, std::uint32_t* state) {
  Scene<MaxAgents> s{};
  s.num_agents = n;
  for (int i = 0; i < n && i < MaxAgents; ++i) {
    float x = xorshift_value(state, 3840u), y = xorshift_value(state, 3840u);        // +-15
    const float vx = xorshift_value(state, 204u), vy = xorshift_value(state, 204u);  // +-0.8 per step
    for (int t = 0; t < kObsLen; ++t) {
      s.positions[i][t] = Point{x, y};
      if (i % 5 != 4) {
        x += vx + xorshift_value(state, 12u);
        y += vy + xorshift_value(state, 12u);
      }
    }
    s.observed_mask[i] = Scene<MaxAgents>::kAllObserved;
    s.agent_ids[i] = 1000 + i;
    s.class_ids[i] = static_cast<std::int8_t>(i % kNumAgentClasses);
  }
  return s;
}

// A generated model's C scene (<name>_scene: the same members as Scene<M>) filled from a C++ one.
template <typename CScene, int MaxAgents>
void copy_to_c_scene(const Scene<MaxAgents>& from, CScene& to) {
  static_assert(sizeof to.positions == sizeof from.positions && sizeof to.agent_ids == sizeof from.agent_ids,
                "C and C++ scene capacities differ");
  to.num_agents = from.num_agents;
  __builtin_memcpy(to.positions, from.positions, sizeof to.positions);
  __builtin_memcpy(to.observed_mask, from.observed_mask, sizeof to.observed_mask);
  __builtin_memcpy(to.agent_ids, from.agent_ids, sizeof to.agent_ids);
  __builtin_memcpy(to.class_ids, from.class_ids, sizeof to.class_ids);
}

}  // namespace trajmicro::test

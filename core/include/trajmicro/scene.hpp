// Scene<MaxAgents>: the observed tracks of one prediction window, fixed capacity, no heap.
//
// Layout: positions[agent][step] for step 0..kObsLen-1 (oldest first), in the model's coordinate
// units (meters for ETH/UCY; pixels / 10 for SDD under the published protocol). Only the first
// num_agents rows are live; the rest is never read. Validation rules are in validate.hpp.
#pragma once

#include <cstdint>

#include "trajmicro/c_api.h"

namespace trajmicro {

inline constexpr int kObsLen = 8;    // observed steps (3.2 s at 2.5 Hz)
inline constexpr int kPredLen = 12;  // predicted steps (4.8 s)
inline constexpr int kNumAgentClasses = 6;
inline constexpr std::int8_t kNoClass = -1;
// Coordinates beyond this magnitude are rejected: no benchmark or vehicle frame comes near it,
// and it keeps squared distances far from float overflow.
inline constexpr float kMaxAbsCoordinate = 1.0e6f;

// One-hot class order of the published Multiclass-SGCN checkpoint (index 0..5).
enum class AgentClass : std::int8_t { kCart = 0, kSkater, kBus, kCar, kPedestrian, kBiker };

// The C API's struct (c_api.h), so C firmware and C++ share scene and sample arrays as they are.
using Point = ::trajmicro_point;
static_assert(kObsLen == TRAJMICRO_OBS_LEN && kNumAgentClasses == TRAJMICRO_NUM_AGENT_CLASSES &&
                  kNoClass == TRAJMICRO_NO_CLASS,
              "c_api.h and scene.hpp disagree");

template <int MaxAgents>
struct Scene {
  static_assert(MaxAgents >= 1, "Scene capacity must be at least one agent");
  static constexpr int kMaxAgents = MaxAgents;

  int num_agents = 0;
  Point positions[MaxAgents][kObsLen];
  // Bit t set <=> step t was observed. Every live agent needs all kObsLen bits (no gap filling).
  std::uint8_t observed_mask[MaxAgents];
  std::int32_t agent_ids[MaxAgents];
  std::int8_t class_ids[MaxAgents];  // kNoClass where the source has no class

  static constexpr std::uint8_t kAllObserved = static_cast<std::uint8_t>((1u << kObsLen) - 1u);

  // The loop bound for code that runs after validation: num_agents clamped to [0, MaxAgents], so
  // the bound is provably in range for the compiler too.
  int live_agents() const { return num_agents < 0 ? 0 : (num_agents > MaxAgents ? MaxAgents : num_agents); }
};

}  // namespace trajmicro

// ForwardConditions<MaxAgents>: what a goal-conditioned forward pass (UniEdge) reads beyond the
// scene. Each live agent's goal is the displacement from its last observed position to where the
// forward is told it is heading (model units); the key and the forward number key the forward's own
// random draws (UniEdge's per-forward placeholder), so hypothesis h of scene `window` under seed s
// draws the same bits on every target. Families whose forward reads only the scene ignore it.
#pragma once

#include <cstdint>

#include "trajmicro/sampling.hpp"
#include "trajmicro/scene.hpp"
#include "trajmicro/status.hpp"
#include "trajmicro/validate.hpp"

namespace trajmicro {

// forward < kMaxForwards: the placeholder's counter tags its step word with the top bit.
inline constexpr std::uint32_t kMaxForwards = 0x80000000u;

template <int MaxAgents>
struct ForwardConditions {
  Point goals[MaxAgents];
  SampleKey key;
  std::uint32_t forward = 0;  // which forward of this scene: the goal hypothesis' index
};

// The goals of the `agents` live agents: a NaN or +-Inf coordinate -> kNonFiniteInput, one beyond
// kMaxAbsCoordinate -> kCoordinateOutOfRange (the first bad goal decides, as validate_scene scans
// points); forward >= kMaxForwards -> kInvalidArgument.
template <int MaxAgents>
Status validate_conditions(const ForwardConditions<MaxAgents>& conditions, int agents) {
  if (conditions.forward >= kMaxForwards) return Status::kInvalidArgument;
  for (int i = 0; i < agents && i < MaxAgents; ++i) {
    const Point g = conditions.goals[i];
    if (!detail::is_finite_bits(g.x) || !detail::is_finite_bits(g.y)) return Status::kNonFiniteInput;
    if (!detail::within_range(g.x) || !detail::within_range(g.y)) return Status::kCoordinateOutOfRange;
  }
  return Status::kOk;
}

}  // namespace trajmicro

// Input validation for Scene<MaxAgents>. Runs before any predictor touches the scene; allocation
// free, O(n * kObsLen + n^2) for the duplicate-id check.
//
// Outcome per bad-input class, checked in this order (the first failure is returned; the detail
// names the agent and step). The points are one class check: they are scanned agent by agent,
// step by step, and the first bad point decides - kNonFiniteInput if it holds a NaN or +-Inf,
// kCoordinateOutOfRange if it is finite but too far out (a NaN in agent 1 does not outrank an
// out-of-range point in agent 0):
//   num_agents == 0                     -> kNoAgents
//   num_agents > MaxAgents or < 0       -> kTooManyAgents (negative counts: kInvalidArgument)
//   a live agent with a missing step    -> kTrackGap        (no interpolation: the caller decides)
//   NaN / +-Inf coordinate              -> kNonFiniteInput
//   |x| or |y| > kMaxAbsCoordinate      -> kCoordinateOutOfRange
//   class id not in [0, 6) nor kNoClass -> kInvalidClassId
//   two live agents with the same id    -> kDuplicateAgentId
// A stationary agent (all positions equal, zero velocity) and two agents at identical positions are
// valid input. ValidationDetail, when given, names the offending agent and step (-1 where none).
#pragma once

#include "trajmicro/scene.hpp"
#include "trajmicro/status.hpp"

namespace trajmicro {

struct ValidationDetail {
  int agent = -1;
  int step = -1;
  int other_agent = -1;  // the earlier agent of a duplicated id
};

namespace detail {
// Finite test on the bit pattern: exponent all ones <=> Inf or NaN. Independent of -ffast-math.
inline bool is_finite_bits(float v) {
  std::uint32_t bits;
  __builtin_memcpy(&bits, &v, sizeof bits);
  return (bits & 0x7f800000u) != 0x7f800000u;
}
inline bool within_range(float v) { return v <= kMaxAbsCoordinate && v >= -kMaxAbsCoordinate; }
inline void set_detail(ValidationDetail* d, int agent, int step, int other) {
  if (d != nullptr) {
    d->agent = agent;
    d->step = step;
    d->other_agent = other;
  }
}
}  // namespace detail

template <int MaxAgents>
Status validate_scene(const Scene<MaxAgents>& scene, ValidationDetail* detail = nullptr) {
  detail::set_detail(detail, -1, -1, -1);
  const int n = scene.num_agents;
  if (n < 0) return Status::kInvalidArgument;
  if (n == 0) return Status::kNoAgents;
  if (n > MaxAgents) return Status::kTooManyAgents;
  for (int i = 0; i < n; ++i) {
    if ((scene.observed_mask[i] & Scene<MaxAgents>::kAllObserved) != Scene<MaxAgents>::kAllObserved) {
      int missing = 0;
      while ((scene.observed_mask[i] >> missing) & 1u) ++missing;
      detail::set_detail(detail, i, missing, -1);
      return Status::kTrackGap;
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int t = 0; t < kObsLen; ++t) {
      const Point p = scene.positions[i][t];
      if (!detail::is_finite_bits(p.x) || !detail::is_finite_bits(p.y)) {
        detail::set_detail(detail, i, t, -1);
        return Status::kNonFiniteInput;
      }
      if (!detail::within_range(p.x) || !detail::within_range(p.y)) {
        detail::set_detail(detail, i, t, -1);
        return Status::kCoordinateOutOfRange;
      }
    }
  }
  for (int i = 0; i < n; ++i) {
    const int c = scene.class_ids[i];
    if (c != kNoClass && (c < 0 || c >= kNumAgentClasses)) {
      detail::set_detail(detail, i, -1, -1);
      return Status::kInvalidClassId;
    }
  }
  for (int i = 1; i < n; ++i) {
    for (int j = 0; j < i; ++j) {
      if (scene.agent_ids[i] == scene.agent_ids[j]) {
        detail::set_detail(detail, i, -1, j);
        return Status::kDuplicateAgentId;
      }
    }
  }
  return Status::kOk;
}

// A model's own input range, checked after validate_scene by its generated forward: every observed
// step of a live agent (p[t] - p[t-1] in float, t = 1..kObsLen-1, as the features compute it) within
// [-max_step, max_step] in x and in y, else kOutsideModelRange naming the agent and the step t.
// max_step comes from the model's training data (its spec's input_range).
template <int MaxAgents>
Status validate_step_range(const Scene<MaxAgents>& scene, float max_step, ValidationDetail* detail = nullptr) {
  detail::set_detail(detail, -1, -1, -1);
  for (int i = 0; i < scene.num_agents; ++i) {
    for (int t = 1; t < kObsLen; ++t) {
      const float dx = scene.positions[i][t].x - scene.positions[i][t - 1].x;
      const float dy = scene.positions[i][t].y - scene.positions[i][t - 1].y;
      if (!(dx <= max_step && dx >= -max_step && dy <= max_step && dy >= -max_step)) {
        detail::set_detail(detail, i, t, -1);
        return Status::kOutsideModelRange;
      }
    }
  }
  return Status::kOk;
}

}  // namespace trajmicro

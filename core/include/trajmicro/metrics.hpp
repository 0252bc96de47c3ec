// Displacement errors of one scene's prediction against its true future.
//
// For agent i and sample k: ADE_k = mean over the kPredLen steps of the Euclidean error,
// FDE_k = the error at the last step. Best-of-K takes min_k ADE_k and min_k FDE_k separately (as
// the released evaluation code does); mean-of-K averages them over k; the mean-trajectory errors
// use the predicted means, no sampling. Errors are computed in the scene's units and multiplied
// by `scale` (10 for SDD under the published protocol, so that errors are in pixels).
// Summation order: steps 0..11 in order for ADE, samples 0..K-1 in order for the means.
#pragma once

#include "trajmicro/prediction.hpp"
#include "trajmicro/scene.hpp"
#include "trajmicro/status.hpp"
#include "trajmicro/validate.hpp"

namespace trajmicro {

template <int MaxAgents>
struct GroundTruth {
  int num_agents = 0;
  Point future[MaxAgents][kPredLen];
};

struct AgentErrors {
  float best_ade;
  float best_fde;
  float mean_ade;
  float mean_fde;
  float traj_ade;  // of the mean trajectory
  float traj_fde;
};

namespace detail {
inline float step_error(Point a, Point b) {
  const float dx = a.x - b.x;
  const float dy = a.y - b.y;
  return __builtin_sqrtf(dx * dx + dy * dy);
}
inline void trajectory_errors(const Point (&traj)[kPredLen], const Point (&truth)[kPredLen], float* ade, float* fde) {
  float sum = 0.0f;
  float last = 0.0f;
  for (int t = 0; t < kPredLen; ++t) {
    last = step_error(traj[t], truth[t]);
    sum = sum + last;
  }
  *ade = sum / static_cast<float>(kPredLen);
  *fde = last;
}
}  // namespace detail

// The true future holds the same bounds as an observed scene, by the same rule: its points scanned
// agent by agent, step by step, the first bad one deciding - a NaN or +-Inf gives kNonFiniteInput,
// a finite point beyond kMaxAbsCoordinate kCoordinateOutOfRange; kInvalidArgument when num_agents
// is outside [1, MaxAgents]. Without it one x of 1e30 in a track file made a split's minADE inf,
// and 2e6 an ADE of 55,555.
template <int MaxAgents>
Status validate_truth(const GroundTruth<MaxAgents>& truth, ValidationDetail* detail = nullptr) {
  detail::set_detail(detail, -1, -1, -1);
  const int n = truth.num_agents;
  if (n < 1 || n > MaxAgents) return Status::kInvalidArgument;
  for (int i = 0; i < n; ++i) {
    for (int t = 0; t < kPredLen; ++t) {
      const Point p = truth.future[i][t];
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
  return Status::kOk;
}

// errors[i] for each live agent. `mean_traj` is the output of mean_trajectory(). Errors (errors
// untouched): kInvalidArgument when the agent or sample counts disagree or are empty; those of
// validate_truth.
template <int MaxAgents, int MaxSamples>
Status compute_agent_errors(const Prediction<MaxAgents, MaxSamples>& prediction,
                            const Point (&mean_traj)[MaxAgents][kPredLen], const GroundTruth<MaxAgents>& truth,
                            float scale, AgentErrors (&errors)[MaxAgents]) {
  const int n = prediction.num_agents;
  const int num_k = prediction.num_samples;
  if (n < 1 || n > MaxAgents || truth.num_agents != n || num_k < 1 || num_k > MaxSamples) {
    return Status::kInvalidArgument;
  }
  const Status truth_status = validate_truth(truth);
  if (truth_status != Status::kOk) return truth_status;
  for (int i = 0; i < n; ++i) {
    float best_ade = 0.0f, best_fde = 0.0f, sum_ade = 0.0f, sum_fde = 0.0f;
    for (int k = 0; k < num_k; ++k) {
      float ade, fde;
      detail::trajectory_errors(prediction.samples[k][i], truth.future[i], &ade, &fde);
      if (k == 0 || ade < best_ade) best_ade = ade;
      if (k == 0 || fde < best_fde) best_fde = fde;
      sum_ade = sum_ade + ade;
      sum_fde = sum_fde + fde;
    }
    float traj_ade, traj_fde;
    detail::trajectory_errors(mean_traj[i], truth.future[i], &traj_ade, &traj_fde);
    const float k_f = static_cast<float>(num_k);
    errors[i] = AgentErrors{best_ade * scale,        best_fde * scale, (sum_ade / k_f) * scale,
                            (sum_fde / k_f) * scale, traj_ade * scale, traj_fde * scale};
  }
  return Status::kOk;
}

}  // namespace trajmicro

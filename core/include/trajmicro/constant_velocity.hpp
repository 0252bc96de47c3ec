// Constant-velocity baseline: every future step repeats the last observed displacement
// (p[7] - p[6]). Deterministic by default (zero spread); with per-step sigmas it becomes an
// isotropic Gaussian around the same mean, so that best-of-K sampling means something.
//
// Like every trajmicro predictor it implements
//   Status predict(const Scene<M>&, Prediction<M, S>&) const
// validating the scene first and filling head[step][agent] and num_agents (outputs untouched on
// error). Samples are drawn afterwards by sample_futures().
#pragma once

#include "trajmicro/prediction.hpp"
#include "trajmicro/scene.hpp"
#include "trajmicro/status.hpp"
#include "trajmicro/validate.hpp"

namespace trajmicro {

class ConstantVelocity {
 public:
  // Zero spread: log sigma = -Inf.
  ConstantVelocity() {
    for (float& s : log_sigma_) s = -__builtin_inff();
  }
  // Isotropic spread with log sigma per future step (scene units); rho = 0.
  explicit ConstantVelocity(const float (&log_sigma)[kPredLen]) {
    for (int t = 0; t < kPredLen; ++t) log_sigma_[t] = log_sigma[t];
  }

  template <int MaxAgents, int MaxSamples>
  Status predict(const Scene<MaxAgents>& scene, Prediction<MaxAgents, MaxSamples>& prediction) const {
    const Status status = validate_scene(scene);
    if (status != Status::kOk) return status;
    for (int i = 0; i < scene.live_agents(); ++i) {
      const Point a = scene.positions[i][kObsLen - 2];
      const Point b = scene.positions[i][kObsLen - 1];
      const float vx = b.x - a.x;
      const float vy = b.y - a.y;
      for (int t = 0; t < kPredLen; ++t) {
        prediction.head[t][i] = StepGaussian{vx, vy, log_sigma_[t], log_sigma_[t], 0.0f};
      }
    }
    prediction.num_agents = scene.num_agents;
    prediction.num_samples = 0;
    return Status::kOk;
  }

  const float (&log_sigma() const)[kPredLen] { return log_sigma_; }

 private:
  float log_sigma_[kPredLen];
};

}  // namespace trajmicro

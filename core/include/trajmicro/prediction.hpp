// Prediction<MaxAgents, MaxSamples>: what a predictor and the sampler produce for one scene.
//
// head[step][agent] holds the model's raw 5-number output for the displacement of that future
// step: mean (mean_dx, mean_dy), sx = exp(log_sx), sy = exp(log_sy), rho = tanh(rho_raw); the
// displacement is bivariate normal with covariance [[sx^2, rho sx sy], [rho sx sy, sy^2]].
// samples[k][agent][step] are absolute positions (last observed position + cumulative sum of the
// sampled displacements), in the scene's units.
#pragma once

#include "trajmicro/scene.hpp"

namespace trajmicro {

// The C API's struct (c_api.h): a C prediction's head is written in place.
using StepGaussian = ::trajmicro_step_gaussian;
static_assert(kPredLen == TRAJMICRO_PRED_LEN, "c_api.h and scene.hpp disagree");

inline constexpr int kStepGaussianFloats = 5;  // the numbers of one head entry

// A head entry from a model's 5 output numbers (mean_dx, mean_dy, log_sx, log_sy, rho_raw) as
// consecutive floats: how generated forward passes store their output.
inline StepGaussian step_gaussian(const float* v) { return StepGaussian{v[0], v[1], v[2], v[3], v[4]}; }

template <int MaxAgents, int MaxSamples>
struct Prediction {
  static_assert(MaxSamples >= 1, "Prediction needs room for at least one sample");
  static constexpr int kMaxAgents = MaxAgents;
  static constexpr int kMaxSamples = MaxSamples;

  int num_agents = 0;
  int num_samples = 0;
  StepGaussian head[kPredLen][MaxAgents];
  Point samples[MaxSamples][MaxAgents][kPredLen];
};

}  // namespace trajmicro

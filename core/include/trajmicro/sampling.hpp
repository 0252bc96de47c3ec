// Sampling K futures from the 5-number Gaussian head.
//
// For sample k, agent i, step t the Philox block keyed by (seed; window, i, t, k) gives two
// uniforms; Box-Muller turns them into standard normals z0, z1 (det::log, det::sincos_turns, IEEE
// sqrt), and the step displacement is
//   dx = mean_dx + sx * z0,   dy = mean_dy + sy * (rho * z0 + sqrt(1 - rho^2) * z1)
// (the Cholesky factor of [[sx^2, rho sx sy], [rho sx sy, sy^2]]), sx = exp(log_sx),
// sy = exp(log_sy), rho = tanh(rho_raw). Positions are the last observed position plus the
// running sum of displacements, accumulated in step order. A log sigma of -Inf means zero spread
// (every sample equals the mean): deterministic predictors use it.
#pragma once

#include <cstdint>

#include "trajmicro/kernels/det_math.hpp"
#include "trajmicro/prediction.hpp"
#include "trajmicro/rng.hpp"
#include "trajmicro/scene.hpp"
#include "trajmicro/status.hpp"
#include "trajmicro/validate.hpp"

namespace trajmicro {

// What sample_futures draws, in one line (generated models state it as kSampler; tools print it).
inline constexpr char kSampleFuturesSampler[] =
    "per-step i.i.d. bivariate normal of the head, Philox4x32-10 keyed by (seed, window, agent, step, sample)";

// Which sampler a model's sample() uses: per-step i.i.d. draws of the head (every model), or
// UniEdge's released trajectory-coherent one (released_sampler.hpp; goal-conditioned models).
enum class Sampler : std::uint8_t { kIid = 0, kReleased = 1 };

struct SampleKey {
  std::uint64_t seed = 0;
  std::uint32_t window = 0;  // index of the scene in its evaluation set (or a frame counter)
};

// Two independent standard normals from one Philox block (Box-Muller on its first two words).
inline void standard_normal_pair(const Philox4x32Block& block, float* z0, float* z1) {
  const float u1 = uniform_oc(block.v[0]);
  const float u2 = uniform_co(block.v[1]);
  const float radius = __builtin_sqrtf(-2.0f * det::log(u1));
  float s, c;
  det::sincos_turns(u2, &s, &c);
  *z0 = radius * c;
  *z1 = radius * s;
}

// Largest accepted log sigma: exp(80) = 5.5e34 keeps sigma * z finite; above it the spread would
// overflow to Inf and the samples to Inf or NaN.
inline constexpr float kMaxLogSigma = 80.0f;

namespace detail {
inline bool log_sigma_valid(float v) { return v == -__builtin_inff() || (is_finite_bits(v) && v <= kMaxLogSigma); }
inline bool head_entry_valid(const StepGaussian& g) {
  // Means must be finite; a log sigma may be -Inf (zero spread) but not NaN, +Inf or > kMaxLogSigma.
  return is_finite_bits(g.mean_dx) && is_finite_bits(g.mean_dy) && is_finite_bits(g.rho_raw) &&
         log_sigma_valid(g.log_sx) && log_sigma_valid(g.log_sy);
}

// What every sampler checks before it draws: the scene, the range [first, first + count) of
// MaxSamples, a head made for the scene (head_agents live rows), every live entry valid.
template <int MaxAgents>
Status check_sampling(const Scene<MaxAgents>& scene, const StepGaussian (&head)[kPredLen][MaxAgents], int head_agents,
                      int first, int count, int max_samples) {
  const Status scene_status = validate_scene(scene);
  if (scene_status != Status::kOk) return scene_status;
  if (first < 0 || count < 1 || count > max_samples - first) return Status::kInvalidArgument;
  if (head_agents != scene.live_agents()) return Status::kInvalidArgument;
  for (int t = 0; t < kPredLen; ++t) {
    for (int i = 0; i < head_agents; ++i) {
      if (!head_entry_valid(head[t][i])) return Status::kNonFiniteInput;
    }
  }
  return Status::kOk;
}

// One agent's per-step Cholesky factors: sx, sy, rho and sqrt(1 - rho^2) (they do not depend on
// the sample, so a sampler computes them once per agent).
struct StepFactors {
  float sx[kPredLen], sy[kPredLen], rho[kPredLen], rho_c[kPredLen];
};
template <int MaxAgents>
StepFactors step_factors(const StepGaussian (&head)[kPredLen][MaxAgents], int agent) {
  StepFactors f;
  for (int t = 0; t < kPredLen; ++t) {
    const StepGaussian& g = head[t][agent];
    f.sx[t] = det::exp(g.log_sx);
    f.sy[t] = det::exp(g.log_sy);
    f.rho[t] = det::tanh(g.rho_raw);
    f.rho_c[t] = __builtin_sqrtf(1.0f - f.rho[t] * f.rho[t]);
  }
  return f;
}
}  // namespace detail

// Fills samples[0..num_samples) for the scene's agents from head (head_agents of its rows live):
// the array form of sample_futures, for callers that keep head and samples outside a Prediction
// (the C API). Errors (outputs untouched): invalid scene -> its validation Status; num_samples
// outside [1, MaxSamples] or head_agents != scene.num_agents -> kInvalidArgument; a NaN / +-Inf
// mean or rho, or a log sigma that is NaN, +Inf or above kMaxLogSigma -> kNonFiniteInput.
template <int MaxAgents, int MaxSamples>
Status sample_futures_into(const Scene<MaxAgents>& scene, const StepGaussian (&head)[kPredLen][MaxAgents],
                           int head_agents, Point (&samples)[MaxSamples][MaxAgents][kPredLen], int num_samples,
                           SampleKey key);

// Samples first .. first + count - 1 only (each drawn with its own index k in the counter, so they
// are the samples sample_futures_into draws at those indices): a goal-conditioned model draws each
// hypothesis' sample from that hypothesis' head. Errors as sample_futures_into, with first >= 0 and
// first + count <= MaxSamples.
template <int MaxAgents, int MaxSamples>
Status sample_futures_range(const Scene<MaxAgents>& scene, const StepGaussian (&head)[kPredLen][MaxAgents],
                            int head_agents, Point (&samples)[MaxSamples][MaxAgents][kPredLen], int first, int count,
                            SampleKey key) {
  const Status status = detail::check_sampling(scene, head, head_agents, first, count, MaxSamples);
  if (status != Status::kOk) return status;
  for (int i = 0; i < head_agents; ++i) {
    const detail::StepFactors f = detail::step_factors(head, i);
    const Point last = scene.positions[i][kObsLen - 1];
    for (int k = first; k < first + count; ++k) {
      float x = last.x;
      float y = last.y;
      for (int t = 0; t < kPredLen; ++t) {
        const StepGaussian& g = head[t][i];
        float z0, z1;
        standard_normal_pair(
            draw_block(key.seed, SampleCounter{key.window, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(t),
                                               static_cast<std::uint32_t>(k)}),
            &z0, &z1);
        const float dx = g.mean_dx + f.sx[t] * z0;
        const float dy = g.mean_dy + f.sy[t] * (f.rho[t] * z0 + f.rho_c[t] * z1);
        x = x + dx;
        y = y + dy;
        samples[k][i][t] = Point{x, y};
      }
    }
  }
  return Status::kOk;
}

template <int MaxAgents, int MaxSamples>
Status sample_futures_into(const Scene<MaxAgents>& scene, const StepGaussian (&head)[kPredLen][MaxAgents],
                           int head_agents, Point (&samples)[MaxSamples][MaxAgents][kPredLen], int num_samples,
                           SampleKey key) {
  return sample_futures_range(scene, head, head_agents, samples, 0, num_samples, key);
}

// Fills prediction.samples[0..num_samples) for the scene's agents from prediction.head and sets
// prediction.num_samples. Errors as sample_futures_into (with prediction.num_agents as
// head_agents); on an error the prediction is untouched.
template <int MaxAgents, int MaxSamples>
Status sample_futures(const Scene<MaxAgents>& scene, Prediction<MaxAgents, MaxSamples>& prediction, int num_samples,
                      SampleKey key) {
  const Status status =
      sample_futures_into(scene, prediction.head, prediction.num_agents, prediction.samples, num_samples, key);
  if (status == Status::kOk) prediction.num_samples = num_samples;
  return status;
}

// The trajectory of the predicted means: last observed position + running sum of (mean_dx,
// mean_dy). Seed free; regression checks compare it exactly.
template <int MaxAgents, int MaxSamples>
Status mean_trajectory(const Scene<MaxAgents>& scene, const Prediction<MaxAgents, MaxSamples>& prediction,
                       Point (&out)[MaxAgents][kPredLen]) {
  const Status scene_status = validate_scene(scene);
  if (scene_status != Status::kOk) return scene_status;
  if (prediction.num_agents != scene.num_agents) return Status::kInvalidArgument;
  for (int i = 0; i < scene.live_agents(); ++i) {
    float x = scene.positions[i][kObsLen - 1].x;
    float y = scene.positions[i][kObsLen - 1].y;
    for (int t = 0; t < kPredLen; ++t) {
      x = x + prediction.head[t][i].mean_dx;
      y = y + prediction.head[t][i].mean_dy;
      out[i][t] = Point{x, y};
    }
  }
  return Status::kOk;
}

}  // namespace trajmicro

// UniEdge's released sampler, in our deterministic form (docs/models.md "Samplers"): per scene, the
// K centres of k-means over 1000 standard-normal 2-D draws, times 0.8, shared by every agent and
// every step; sample k = mean + chol(Sigma) r_k at each step, so each sample is one coherent shift
// of the whole predicted trajectory. The released code draws with numpy's Mersenne Twister and
// clusters with scikit-learn (10 inits); ours draws Philox normals keyed by (seed; window, agent
// word 0xFFFFFFFF, kReleasedSamplerTag, draw) and clusters with goals::kmeans_large (10 inits), so
// every target computes the same points, and they are not the released code's points.
#pragma once

#include <cstdint>
#include <new>

#include "trajmicro/c_api.h"
#include "trajmicro/goals.hpp"
#include "trajmicro/prediction.hpp"
#include "trajmicro/sampling.hpp"
#include "trajmicro/validate.hpp"

namespace trajmicro {

inline constexpr int kReleasedSamplerDraws = 1000;
inline constexpr float kReleasedSamplerScale = 0.8f;
inline constexpr int kReleasedSamplerInits = 10;
inline constexpr int kReleasedSamplerIterations = 300;             // scikit-learn's default cap
inline constexpr std::uint32_t kReleasedSamplerTag = 0x40000000u;  // step word: apart from samples and placeholders

inline constexpr char kReleasedSamplerName[] =
    "released (trajectory-coherent): k-means centres of 1000 Philox standard normals x 0.8, shared by all agents "
    "and steps";

struct ReleasedSamplerScratch {
  Point draws[kReleasedSamplerDraws];
  goals::KMeansLargeScratch kmeans;
};

static_assert(sizeof(ReleasedSamplerScratch) == TRAJMICRO_RELEASED_SAMPLER_STATE_BYTES &&
                  alignof(ReleasedSamplerScratch) <= 16 && goals::kMaxCentres == TRAJMICRO_MAX_GOAL_HYPOTHESES,
              "c_api.h's trajmicro_released_sampler_scratch no longer holds the C++ scratch");

// The C scratch's state bytes as the C++ scratch. Placement new of a trivial type writes nothing; it
// only starts the object's lifetime in the caller's bytes.
inline ReleasedSamplerScratch& released_sampler_scratch(trajmicro_released_sampler_scratch& c) {
  return *::new (static_cast<void*>(c.state)) ReleasedSamplerScratch;
}

// The `count` points r_0 .. r_{count-1} of one scene (1 <= count <= goals::kMaxCentres, else
// kInvalidArgument; points written only on kOk).
Status released_sampler_points(SampleKey key, int count, Point* points, ReleasedSamplerScratch& scratch);

// Samples first .. first + count - 1 from head with the points (points[k] for sample k): per agent
// and step, dx = mean_dx + sx r.x, dy = mean_dy + sy (rho r.x + sqrt(1 - rho^2) r.y), positions
// accumulated from the last observed one. Errors as sample_futures_range.
template <int MaxAgents, int MaxSamples>
Status sample_futures_points(const Scene<MaxAgents>& scene, const StepGaussian (&head)[kPredLen][MaxAgents],
                             int head_agents, Point (&samples)[MaxSamples][MaxAgents][kPredLen], int first, int count,
                             const Point* points) {
  if (points == nullptr) return Status::kInvalidArgument;
  const Status status = detail::check_sampling(scene, head, head_agents, first, count, MaxSamples);
  if (status != Status::kOk) return status;
  for (int i = 0; i < head_agents; ++i) {
    const detail::StepFactors f = detail::step_factors(head, i);
    const Point last = scene.positions[i][kObsLen - 1];
    for (int k = first; k < first + count; ++k) {
      const Point r = points[k];
      float x = last.x, y = last.y;
      for (int t = 0; t < kPredLen; ++t) {
        const StepGaussian& g = head[t][i];
        x = x + (g.mean_dx + f.sx[t] * r.x);
        y = y + (g.mean_dy + f.sy[t] * (f.rho[t] * r.x + f.rho_c[t] * r.y));
        samples[k][i][t] = Point{x, y};
      }
    }
  }
  return Status::kOk;
}

}  // namespace trajmicro

// The generated models' output bits on every target: a fixed set of pseudo-random scenes (every
// live count 1..16, built bit for bit alike everywhere), each run through the forward pass and the
// sampler, digested. Only the models this build generated are compiled in (target_models.inc).
#include "model_checks.hpp"

#include "../support/fnv1a.hpp"

#include "../support/scene_builders.hpp"
#include "trajmicro/prediction.hpp"
#include "trajmicro/sampling.hpp"

#include "target_model_headers.inc"  // the generated models (tests/target/CMakeLists.txt)

namespace trajmicro::target {
namespace {

using test::Fnv1a;

constexpr int kCap = 16;
constexpr int kSamples = 20;

// Static: the prediction (~32 KiB) and the arenas (~100 KiB each) do not belong on a firmware stack.
Prediction<kCap, kSamples> g_model_prediction;

// FNV-1a over the head (five floats per step and agent) and the samples, as exact bits; a NaN
// would fold to the canonical one, but a valid scene gives none (the sampler rejects them).
class ModelDigest {
 public:
  void add(const Prediction<kCap, kSamples>& p) {
    for (int t = 0; t < kPredLen; ++t) {
      for (int i = 0; i < p.num_agents; ++i) {
        const StepGaussian& g = p.head[t][i];
        add_float(g.mean_dx);
        add_float(g.mean_dy);
        add_float(g.log_sx);
        add_float(g.log_sy);
        add_float(g.rho_raw);
      }
    }
    for (int k = 0; k < p.num_samples; ++k) {
      for (int i = 0; i < p.num_agents; ++i) {
        for (int t = 0; t < kPredLen; ++t) {
          add_float(p.samples[k][i][t].x);
          add_float(p.samples[k][i][t].y);
        }
      }
    }
  }
  void add_u32(std::uint32_t v) { hash_.add_u32(v); }
  std::uint32_t value() const { return hash_.value(); }

 private:
  void add_float(float f) { hash_.add_float(f); }
  Fnv1a hash_;
};

// Runs every scene of the set through Model (a generated namespace's predict + Workspace); a
// Status other than kOk enters the digest too, so a failure cannot go unnoticed.
template <typename Workspace, typename Predict>
std::uint32_t digest_scene_set(Workspace& workspace, Predict predict) {
  ModelDigest h;
  std::uint32_t state = 2026u;
  for (int n = 1; n <= kCap; ++n) {
    const Scene<kCap> scene = test::make_pseudo_random_scene<kCap>(n, &state);
    Prediction<kCap, kSamples>& p = g_model_prediction;
    p = Prediction<kCap, kSamples>{};
    Status status = predict(scene, p, workspace);
    if (status == Status::kOk)
      status = sample_futures(scene, p, kSamples, SampleKey{7u, static_cast<std::uint32_t>(n)});
    h.add_u32(static_cast<std::uint32_t>(status));
    if (status == Status::kOk) h.add(p);
  }
  return h.value();
}

// Static: each arena is ~100 KiB.
#define TRAJMICRO_TARGET_MODEL(ns, label, digest) models::ns::Workspace g_##ns##_workspace;
#include "target_models.inc"
#undef TRAJMICRO_TARGET_MODEL

}  // namespace

#define TRAJMICRO_TARGET_MODEL(ns, label, digest)                                                                  \
  std::uint32_t ns##_digest() {                                                                                    \
    return digest_scene_set(g_##ns##_workspace, [](const Scene<kCap>& s, Prediction<kCap, kSamples>& p, auto& w) { \
      return models::ns::predict(s, p, w);                                                                         \
    });                                                                                                            \
  }
#include "target_models.inc"
#undef TRAJMICRO_TARGET_MODEL

}  // namespace trajmicro::target

// The generated models' output bits on every target: a fixed set of pseudo-random scenes (every
// live count 1..16, built bit for bit alike everywhere), each run through the forward pass and the
// sampler, digested. Only the models this build generated are compiled in (target_models.inc).
#include "model_checks.hpp"

#include <cstring>
#include <initializer_list>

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

// Runs every scene of the set through a generated model's predict and sample; a Status other
// than kOk enters the digest too, so a failure cannot go unnoticed. A goal-conditioned model runs
// one forward per sample, too slow on an emulated board for the whole set: it takes the live
// counts 1, 2, 3 and 16 (the others are still drawn, so every model sees the same scenes) with 3
// samples each, from the released sampler at even counts and the i.i.d. one at odd counts. Every
// other model: all counts, 20 i.i.d. samples.
template <typename Workspace, typename Predict, typename Sample>
std::uint32_t digest_scene_set(Workspace& workspace, bool conditioned, Predict predict, Sample sample) {
  ModelDigest h;
  std::uint32_t state = 2026u;
  for (int n = 1; n <= kCap; ++n) {
    const Scene<kCap> scene = test::make_pseudo_random_scene<kCap>(n, &state);
    if (conditioned && n > 3 && n < kCap) continue;
    Prediction<kCap, kSamples>& p = g_model_prediction;
    p = Prediction<kCap, kSamples>{};
    Status status = predict(scene, p, workspace);
    const int samples = conditioned ? 3 : kSamples;
    const Sampler sampler = conditioned && n % 2 == 0 ? Sampler::kReleased : Sampler::kIid;
    if (status == Status::kOk)
      status = sample(scene, p, samples, SampleKey{7u, static_cast<std::uint32_t>(n)}, workspace, sampler);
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

// Entry guards: every model's C entry points called with one struct off its alignment (the
// workspace by 4 bytes, the scene or the prediction by 2) must return MISALIGNED_BUFFER and leave
// the prediction's bytes as they were (their hash); the aligned call must then succeed. The digest of those
// outcomes is the same for every model, so one value is committed (kEntryGuardsDigest); a model
// that differs makes the check return 0. The structs live in g_guard_memory and the workspace
// statics above, at offsets only (nothing is read through a misaligned pointer).
namespace {

constexpr std::size_t max_of(std::initializer_list<std::size_t> sizes) {
  std::size_t m = 0;
  for (std::size_t s : sizes) m = s > m ? s : m;
  return m;
}
constexpr std::size_t kGuardSceneBytes = max_of({
#define TRAJMICRO_TARGET_MODEL(ns, label, digest) sizeof(ns##_scene),
#include "target_models.inc"
#undef TRAJMICRO_TARGET_MODEL
});
constexpr std::size_t kGuardPredictionBytes = max_of({
#define TRAJMICRO_TARGET_MODEL(ns, label, digest) sizeof(ns##_prediction),
#include "target_models.inc"
#undef TRAJMICRO_TARGET_MODEL
});
struct GuardMemory {
  alignas(16) unsigned char scene[kGuardSceneBytes + 16];
  alignas(16) unsigned char prediction[kGuardPredictionBytes + 16];
};
GuardMemory g_guard_memory;

template <typename CScene, typename CPrediction, typename CWorkspace, typename Predict, typename Sample>
std::uint32_t entry_guards(unsigned char* workspace_bytes, Predict predict, Sample sample) {
  GuardMemory& m = g_guard_memory;
  const Scene<kCap> valid = test::make_linear_scene<kCap>(3);
  CScene c{};
  test::copy_to_c_scene(valid, c);
  auto scene_at = [&](std::size_t offset) {
    std::memcpy(m.scene + offset, &c, sizeof c);
    return reinterpret_cast<const CScene*>(m.scene + offset);
  };
  auto prediction_at = [&](std::size_t offset) { return reinterpret_cast<CPrediction*>(m.prediction + offset); };
  auto workspace_at = [&](std::size_t offset) { return reinterpret_cast<CWorkspace*>(workspace_bytes + offset); };
  std::memset(m.prediction, 0xab, sizeof m.prediction);
  auto prediction_bytes = [&] {
    Fnv1a bytes;
    for (const unsigned char b : m.prediction) bytes.add_u32(b);
    return bytes.value();
  };
  const std::uint32_t untouched = prediction_bytes();
  Fnv1a h;
  auto add = [&](trajmicro_status status) {
    h.add_u32(static_cast<std::uint32_t>(status));
    h.add_u32(prediction_bytes() == untouched ? 1u : 0u);
  };
  add(predict(scene_at(0), prediction_at(0), workspace_at(4)));
  add(predict(scene_at(2), prediction_at(0), workspace_at(0)));
  add(predict(scene_at(0), prediction_at(2), workspace_at(0)));
  add(sample(scene_at(2), prediction_at(0), workspace_at(0)));
  add(sample(scene_at(0), prediction_at(2), workspace_at(0)));
  add(predict(scene_at(0), prediction_at(0), workspace_at(0)));  // aligned: TRAJMICRO_OK
  return h.value();
}

}  // namespace

std::uint32_t entry_guards_digest() {
  std::uint32_t first = 0;
  bool have_first = false;
#define TRAJMICRO_TARGET_MODEL(ns, label, digest)                                                                    \
  {                                                                                                                  \
    const std::uint32_t d = entry_guards<ns##_scene, ns##_prediction, ns##_workspace>(                               \
        reinterpret_cast<unsigned char*>(&g_##ns##_workspace),                                                       \
        [](const ns##_scene* s, ns##_prediction* p, ns##_workspace* w) { return ns##_predict(s, p, w); },            \
        [](const ns##_scene* s, ns##_prediction* p, ns##_workspace* w) { return ns##_sample(s, p, 1, 1u, 0u, w); }); \
    if (have_first && d != first) return 0;                                                                          \
    first = d;                                                                                                       \
    have_first = true;                                                                                               \
  }
#include "target_models.inc"
#undef TRAJMICRO_TARGET_MODEL
  return first;
}

#define TRAJMICRO_TARGET_MODEL(ns, label, digest)                                                                  \
  std::uint32_t ns##_digest() {                                                                                    \
    return digest_scene_set(                                                                                       \
        g_##ns##_workspace, models::ns::kConditioned,                                                              \
        [](const Scene<kCap>& s, Prediction<kCap, kSamples>& p, auto& w) { return models::ns::predict(s, p, w); }, \
        [](const Scene<kCap>& s, Prediction<kCap, kSamples>& p, int k, SampleKey key, auto& w, Sampler sampler) {  \
          return models::ns::sample(s, p, k, key, w, sampler);                                                     \
        });                                                                                                        \
  }
#include "target_models.inc"
#undef TRAJMICRO_TARGET_MODEL

}  // namespace trajmicro::target

// libFuzzer harness: scene validation and every generated model's C++ and C entry points, against
// an oracle written from the documented rules (docs/contracts.md "Bad input"), not from the code:
//   - the status is the first failing class in the documented order, or kOk;
//   - a refused call leaves the prediction's bytes as they were;
//   - an accepted one gives a finite head, the same bits from the fast and the reference kernels
//     and from the C entry point, finite samples from sample() and the C sampler (the same bits),
//     and no heap allocation (outside ASan builds, where the trap covers operator new only).
// The first byte picks the model; the rest is decoded into a Scene<16> (decode_scene): mostly
// smooth tracks, with raw floats, non-finite values, huge coordinates, long steps, gaps, bad
// classes and repeated ids mixed in.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>

#include "../support/alloc_guard.hpp"
#include "../support/scene_builders.hpp"
#include "fuzz_check.hpp"
#include "fuzz_models.inc"  // the generated models (tests/fuzz/CMakeLists.txt)
#include "trajmicro/prediction.hpp"
#include "trajmicro/scene.hpp"

namespace {

using namespace trajmicro;
constexpr int kCap = 16;
constexpr int kSamples = 20;

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t next(std::uint8_t fallback) { return at_ < size_ ? data_[at_++] : fallback; }
  float raw_float() {
    std::uint32_t bits = 0;
    for (int b = 0; b < 4; ++b) bits |= static_cast<std::uint32_t>(next(0)) << (8 * b);
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

// One coordinate after `previous`: a tag byte chooses a small step (most tags), a raw float, or
// a special value.
float next_coordinate(Bytes& in, float previous) {
  const std::uint8_t tag = in.next(128);
  if (tag < 224) return previous + (static_cast<float>(tag) - 112.0f) * 0.02f;
  switch (tag) {
    case 224: return NAN;
    case 225: return INFINITY;
    case 226: return -INFINITY;
    case 227: return 1.0e6f;
    case 228: return -1.0e6f;
    case 229: return 1.0000001e6f;
    case 230: return previous + 3.0f;
    case 231: return previous - 150.0f;
    default: return in.raw_float();
  }
}

Scene<kCap> decode_scene(Bytes& in) {
  Scene<kCap> s{};
  const std::uint8_t count = in.next(3);
  s.num_agents = count < 240 ? count % (kCap + 1) : static_cast<int>(count) - 250;  // -10..5 sometimes
  for (int i = 0; i < kCap; ++i) {
    float x = static_cast<float>(i), y = 0.5f * static_cast<float>(i);
    for (int t = 0; t < kObsLen; ++t) {
      x = next_coordinate(in, x);
      y = next_coordinate(in, y);
      s.positions[i][t] = Point{x, y};
    }
    const std::uint8_t flags = in.next(0);
    s.observed_mask[i] = flags >= 250 ? static_cast<std::uint8_t>(in.next(0x7f)) : Scene<kCap>::kAllObserved;
    s.agent_ids[i] = flags >= 240 && flags < 250 ? 7 : 100 + i;
    const std::uint8_t cls = in.next(0);
    s.class_ids[i] = cls >= 248 ? static_cast<std::int8_t>(cls - 252) : static_cast<std::int8_t>(cls % 7 - 1);
  }
  return s;
}

// The documented rules (validate_scene's order, then the model's step range), written anew.
Status expected_status(const Scene<kCap>& s, float max_step) {
  const int n = s.num_agents;
  if (n < 0) return Status::kInvalidArgument;
  if (n == 0) return Status::kNoAgents;
  if (n > kCap) return Status::kTooManyAgents;
  for (int i = 0; i < n; ++i)
    if (s.observed_mask[i] != 0xff) return Status::kTrackGap;
  for (int i = 0; i < n; ++i) {  // the first bad point decides between the two classes
    for (int t = 0; t < kObsLen; ++t) {
      const Point p = s.positions[i][t];
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) return Status::kNonFiniteInput;
      if (std::fabs(p.x) > kMaxAbsCoordinate || std::fabs(p.y) > kMaxAbsCoordinate)
        return Status::kCoordinateOutOfRange;
    }
  }
  for (int i = 0; i < n; ++i)
    if (s.class_ids[i] != kNoClass && (s.class_ids[i] < 0 || s.class_ids[i] >= kNumAgentClasses))
      return Status::kInvalidClassId;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < i; ++j)
      if (s.agent_ids[i] == s.agent_ids[j]) return Status::kDuplicateAgentId;
  for (int i = 0; i < n; ++i)
    for (int t = 1; t < kObsLen; ++t)
      if (std::fabs(s.positions[i][t].x - s.positions[i][t - 1].x) > max_step ||
          std::fabs(s.positions[i][t].y - s.positions[i][t - 1].y) > max_step)
        return Status::kOutsideModelRange;
  return Status::kOk;
}

bool finite_head(const StepGaussian (&head)[kPredLen][kCap], int n) {
  for (int t = 0; t < kPredLen; ++t)
    for (int i = 0; i < n; ++i) {
      const StepGaussian& g = head[t][i];
      if (!std::isfinite(g.mean_dx) || !std::isfinite(g.mean_dy) || !std::isfinite(g.log_sx) ||
          !std::isfinite(g.log_sy) || !std::isfinite(g.rho_raw))
        return false;
    }
  return true;
}

struct Buffers {
  Prediction<kCap, kSamples> fast, reference, before;
  StepGaussian predicted[kPredLen][kCap];
};

// One model: ns (fast kernels), ref_ns (reference kernels), the C functions of ns.
template <typename Workspace, typename RefWorkspace, typename CScene, typename CPrediction, typename CWorkspace,
          typename Api>
void run_model(const Scene<kCap>& scene, float max_step, Api api) {
  static auto ws = std::make_unique<Workspace>();
  static auto ref_ws = std::make_unique<RefWorkspace>();
  static auto buffers = std::make_unique<Buffers>();
  static auto c_scene = std::make_unique<CScene>();
  static auto c_prediction = std::make_unique<CPrediction>();
  static auto c_workspace = std::make_unique<CWorkspace>();
  Buffers& b = *buffers;
  std::memset(static_cast<void*>(&b.fast), 0xab, sizeof b.fast);
  std::memcpy(static_cast<void*>(&b.before), &b.fast, sizeof b.fast);
  const Status expected = expected_status(scene, max_step);
  Status status, sample_status = Status::kOk;
  std::size_t allocations = 0;
  {
    trajmicro::test::NoAllocationScope guard;
    status = api.predict(scene, b.fast, *ws);
    // sample() of a goal-conditioned model runs its own forwards and leaves another head: keep
    // predict()'s for the comparisons below.
    std::memcpy(b.predicted, b.fast.head, sizeof b.predicted);
    if (status == Status::kOk) sample_status = api.sample(scene, b.fast, api.samples(), SampleKey{3u, 4u}, *ws);
    allocations = guard.allocations();
  }
  TRAJMICRO_FUZZ_CHECK(status == expected);
  TRAJMICRO_FUZZ_CHECK(allocations == 0);
  trajmicro::test::copy_to_c_scene(scene, *c_scene);
  const trajmicro_status c_status = api.c_predict(c_scene.get(), c_prediction.get(), c_workspace.get());
  TRAJMICRO_FUZZ_CHECK(static_cast<int>(c_status) == static_cast<int>(expected));
  if (status != Status::kOk) {
    TRAJMICRO_FUZZ_CHECK(std::memcmp(static_cast<const void*>(&b.fast), &b.before, sizeof b.fast) == 0);
    return;
  }
  const int n = scene.num_agents;
  TRAJMICRO_FUZZ_CHECK(finite_head(b.fast.head, n));
  TRAJMICRO_FUZZ_CHECK(api.ref_predict(scene, b.reference, *ref_ws) == Status::kOk);
  // Only the live agents' rows are written; the rest keep whatever they held.
  const std::size_t live_bytes = sizeof(StepGaussian) * static_cast<std::size_t>(n);
  for (int t = 0; t < kPredLen; ++t) {
    TRAJMICRO_FUZZ_CHECK(std::memcmp(b.predicted[t], b.reference.head[t], live_bytes) == 0);
    TRAJMICRO_FUZZ_CHECK(std::memcmp(c_prediction->head[t], b.predicted[t], live_bytes) == 0);
  }
  // Forward and sample agree: an accepted scene samples, finitely.
  TRAJMICRO_FUZZ_CHECK(sample_status == Status::kOk);
  for (int k = 0; k < api.samples(); ++k)
    for (int i = 0; i < n; ++i)
      for (int t = 0; t < kPredLen; ++t)
        TRAJMICRO_FUZZ_CHECK(std::isfinite(b.fast.samples[k][i][t].x) && std::isfinite(b.fast.samples[k][i][t].y));
  TRAJMICRO_FUZZ_CHECK(api.c_sample(c_scene.get(), c_prediction.get(), api.samples(), 3u, 4u, c_workspace.get()) ==
                       TRAJMICRO_OK);
  for (int k = 0; k < api.samples(); ++k) {
    TRAJMICRO_FUZZ_CHECK(std::memcmp(c_prediction->samples[k], b.fast.samples[k],
                                     sizeof(Point) * kPredLen * static_cast<std::size_t>(n)) == 0);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The first byte picks the model (one forward pass per kernel set and API per input keeps the
  // harness fast enough to explore), the rest is the scene.
  static constexpr int kModels = 0
#define TRAJMICRO_FUZZ_MODEL(ns, ref_ns) +1
#include "fuzz_model_list.inc"
#undef TRAJMICRO_FUZZ_MODEL
      ;
  Bytes in(data, size);
  const int chosen = in.next(0) % kModels;
  const Scene<kCap> scene = decode_scene(in);
  int index = 0;
#define TRAJMICRO_FUZZ_MODEL(ns, ref_ns)                                                                      \
  if (index++ == chosen) {                                                                                    \
    struct Api {                                                                                              \
      /* A goal-conditioned model's sample runs a forward per sample: two keep the harness fast. */           \
      static int samples() { return models::ns::kConditioned ? 2 : kSamples; }                                \
      Status predict(const Scene<kCap>& s, Prediction<kCap, kSamples>& p, models::ns::Workspace& w) {         \
        return models::ns::predict(s, p, w);                                                                  \
      }                                                                                                       \
      Status sample(const Scene<kCap>& s, Prediction<kCap, kSamples>& p, int k, SampleKey key,                \
                    models::ns::Workspace& w) {                                                               \
        return models::ns::sample(s, p, k, key, w);                                                           \
      }                                                                                                       \
      Status ref_predict(const Scene<kCap>& s, Prediction<kCap, kSamples>& p, models::ref_ns::Workspace& w) { \
        return models::ref_ns::predict(s, p, w);                                                              \
      }                                                                                                       \
      trajmicro_status c_predict(const ns##_scene* s, ns##_prediction* p, ns##_workspace* w) {                \
        return ns##_predict(s, p, w);                                                                         \
      }                                                                                                       \
      trajmicro_status c_sample(const ns##_scene* s, ns##_prediction* p, int k, std::uint64_t seed,           \
                                std::uint32_t window, ns##_workspace* w) {                                    \
        return ns##_sample(s, p, k, seed, window, w);                                                         \
      }                                                                                                       \
    };                                                                                                        \
    run_model<models::ns::Workspace, models::ref_ns::Workspace, ns##_scene, ns##_prediction, ns##_workspace>( \
        scene, models::ns::kMaxStepDisplacement, Api{});                                                      \
  }
#include "fuzz_model_list.inc"
#undef TRAJMICRO_FUZZ_MODEL
  return 0;
}

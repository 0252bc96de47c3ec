#include "target_checks.hpp"

#include <cstring>

#include "../support/fnv1a.hpp"
#include "../support/kernel_cases.hpp"
#include "../support/scene_builders.hpp"
#include "kernel_checks.hpp"
#include "model_checks.hpp"
#include "trajmicro/constant_velocity.hpp"
#include "trajmicro/goals.hpp"
#include "trajmicro/kernels/det_math.hpp"
#include "trajmicro/prediction.hpp"
#include "trajmicro/sampling.hpp"
#include "trajmicro/scene.hpp"
#include "trajmicro/validate.hpp"

namespace trajmicro::target {
namespace {

using test::Fnv1a;

// Committed digests (the generated models' are in the model registry, cmake/models.cmake). If an
// arithmetic change is deliberate, update the value together with docs/results.md; every target
// must then agree on the new value.
constexpr std::uint32_t kDetMathDigest = 0x4e854fbcu;
constexpr std::uint32_t kSamplingDigest = 0x86deeefbu;
constexpr std::uint32_t kValidationDigest = 0x43eeb066u;
constexpr std::uint32_t kFastKernelsDigest = 0xf9ad9c6au;                  // cases of tests/support/kernel_cases.hpp
constexpr std::uint32_t kFastKernelsSubnormalDigest = 0xd6a0ea59u;         // the same with subnormal inputs
constexpr std::uint32_t kFastKernelsSubnormalOutputsDigest = 0xa26e7c99u;  // all-subnormal inputs, zero bias
constexpr std::uint32_t kFastElementwiseDigest = 0x38c55e52u;              // the element-wise cases, both ways
constexpr std::uint32_t kEntryGuardsDigest = 0xeb11353du;                  // misaligned C calls: model_checks.cpp
constexpr std::uint32_t kGoalMathDigest = 0xeb9bd6dcu;

float from_bits(std::uint32_t b) {
  float f;
  std::memcpy(&f, &b, sizeof f);
  return f;
}

void add_det_math(Fnv1a& h, float x) {
  h.add_float(det::exp(x));
  h.add_float(det::expm1(x));
  h.add_float(det::log(x));
  h.add_float(det::tanh(x));
  float s, c;
  det::sincos_turns(x, &s, &c);
  h.add_float(s);
  h.add_float(c);
}

constexpr int kCap = 16;
constexpr int kSamples = 20;

Scene<kCap> linear_scene(int n) { return test::make_linear_scene<kCap>(n); }

// Static: a Prediction<16, 20> is ~32 KiB, too much for a small firmware stack.
Prediction<kCap, kSamples> g_prediction;

}  // namespace

std::uint32_t det_math_digest() {
  Fnv1a h;
  constexpr std::uint32_t kStride = 4093;  // prime: every significand residue class is visited
  for (std::uint64_t bits = 0; bits <= 0xffffffffu; bits += kStride)
    add_det_math(h, from_bits(static_cast<std::uint32_t>(bits)));
  const std::uint32_t specials[] = {0x00000000u, 0x80000000u, 0x00000001u, 0x80000001u, 0x007fffffu, 0x00800000u,
                                    0x7f7fffffu, 0xff7fffffu, 0x7f800000u, 0xff800000u, 0x7fc00000u, 0x3f800000u,
                                    0x42b17218u, 0x42b17217u, 0xc2cff1b5u, 0xc2ce8ed0u, 0x3e800000u, 0x3f000000u};
  for (const std::uint32_t b : specials) add_det_math(h, from_bits(b));
  return h.value();
}

std::uint32_t sampling_digest() {
  const Scene<kCap> scene = linear_scene(2);
  float log_sigma[kPredLen];
  for (float& v : log_sigma) v = -1.0f;
  Prediction<kCap, kSamples>& p = g_prediction;
  p = Prediction<kCap, kSamples>{};
  if (ConstantVelocity(log_sigma).predict(scene, p) != Status::kOk) return 0;
  for (int t = 0; t < kPredLen; ++t) {
    for (int i = 0; i < 2; ++i) p.head[t][i].rho_raw = 0.3f;
  }
  if (sample_futures(scene, p, kSamples, SampleKey{2026, 1}) != Status::kOk) return 0;
  Fnv1a h;
  for (int k = 0; k < kSamples; ++k) {
    for (int i = 0; i < 2; ++i) {
      for (int t = 0; t < kPredLen; ++t) {
        h.add_float(p.samples[k][i][t].x);
        h.add_float(p.samples[k][i][t].y);
      }
    }
  }
  return h.value();
}

std::uint32_t validation_digest() {
  Fnv1a h;
  auto add = [&h](const Scene<kCap>& s) { h.add_u32(static_cast<std::uint32_t>(validate_scene(s))); };
  Scene<kCap> s = linear_scene(3);
  add(s);  // kOk
  s.num_agents = 0;
  add(s);
  s.num_agents = kCap + 1;
  add(s);
  s = linear_scene(3);
  s.positions[1][4].x = from_bits(0x7fc00000u);
  add(s);
  s = linear_scene(3);
  s.positions[2][0].y = from_bits(0xff800000u);
  add(s);
  s = linear_scene(3);
  s.positions[0][7].x = 1e9f;
  add(s);
  s = linear_scene(3);
  s.observed_mask[1] = static_cast<std::uint8_t>(s.observed_mask[1] & ~(1u << 3));
  add(s);
  s = linear_scene(3);
  s.agent_ids[2] = s.agent_ids[0];
  add(s);
  s = linear_scene(3);
  s.class_ids[1] = 77;
  add(s);
  return h.value();
}

std::uint32_t goal_math_digest() {
  test::CaseRng rng(2026u);
  Fnv1a h;
  // Soft-DTW divergences between pseudo-random walks of every length pair (1..20) x (1..20 step 3),
  // at the released gamma and a small one.
  static Point a[goals::kMaxSequence], b[goals::kMaxSequence];
  float steps[4 * goals::kMaxSequence];
  rng.fill(steps, 4 * goals::kMaxSequence, 0);
  for (int t = 0; t < goals::kMaxSequence; ++t) {
    a[t] = Point{t == 0 ? steps[0] : a[t - 1].x + 0.5f * steps[4 * t],
                 t == 0 ? steps[1] : a[t - 1].y + 0.5f * steps[4 * t + 1]};
    b[t] = Point{t == 0 ? steps[2] : b[t - 1].x + 0.5f * steps[4 * t + 2],
                 t == 0 ? steps[3] : b[t - 1].y + 0.5f * steps[4 * t + 3]};
  }
  for (int la = 1; la <= goals::kMaxSequence; ++la) {
    for (int lb = 1; lb <= goals::kMaxSequence; lb += 3) {
      const float gammas[] = {2.0f, 0.25f};
      for (float gamma : gammas) {
        float value = 0.0f;
        if (goals::soft_dtw_divergence(a, la, b, lb, gamma, &value) != Status::kOk) return 0;
        h.add_float(value);
      }
    }
  }
  // k-means: 20 centres of kMaxPoints pseudo-random points, centres and assignment.
  static Point points[goals::kMaxPoints], centres[20];
  static int owner[goals::kMaxPoints];
  float xy[2 * goals::kMaxPoints];
  rng.fill(xy, 2 * goals::kMaxPoints, 0);
  for (int i = 0; i < goals::kMaxPoints; ++i) points[i] = Point{4.0f * xy[2 * i], 4.0f * xy[2 * i + 1]};
  if (goals::kmeans(points, goals::kMaxPoints, goals::KMeansOptions{}, centres, owner) != Status::kOk) return 0;
  for (const Point& c : centres) {
    h.add_float(c.x);
    h.add_float(c.y);
  }
  for (int o : owner) h.add_u32(static_cast<std::uint32_t>(o));
  return h.value();
}

const Check* all_checks(int* count) {
  static const Check kChecks[] = {
      {"det_math", det_math_digest, kDetMathDigest},
      {"sampling", sampling_digest, kSamplingDigest},
      {"validation", validation_digest, kValidationDigest},
      {"fast_kernels", fast_kernels_digest, kFastKernelsDigest},
      {"fast_kernels_subnormal", fast_kernels_subnormal_digest, kFastKernelsSubnormalDigest},
      {"fast_kernels_subnormal_outputs", fast_kernels_subnormal_outputs_digest, kFastKernelsSubnormalOutputsDigest},
      {"fast_elementwise", fast_elementwise_digest, kFastElementwiseDigest},
      {"entry_guards", entry_guards_digest, kEntryGuardsDigest},
      {"goal_math", goal_math_digest, kGoalMathDigest},
#define TRAJMICRO_TARGET_MODEL(ns, label, digest) {label, ns##_digest, digest},
#include "target_models.inc"
#undef TRAJMICRO_TARGET_MODEL
  };
  *count = static_cast<int>(sizeof kChecks / sizeof kChecks[0]);
  return kChecks;
}

}  // namespace trajmicro::target

// Bit-exactness checks that run unchanged on every target: the host test suite (GoogleTest, all
// host and Linux cross presets) and the bare-metal Cortex-M runner (semihosting). Each check folds
// the exact bits of what it computes into a 32-bit FNV-1a digest and compares it with the value
// committed here; "the same bits on every target" means every target reproduces these digests.
//
// Firmware-safe: C++17, no heap, no exceptions, no I/O (callers print).
#pragma once

#include <cstdint>

namespace trajmicro::target {

struct Check {
  const char* name;
  std::uint32_t (*digest)();
  std::uint32_t expected;
};

// Deterministic math (exp, expm1, log, tanh, sincos_turns) over every 4093rd float bit pattern
// plus the special values. Any NaN counts as one canonical NaN: NaN payloads and signs legitimately
// differ between FPUs (x86 makes negative default NaNs, Arm positive ones).
std::uint32_t det_math_digest();
// 20 samples of a 2-agent constant-velocity scene with spread and correlation (sampler + Philox).
std::uint32_t sampling_digest();
// The Status of every bad-input class of validate_scene (DESIGN "bad input"), in a fixed order.
std::uint32_t validation_digest();
// Goal retrieval's soft-DTW divergences and k-means (core/goals.hpp) on pseudo-random walks and
// points.
std::uint32_t goal_math_digest();

// All checks, in a fixed order; `count` receives their number.
const Check* all_checks(int* count);

}  // namespace trajmicro::target

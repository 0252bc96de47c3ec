// det::exp's constants, shared by det_math.cpp and the Helium exponential (helium/exp.cpp) so the
// two evaluate the same numbers. Data only, no inline float code: a Helium file may include it.
#pragma once

namespace trajmicro::det::exp_constants {

// Cody-Waite split of ln 2: kLn2Hi has 15 significant bits, so k * kLn2Hi is exact for |k| < 2^9.
inline constexpr float kLn2Hi = 0.693145751953125f;      // 0x3f317200
inline constexpr float kLn2Lo = 1.428606765330187e-06f;  // ln 2 - kLn2Hi
inline constexpr float kLog2e = 1.44269502162933349609375f;

// e^r for |r| <= ln2/2 + small by Taylor to degree 7 (truncation < 6e-9 relative), in Horner's
// order: p = kTaylor[0], then p = p * r + kTaylor[k] for k = 1 .. 7.
inline constexpr int kTaylorTerms = 8;
inline constexpr float kTaylor[kTaylorTerms] = {1.0f / 5040.0f, 1.0f / 720.0f, 1.0f / 120.0f, 1.0f / 24.0f,
                                                1.0f / 6.0f,    0.5f,          1.0f,          1.0f};

}  // namespace trajmicro::det::exp_constants

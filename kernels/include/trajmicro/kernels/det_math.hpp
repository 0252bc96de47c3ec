// Deterministic float32 math: the project's own transcendentals, so the forward pass and the
// sampler give the same bits on every target and never call libm.
//
// Every function uses only IEEE-754 float additions, multiplications, divisions and bit
// manipulation, evaluated in a fixed order (the project builds with -ffp-contract=off, and all
// targets evaluate float in float: FLT_EVAL_METHOD == 0). Accuracy against a long-double oracle,
// measured over dense grids by tests/kernels/det_math_test.cpp, is stated per function (ulp of
// the correctly rounded result); special values (+-0, +-Inf, NaN, subnormals) are tested there.
#pragma once

namespace trajmicro::det {

// e^x. NaN -> NaN, +Inf -> +Inf, -Inf -> +0, overflow -> +Inf, underflow -> 0 or a subnormal.
float exp(float x);
// y[i] = exp(x[i]) for i < count, bit for bit: 4 or 8 lanes at a time where the target has float
// SIMD (the lanes run exp's own operations). x == y is allowed.
void exp_n(const float* x, float* y, int count);
// e^x - 1, accurate near 0 (relative error bound holds for tiny x).
float expm1(float x);
// Natural logarithm. x < 0 or NaN -> NaN, +-0 -> -Inf, +Inf -> +Inf; subnormal x handled.
float log(float x);
// y[i] = log(x[i]) for i < count, bit for bit, with exp_n's lanes (positive normal lanes run log's
// own operations; a vector holding any other value goes lane by lane). x == y is allowed.
void log_n(const float* x, float* y, int count);
// Logistic sigmoid 1 / (1 + e^-x). NaN -> NaN, +Inf -> 1, -Inf -> +0; x < -88.72 -> +0 (e^-x
// overflows; the true value is below 2^-128, deep in the subnormals).
float sigmoid(float x);
// Hyperbolic tangent; odd, |result| <= 1. NaN -> NaN, +-Inf -> +-1.
float tanh(float x);
// The error function (GELU's erf). Odd; NaN -> NaN, +-Inf -> +-1; |x| >= 4 -> +-1.
float erf(float x);
// y[i] = erf(x[i]) for i < count, bit for bit, with exp_n's lanes (a vector holding a NaN goes lane
// by lane). x == y is allowed.
void erf_n(const float* x, float* y, int count);
// Arc cosine in [0, pi]. |x| > 1 or NaN -> NaN.
float acos(float x);
// sin(2 pi t) and cos(2 pi t) for t in turns (any finite t; t - round(t) is exact in float, so
// large t loses nothing beyond its own resolution). NaN or Inf t -> NaN in both outputs.
void sincos_turns(float t, float* sin_out, float* cos_out);

}  // namespace trajmicro::det

// Deterministic float32 transcendentals. Polynomials are truncated Taylor series evaluated with
// Horner's rule after an exact (or single-rounding) range reduction; the truncation error of each
// is far below one ulp on its reduced range, so the error is rounding in the evaluation only.
#include "trajmicro/kernels/det_math.hpp"

#include <cstdint>

#include "exp_constants.hpp"
#include "simd.hpp"
#if defined(TRAJMICRO_HELIUM)
#include "helium/helium.hpp"
#endif
#if defined(TRAJMICRO_16_LANES) && defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace trajmicro::det {
namespace {

std::uint32_t bits_of(float v) {
  std::uint32_t b;
  __builtin_memcpy(&b, &v, sizeof b);
  return b;
}
float float_of(std::uint32_t b) {
  float v;
  __builtin_memcpy(&v, &b, sizeof v);
  return v;
}
bool is_nan(float v) { return (bits_of(v) & 0x7fffffffu) > 0x7f800000u; }
float quiet_nan() { return float_of(0x7fc00000u); }
float infinity() { return float_of(0x7f800000u); }
// 2^k for k in [-126, 127], built from the exponent field (exact).
float pow2(int k) { return float_of(static_cast<std::uint32_t>(k + 127) << 23); }

// Round to nearest integer value (ties to even), valid only for |v| < 2^22, without libm: adding and
// subtracting 1.5 * 2^23 pushes the fraction out of the significand in round-to-nearest mode.
float round_small(float v) {
  const float shifter = 12582912.0f;  // 1.5 * 2^23
  return (v + shifter) - shifter;
}

using exp_constants::kLn2Hi;  // Cody-Waite split of ln 2 (exp_constants.hpp)
using exp_constants::kLn2Lo;
using exp_constants::kLog2e;
constexpr float kSqrt2 = 1.41421353816986083984375f;  // sqrt(2) rounded down: log's halving threshold
constexpr float kFltMin = 1.17549435e-38f;            // the least normal float
constexpr float kFltMax = 3.40282347e38f;

// exp_n runs exp's common path on the kernels' float vectors (simd.hpp), 8 lanes when the build
// enables AVX2 (x86-64-v3), else 4 (SSE2, NEON, or plain scalar code on Cortex-M).
using kernels::simd::kLanes;
using kernels::simd::VF;
using kernels::simd::VFi;
template <typename T>
T constant(float c) {
  T v;
  for (int l = 0; l < static_cast<int>(sizeof(T) / sizeof(float)); ++l) v[l] = c;
  return v;
}
template <>
float constant<float>(float c) {
  return c;
}

#if defined(TRAJMICRO_FLOAT_SIMD)
#define TRAJMICRO_EXP_INLINE __attribute__((always_inline)) inline  // two chains interleave in exp_n
#else
#define TRAJMICRO_EXP_INLINE  // a vector is scalar registers: one copy of the code
#endif

// p * r + c, the product rounded and then the sum: for a float one multiply-accumulate into c
// (simd::add_product, VMLA where the build has it; c + p * r has the bits of p * r + c, addition
// being commutative), for a vector the two operations.
template <typename T>
TRAJMICRO_EXP_INLINE T times_plus(T p, T r, float c) {
  return p * r + constant<T>(c);
}
template <>
TRAJMICRO_EXP_INLINE float times_plus<float>(float p, float r, float c) {
  return kernels::simd::add_product(c, p, r);
}

// e^r for |r| <= ln2/2 + small: Taylor to degree 7 (exp_constants.hpp). One source for the scalar
// and the vector exp, so both evaluate the same operations in the same order.
template <typename T>
TRAJMICRO_EXP_INLINE T exp_reduced(T r) {
  using exp_constants::kTaylor;
  T p = constant<T>(kTaylor[0]);
  for (int k = 1; k < exp_constants::kTaylorTerms; ++k) p = times_plus(p, r, kTaylor[k]);
  return p;
}

// log(1 + f) for 1 + f in [sqrt(2)/2, sqrt(2)]: 2 atanh(s), s = f / (2 + f), |s| <= 0.1716, as
// 2s (1 + s^2/3 + s^4/5 + ...) to degree 12 (truncation < 3e-10). One source for log and log_n.
template <typename T>
TRAJMICRO_EXP_INLINE T log_reduced(T f) {
  const T s = f / (constant<T>(2.0f) + f);
  const T s2 = s * s;
  T p = constant<T>(1.0f / 13.0f);
  p = p * s2 + constant<T>(1.0f / 11.0f);
  p = p * s2 + constant<T>(1.0f / 9.0f);
  p = p * s2 + constant<T>(1.0f / 7.0f);
  p = p * s2 + constant<T>(1.0f / 5.0f);
  p = p * s2 + constant<T>(1.0f / 3.0f);
  const T two_s = s + s;
  return two_s + (two_s * s2) * p;
}

// exp on lanes that all lie in [-87, 88], where exp's result is normal (k in [-126, 127]) and
// none of its special cases applies: exp's operations lane by lane (a comparison's all-ones lanes
// select +0.5, the int conversion truncates like static_cast<int>, 2^k is built from its bits).
TRAJMICRO_EXP_INLINE VF exp_normal_range(VF x) {
  const VF kf = x * constant<VF>(kLog2e);
  const VFi positive = kf >= constant<VF>(0.0f);
  const VF rounding = kernels::simd::select(positive, constant<VF>(0.5f), constant<VF>(-0.5f));
  const VFi k = __builtin_convertvector(kf + rounding, VFi);
  const VF kk = __builtin_convertvector(k, VF);
  const VF r = (x - kk * constant<VF>(kLn2Hi)) - kk * constant<VF>(kLn2Lo);
  const VFi scale_bits = (k + 127) << 23;
  VF scale;
  __builtin_memcpy(&scale, &scale_bits, sizeof scale);
  return exp_reduced(r) * scale;
}

// sin(x), cos(x) for |x| <= pi/4: Taylor to degree 9 / 10 (truncation < 2e-9 relative).
float sin_reduced(float x) {
  const float x2 = x * x;
  float p = 1.0f / 362880.0f;
  p = p * x2 - 1.0f / 5040.0f;
  p = p * x2 + 1.0f / 120.0f;
  p = p * x2 - 1.0f / 6.0f;
  return x + (x * x2) * p;
}
float cos_reduced(float x) {
  const float x2 = x * x;
  float p = -1.0f / 3628800.0f;
  p = p * x2 + 1.0f / 40320.0f;
  p = p * x2 - 1.0f / 720.0f;
  p = p * x2 + 1.0f / 24.0f;
  p = p * x2 - 0.5f;
  return 1.0f + x2 * p;
}

}  // namespace

float exp(float x) {
  if (is_nan(x)) return x;
  if (x > 88.72283935546875f) return infinity();  // above ln(FLT_MAX) rounded up
  if (x < -103.97208404541015625f) return 0.0f;   // e^x < 2^-150: rounds to +0
  const float kf = x * kLog2e;
  const int k = static_cast<int>(kf + (kf >= 0.0f ? 0.5f : -0.5f));
  const float kk = static_cast<float>(k);
  const float r = kernels::simd::subtract_product(kernels::simd::subtract_product(x, kk, kLn2Hi), kk, kLn2Lo);
  float p = exp_reduced(r);
  if (k > 127) return (p * pow2(127)) * pow2(k - 127);
  if (k < -126) {
    // Scale in two steps so only the last multiply rounds (into the subnormal range).
    p = p * pow2(k + 100);
    return p * pow2(-100);
  }
  return p * pow2(k);
}

namespace {

// Whether every lane of a comparison result is true (all-ones): folded with shuffles on SIMD
// targets (a lane-by-lane loop became eight extracts), lane by lane where a vector is scalars.
inline bool all_lanes(VFi m) {
#if defined(TRAJMICRO_16_LANES)
  const VFi h = m & __builtin_shufflevector(m, m, 8, 9, 10, 11, 12, 13, 14, 15, 0, 1, 2, 3, 4, 5, 6, 7);
  const VFi a = h & __builtin_shufflevector(h, h, 4, 5, 6, 7, 0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2, 3);
  const VFi b = a & __builtin_shufflevector(a, a, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1);
  return (b & __builtin_shufflevector(b, b, 1, 0, 3, 2, 1, 0, 3, 2, 1, 0, 3, 2, 1, 0, 3, 2))[0] != 0;
#elif defined(__AVX2__)
  const VFi a = m & __builtin_shufflevector(m, m, 4, 5, 6, 7, 0, 1, 2, 3);
  const VFi b = a & __builtin_shufflevector(a, a, 2, 3, 0, 1, 2, 3, 0, 1);
  return (b & __builtin_shufflevector(b, b, 1, 0, 3, 2, 1, 0, 3, 2))[0] != 0;
#elif defined(TRAJMICRO_FLOAT_SIMD)
  const VFi b = m & __builtin_shufflevector(m, m, 2, 3, 0, 1);
  return (b & __builtin_shufflevector(b, b, 1, 0, 3, 2))[0] != 0;
#else
  int all = -1;
  for (int l = 0; l < kLanes; ++l) all &= m[l];
  return all != 0;
#endif
}

// Lanes whose exp takes the common path (false for NaN).
inline VFi in_normal_range(VF v) { return (v >= constant<VF>(-87.0f)) & (v <= constant<VF>(88.0f)); }

// exp of one vector at x + i into y + i: the vector path, or exp lane by lane when any lane leaves
// the common range.
inline void exp_vector(const float* x, float* y, int i) {
  VF v;
  __builtin_memcpy(&v, x + i, sizeof v);
  if (all_lanes(in_normal_range(v))) {
    const VF e = exp_normal_range(v);
    __builtin_memcpy(y + i, &e, sizeof e);
  } else {
    for (int l = 0; l < kLanes; ++l) y[i + l] = exp(x[i + l]);
  }
}

}  // namespace

#if !defined(TRAJMICRO_FLOAT_SIMD) && !defined(TRAJMICRO_HELIUM)
namespace {
// exp's common path for x in [-87, 88] (k in [-126, 127]: exp's last return), without its special
// cases: the operations of exp, in its order, so the same bits.
inline float exp_in_normal_range(float x) {
  const float kf = x * kLog2e;
  const int k = static_cast<int>(kf + (kf >= 0.0f ? 0.5f : -0.5f));
  const float kk = static_cast<float>(k);
  const float r = kernels::simd::subtract_product(kernels::simd::subtract_product(x, kk, kLn2Hi), kk, kLn2Lo);
  return exp_reduced(r) * pow2(k);
}
}  // namespace
#endif

// With SIMD two vectors per round where both are in range (two independent polynomial chains),
// then one at a time. Without (Cortex-M), value by value: a 4-lane vector there is four scalars,
// and its range test and rounding select would move every lane through the integer registers.
// With Helium (Cortex-M55) four lanes of Helium code, each block checked for a flush (helium/exp.cpp).
void exp_n(const float* x, float* y, int count) {
#if defined(TRAJMICRO_HELIUM)
  kernels::helium::exp_n(x, y, count);  // four lanes, each block checked for a flush
#else
  int i = 0;
#if !defined(TRAJMICRO_FLOAT_SIMD)
  for (; i < count; ++i) {
    const float v = x[i];
    y[i] = v >= -87.0f && v <= 88.0f ? exp_in_normal_range(v) : exp(v);
  }
#else
  for (; i + 2 * kLanes <= count; i += 2 * kLanes) {
    VF v0, v1;
    __builtin_memcpy(&v0, x + i, sizeof v0);
    __builtin_memcpy(&v1, x + i + kLanes, sizeof v1);
    if (all_lanes(in_normal_range(v0) & in_normal_range(v1))) {
      const VF e0 = exp_normal_range(v0), e1 = exp_normal_range(v1);
      __builtin_memcpy(y + i, &e0, sizeof e0);
      __builtin_memcpy(y + i + kLanes, &e1, sizeof e1);
    } else {
      exp_vector(x, y, i);
      exp_vector(x, y, i + kLanes);
    }
  }
#endif
  for (; i + kLanes <= count; i += kLanes) exp_vector(x, y, i);
  for (; i < count; ++i) y[i] = exp(x[i]);
#endif
}

float expm1(float x) {
  if (is_nan(x)) return x;
  if (x == 0.0f) return x;  // keeps the sign of zero
  const float ax = x < 0.0f ? -x : x;
  if (ax < 1.0f) {
    // Taylor to degree 11 on |x| < 1 (truncation < 2e-9 relative); no cancellation near 0.
    float p = 1.0f / 39916800.0f;
    p = p * x + 1.0f / 3628800.0f;
    p = p * x + 1.0f / 362880.0f;
    p = p * x + 1.0f / 40320.0f;
    p = p * x + 1.0f / 5040.0f;
    p = p * x + 1.0f / 720.0f;
    p = p * x + 1.0f / 120.0f;
    p = p * x + 1.0f / 24.0f;
    p = p * x + 1.0f / 6.0f;
    p = p * x + 0.5f;
    return x + (x * x) * p;
  }
  if (x < -17.5f) return -1.0f;  // e^x < 2^-25: -1 + e^x rounds to -1
  return exp(x) - 1.0f;
}

float log(float x) {
  if (is_nan(x)) return x;
  if (x < 0.0f) return quiet_nan();
  if (x == 0.0f) return -infinity();
  if (x == infinity()) return x;
  int e = 0;
  if (x < kFltMin) {  // subnormal: normalise exactly by 2^23
    x = x * 8388608.0f;
    e = -23;
  }
  const std::uint32_t b = bits_of(x);
  e += static_cast<int>((b >> 23) & 0xffu) - 127;
  float m = float_of((b & 0x007fffffu) | 0x3f800000u);  // [1, 2)
  if (m > kSqrt2) {
    m = m * 0.5f;  // [sqrt(2)/2, sqrt(2)]
    e += 1;
  }
  const float log_m = log_reduced(m - 1.0f);  // m - 1 exact (Sterbenz)
  if (e == 0) return log_m;
  const float ef = static_cast<float>(e);
  return ef * kLn2Hi + (ef * kLn2Lo + log_m);
}

#if defined(TRAJMICRO_FLOAT_SIMD)
namespace {

// log on lanes that are all positive, normal and finite: log's operations lane by lane (its
// branches become selects; a true comparison lane is -1, so e - big adds the halving's 1).
TRAJMICRO_EXP_INLINE VF log_normal_range(VF x) {
  VFi b;
  __builtin_memcpy(&b, &x, sizeof b);
  VFi e = ((b >> 23) & 0xff) - 127;
  const VFi mantissa_bits = (b & 0x007fffff) | 0x3f800000;
  VF m;
  __builtin_memcpy(&m, &mantissa_bits, sizeof m);
  const VFi big = m > constant<VF>(kSqrt2);
  m = kernels::simd::select(big, m * constant<VF>(0.5f), m);
  e = e - big;
  const VF log_m = log_reduced(m - constant<VF>(1.0f));
  const VF ef = __builtin_convertvector(e, VF);
  const VF scaled = ef * constant<VF>(kLn2Hi) + (ef * constant<VF>(kLn2Lo) + log_m);
  return kernels::simd::select(e == 0, log_m, scaled);
}

// Lanes whose log takes the common path (false for NaN, zero, subnormals, negatives and +Inf).
inline VFi log_normal_lanes(VF v) { return (v >= constant<VF>(kFltMin)) & (v <= constant<VF>(kFltMax)); }

}  // namespace
#endif

void log_n(const float* x, float* y, int count) {
  int i = 0;
#if defined(TRAJMICRO_FLOAT_SIMD)
  for (; i + kLanes <= count; i += kLanes) {
    VF v;
    __builtin_memcpy(&v, x + i, sizeof v);
    if (all_lanes(log_normal_lanes(v))) {
      const VF l = log_normal_range(v);
      __builtin_memcpy(y + i, &l, sizeof l);
    } else {
      for (int l = 0; l < kLanes; ++l) y[i + l] = log(x[i + l]);
    }
  }
#endif
  for (; i < count; ++i) y[i] = log(x[i]);
}

float sigmoid(float x) {
  // e^-x overflows to +Inf for x < -88.7, and 1 / (1 + Inf) = +0: the right limit, no special case.
  return 1.0f / (1.0f + exp(-x));
}

float tanh(float x) {
  if (is_nan(x)) return x;
  const float ax = float_of(bits_of(x) & 0x7fffffffu);
  float t;
  if (ax > 9.0109f) {
    t = 1.0f;  // 1 - tanh(9.0109) < 2^-25
  } else {
    const float e = expm1(ax + ax);
    t = e / (e + 2.0f);
  }
  return (bits_of(x) >> 31) != 0u ? -t : t;  // sign bit, so tanh(-0) = -0
}

namespace {
#include "det_erf_tables.inc"

// asin(z) for |z| <= 1/2: z + z^3 sum_n a_n z^(2n - 2), a_n = (2n)! / (4^n (n!)^2 (2n + 1)), the
// Taylor series to n = 12 (the rest is below 2^-32 relative at z = 1/2).
float asin_reduced(float z) {
  const float z2 = z * z;
  float p = 676039.0f / 104857600.0f;
  p = p * z2 + 88179.0f / 12058624.0f;
  p = p * z2 + 46189.0f / 5505024.0f;
  p = p * z2 + 12155.0f / 1245184.0f;
  p = p * z2 + 6435.0f / 557056.0f;
  p = p * z2 + 143.0f / 10240.0f;
  p = p * z2 + 231.0f / 13312.0f;
  p = p * z2 + 63.0f / 2816.0f;
  p = p * z2 + 35.0f / 1152.0f;
  p = p * z2 + 5.0f / 112.0f;
  p = p * z2 + 3.0f / 40.0f;
  p = p * z2 + 1.0f / 6.0f;
  return z + (z * z2) * p;
}

// pi / 2 = kHalfPiHi + kHalfPiLo, kHalfPiHi the float nearest.
constexpr float kHalfPiHi = 1.57079637050628662109375f;
constexpr float kHalfPiLo = -4.37113900018624283e-08f;
}  // namespace

float erf(float x) {
  if (is_nan(x)) return x;
  const std::uint32_t sign = bits_of(x) & 0x80000000u;
  const float ax = float_of(bits_of(x) & 0x7fffffffu);
  float r;
  if (ax < kErfPieceStart) {
    // ax (c0 + x2 q(x2)) with c0 = kErfLeadHi + kErfLeadLo: the large product rounds once.
    const float x2 = ax * ax;
    float q = kErfTaylor[7];
    for (int n = 6; n >= 1; --n) q = q * x2 + kErfTaylor[n];
    r = ax * kErfLeadHi + ax * (kErfLeadLo + x2 * q);
  } else if (ax < 4.0f) {
    // ax - 1/4 and the offset from the piece centre are exact (both operands are multiples of
    // the smaller one's ulp and the result is no larger), so the piece is the exact floor.
    const int piece = static_cast<int>((ax - kErfPieceStart) * 4.0f);
    const float t = ax - (kErfPieceStart + (static_cast<float>(piece) + 0.5f) * kErfPieceWidth);
    const float* c = kErfPiece[piece];
    float p = c[9];
    for (int k = 8; k >= 0; --k) p = p * t + c[k];
    r = p;
  } else {
    r = 1.0f;  // 1 - erf(4) < 2^-26: rounds to 1 (and +Inf -> 1)
  }
  return float_of(bits_of(r) | sign);
}

namespace {

// kErfPiece by coefficient: row k holds coefficient k of the 15 pieces, then a copy of the last.
struct ErfByCoefficient {
  float c[10][16];
};
constexpr ErfByCoefficient erf_by_coefficient() {
  ErfByCoefficient t{};
  for (int k = 0; k < 10; ++k) {
    for (int p = 0; p < 16; ++p) t.c[k][p] = kErfPiece[p < kErfPieces ? p : kErfPieces - 1][k];
  }
  return t;
}
[[maybe_unused]] constexpr ErfByCoefficient kErfByCoefficient = erf_by_coefficient();

#if defined(TRAJMICRO_FLOAT_SIMD)
// erf on lanes that hold no NaN: erf's three ranges computed for every lane and selected; the
// piece's coefficients are gathered lane by lane (lanes outside the pieces read piece 0, unused).
TRAJMICRO_EXP_INLINE VF erf_lanes(VF x) {
  VFi b;
  __builtin_memcpy(&b, &x, sizeof b);
  const VFi sign = b & static_cast<int>(0x80000000u);
  const VFi abs_bits = b & 0x7fffffff;
  VF ax;
  __builtin_memcpy(&ax, &abs_bits, sizeof ax);
  const VF x2 = ax * ax;
  VF q = constant<VF>(kErfTaylor[7]);
  for (int n = 6; n >= 1; --n) q = q * x2 + constant<VF>(kErfTaylor[n]);
  const VF small = ax * constant<VF>(kErfLeadHi) + ax * (constant<VF>(kErfLeadLo) + x2 * q);
  const VFi in_small = ax < constant<VF>(kErfPieceStart);
  const VFi in_pieces = ~in_small & (ax < constant<VF>(4.0f));
  const VF piece_x = kernels::simd::select(in_pieces, ax, constant<VF>(kErfPieceStart));
  const VFi piece = __builtin_convertvector((piece_x - constant<VF>(kErfPieceStart)) * constant<VF>(4.0f), VFi);
  const VF t = piece_x - (constant<VF>(kErfPieceStart) +
                          (__builtin_convertvector(piece, VF) + constant<VF>(0.5f)) * constant<VF>(kErfPieceWidth));
#if defined(TRAJMICRO_16_LANES) && defined(__AVX512F__)
  // Each coefficient's 16 table entries are one 16-lane row: one vpermps picks every lane's piece
  // (gathered lane by lane it took 12.6% of UniEdge's forward, against 7.2% with AVX2's permutes).
  auto coefficient = [&piece](int k) {
    __m512 row;
    __builtin_memcpy(&row, kErfByCoefficient.c[k], sizeof row);
    // The masked form with every lane selected: GCC 12's plain _mm512_permutexvar_ps passes an
    // undefined vector that -Werror=maybe-uninitialized rejects.
    const __m512 picked = _mm512_mask_permutexvar_ps(row, 0xffff, reinterpret_cast<const __m512i&>(piece), row);
    VF v;
    __builtin_memcpy(&v, &picked, sizeof v);
    return v;
  };
#elif defined(TRAJMICRO_AVX2_LANES) && !defined(TRAJMICRO_16_LANES)
  // Each coefficient's 16 table entries are two 8-lane rows; vpermps picks a lane's piece from each
  // (by its low three bits) and the piece's high bit chooses between them.
  const VFi high = piece > 7;
  auto coefficient = [&piece, &high](int k) {
    VF lo, hi;
    __builtin_memcpy(&lo, kErfByCoefficient.c[k], sizeof lo);
    __builtin_memcpy(&hi, kErfByCoefficient.c[k] + 8, sizeof hi);
    return kernels::simd::select(high, __builtin_ia32_permvarsf256(hi, piece), __builtin_ia32_permvarsf256(lo, piece));
  };
#else
  int pieces[kLanes];
  __builtin_memcpy(pieces, &piece, sizeof pieces);
  auto coefficient = [&pieces](int k) {
    float lanes[kLanes];
    for (int l = 0; l < kLanes; ++l) lanes[l] = kErfPiece[pieces[l]][k];
    VF v;
    __builtin_memcpy(&v, lanes, sizeof v);
    return v;
  };
#endif
  VF p = coefficient(9);
  for (int k = 8; k >= 0; --k) p = p * t + coefficient(k);
  const VF r = kernels::simd::select(in_small, small, kernels::simd::select(in_pieces, p, constant<VF>(1.0f)));
  VFi r_bits;
  __builtin_memcpy(&r_bits, &r, sizeof r_bits);
  r_bits = r_bits | sign;
  VF out;
  __builtin_memcpy(&out, &r_bits, sizeof out);
  return out;
}
#endif

}  // namespace

// Two vectors per round where neither holds a NaN (two independent chains), then one at a time.
void erf_n(const float* x, float* y, int count) {
  int i = 0;
#if defined(TRAJMICRO_FLOAT_SIMD)
  for (; i + 2 * kLanes <= count; i += 2 * kLanes) {
    VF v0, v1;
    __builtin_memcpy(&v0, x + i, sizeof v0);
    __builtin_memcpy(&v1, x + i + kLanes, sizeof v1);
    if (!all_lanes((v0 == v0) & (v1 == v1))) break;  // the loop below takes them lane by lane
    const VF e0 = erf_lanes(v0), e1 = erf_lanes(v1);
    __builtin_memcpy(y + i, &e0, sizeof e0);
    __builtin_memcpy(y + i + kLanes, &e1, sizeof e1);
  }
  for (; i + kLanes <= count; i += kLanes) {
    VF v;
    __builtin_memcpy(&v, x + i, sizeof v);
    if (all_lanes(v == v)) {
      const VF e = erf_lanes(v);
      __builtin_memcpy(y + i, &e, sizeof e);
    } else {
      for (int l = 0; l < kLanes; ++l) y[i + l] = erf(x[i + l]);
    }
  }
#endif
  for (; i < count; ++i) y[i] = erf(x[i]);
}

float acos(float x) {
  if (is_nan(x)) return x;
  const float ax = float_of(bits_of(x) & 0x7fffffffu);
  if (ax > 1.0f) return quiet_nan();
  if (ax <= 0.5f) return kHalfPiHi - (asin_reduced(x) - kHalfPiLo);
  // 1 -+ x is exact here (Sterbenz), the halving too; acos(x) = 2 asin(sqrt((1 - x) / 2)) and
  // acos(-x) = pi - acos(x).
  const float z = __builtin_sqrtf((1.0f - ax) * 0.5f);
  const float half = asin_reduced(z);
  if (x > 0.0f) return half + half;
  return 2.0f * (kHalfPiHi - (half - kHalfPiLo));
}

void sincos_turns(float t, float* sin_out, float* cos_out) {
  if ((bits_of(t) & 0x7f800000u) == 0x7f800000u) {  // NaN or Inf
    *sin_out = quiet_nan();
    *cos_out = quiet_nan();
    return;
  }
  const float at = t < 0.0f ? -t : t;
  // r = t - round(t) in [-1/2, 1/2], exact. Floats of magnitude >= 2^23 are integers; those in
  // [2^22, 2^23) are integers or halves (lowest significand bit set <=> a half).
  float r;
  if (at >= 8388608.0f) {
    r = 0.0f;
  } else if (at >= 4194304.0f) {
    r = (bits_of(t) & 1u) ? (t < 0.0f ? -0.5f : 0.5f) : 0.0f;
  } else {
    r = t - round_small(t);
  }
  const float q = round_small(r * 4.0f);  // quadrant in {-2, ..., 2}
  const float f = r - q * 0.25f;          // exact, |f| <= 1/8
  const float x = f * 6.28318548202514648438f;
  const float s = sin_reduced(x);
  const float c = cos_reduced(x);
  const int quadrant = static_cast<int>(q) & 3;
  switch (quadrant) {
    case 0:
      *sin_out = s;
      *cos_out = c;
      break;
    case 1:
      *sin_out = c;
      *cos_out = -s;
      break;
    case 2:
      *sin_out = -s;
      *cos_out = -c;
      break;
    default:
      *sin_out = -c;
      *cos_out = s;
      break;
  }
}

}  // namespace trajmicro::det

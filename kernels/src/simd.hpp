// Float vectors for the hand-tuned kernels and the vector exp (private to kernels/src).
//
// GCC/Clang vector extensions: element-wise IEEE operations, so a lane computes exactly what the
// scalar code computes. V4 has 4 lanes (SSE2 on x86-64, NEON on Arm, plain scalar code where the
// target has no float SIMD: Cortex-M4F/M7); VF is the widest vector the build enables: 16 lanes
// when AVX-512 is on (x86-64-v4 builds), 8 when AVX2 is (x86-64-v3), else V4; VFi is the int vector
// of VF's width (comparison results). Lane count never changes a result, only how many independent
// outputs run side by side.
#pragma once

#include "trajmicro/kernels/reference.hpp"

// Without float SIMD (Cortex-M4F/M7) a vector is four scalar registers, and blocks sized for
// vector registers spill: there some kernels keep scalar-friendly loop nests (TRAJMICRO_FLOAT_SIMD
// unset; chosen by bench/target's instruction counts). TRAJMICRO_SCALAR_BLOCKS builds those
// scalar-target paths, with 4-lane vectors, on any machine: the host tests check them there too
// (kernels/CMakeLists.txt, library trajmicro_kernels_scalar_blocks).
#if (defined(__SSE2__) || defined(__ARM_NEON)) && !defined(TRAJMICRO_SCALAR_BLOCKS)
#define TRAJMICRO_FLOAT_SIMD 1
#endif
#if defined(__AVX2__) && !defined(TRAJMICRO_SCALAR_BLOCKS)
#define TRAJMICRO_AVX2_LANES 1
#endif
// 16 lanes: with AVX-512, or on any SIMD machine when the build asks for them
// (-DTRAJMICRO_KERNEL_LANES=16, kernels/CMakeLists.txt: the compiler splits each vector operation in
// two or four), which checks the 16-lane code's bits on a machine without AVX-512. Only vector
// extensions, no AVX-512 intrinsic: both builds compile the same source.
#if (defined(__AVX512F__) || (defined(TRAJMICRO_KERNEL_LANES) && TRAJMICRO_KERNEL_LANES == 16)) && \
    defined(TRAJMICRO_FLOAT_SIMD)
#define TRAJMICRO_16_LANES 1
#endif
// The instruction set the blocks are written for, the `__isa` of the variant names.
#if defined(TRAJMICRO_16_LANES) && defined(__AVX512F__)
#define TRAJMICRO_VARIANT_ISA "avx512"
#elif defined(TRAJMICRO_16_LANES)
#define TRAJMICRO_VARIANT_ISA "lanes16"
#elif defined(TRAJMICRO_AVX2_LANES)
#define TRAJMICRO_VARIANT_ISA "avx2"
#elif defined(TRAJMICRO_HELIUM)
#define TRAJMICRO_VARIANT_ISA "helium"
#elif defined(TRAJMICRO_VMLA)
#define TRAJMICRO_VARIANT_ISA "vmla"
#elif defined(TRAJMICRO_FLOAT_SIMD) && defined(__SSE2__)
#define TRAJMICRO_VARIANT_ISA "sse2"
#elif defined(TRAJMICRO_FLOAT_SIMD)
#define TRAJMICRO_VARIANT_ISA "neon"
#else
#define TRAJMICRO_VARIANT_ISA "scalar"
#endif

namespace trajmicro::kernels::simd {

typedef float V4 __attribute__((vector_size(16)));
#if defined(TRAJMICRO_AVX2_LANES) || defined(TRAJMICRO_16_LANES)
typedef float V8 __attribute__((vector_size(32)));
#endif
#if defined(TRAJMICRO_16_LANES)
typedef float V16 __attribute__((vector_size(64)));
typedef V16 VF;
typedef int VFi __attribute__((vector_size(64)));
#elif defined(TRAJMICRO_AVX2_LANES)
typedef V8 VF;
typedef int VFi __attribute__((vector_size(32)));
#else
typedef V4 VF;
typedef int VFi __attribute__((vector_size(16)));
#endif
inline constexpr int kLanes = static_cast<int>(sizeof(VF) / sizeof(float));
// The register file the blocks are sized for (AVX-512's 32 are not used: its blocks were tuned for
// 16).
#if defined(__aarch64__)
inline constexpr int kVectorRegisters = 32;
#else
inline constexpr int kVectorRegisters = 16;
#endif

using ref::prelu;

// v[0..8) = p[0..8): one VLDM on Armv7-M and Armv8-M Mainline with an FPU (GCC loads consecutive
// floats with one VLDR each), plain loads elsewhere. The asm pins v to s16 onward, the registers
// VLDM fills.
#if (defined(__ARM_ARCH_7EM__) || defined(__ARM_ARCH_8M_MAIN__)) && defined(__ARM_FP) && \
    !defined(TRAJMICRO_SCALAR_BLOCKS)
#define TRAJMICRO_VLDM 1
#endif
inline void load8(const float* __restrict p, float (&v)[8]) {
#if defined(TRAJMICRO_VLDM)
  register float v0 __asm__("s16"), v1 __asm__("s17"), v2 __asm__("s18"), v3 __asm__("s19");
  register float v4 __asm__("s20"), v5 __asm__("s21"), v6 __asm__("s22"), v7 __asm__("s23");
  __asm__("vldmia %8, {s16-s23}"
          : "=t"(v0), "=t"(v1), "=t"(v2), "=t"(v3), "=t"(v4), "=t"(v5), "=t"(v6), "=t"(v7)
          : "r"(p), "m"(*reinterpret_cast<const float(*)[8]>(p)));
  v[0] = v0, v[1] = v1, v[2] = v2, v[3] = v3, v[4] = v4, v[5] = v5, v[6] = v6, v[7] = v7;
#else
  for (int i = 0; i < 8; ++i) v[i] = p[i];
#endif
}
// acc + a * b, the product rounded and then the sum, as the reference's `acc += a * b`. With
// TRAJMICRO_VMLA (toolchains/cortex-m7.cmake) one VMLA.F32: the Armv7-M architecture manual
// defines it as FPMul then FPAdd(acc, product), each rounded (not fused), so it gives the same bits
// as the pair; GCC never emits it for `acc + a * b` itself. Not on Cortex-M4, where it holds the FPU
// 3 cycles against 1 + 1 for VMUL and VADD (docs/firmware.md, "Multiply-accumulate").
inline float add_product(float acc, float a, float b) {
#if defined(TRAJMICRO_VMLA)
  __asm__("vmla.f32 %0, %1, %2" : "+t"(acc) : "t"(a), "t"(b));
  return acc;
#else
  return acc + a * b;
#endif
}
// acc - a * b likewise: VMLS.F32 is FPAdd(acc, FPNeg(FPMul(a, b))), each rounded, and a - b is
// a + (-b) in IEEE 754, so the bits of the reference's `acc - a * b`.
inline float subtract_product(float acc, float a, float b) {
#if defined(TRAJMICRO_VMLA)
  __asm__("vmls.f32 %0, %1, %2" : "+t"(acc) : "t"(a), "t"(b));
  return acc;
#else
  return acc - a * b;
#endif
}
inline int max_int(int a, int b) { return a > b ? a : b; }
inline int min_int(int a, int b) { return a < b ? a : b; }

// rows[t] = base + (first + min(t, count - 1)) * stride: a block's kRows rows from row first, those
// past the last of its count repeating it (their results are computed, never stored).
template <int kRows>
inline void block_rows(const float* base, int first, int count, int stride, const float* (&rows)[kRows]) {
  for (int t = 0; t < kRows; ++t) rows[t] = base + (first + min_int(t, count - 1)) * stride;
}

template <typename V>
inline V load(const float* p) {
  V v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
template <typename V>
inline void store(float* p, V v) {
  __builtin_memcpy(p, &v, sizeof v);
}
// All lanes = s (a broadcast).
template <typename V>
inline V splat(float s);
template <>
inline V4 splat<V4>(float s) {
  return V4{s, s, s, s};
}
#if defined(TRAJMICRO_AVX2_LANES) || defined(TRAJMICRO_16_LANES)
template <>
inline V8 splat<V8>(float s) {
  return V8{s, s, s, s, s, s, s, s};
}
#endif
#if defined(TRAJMICRO_16_LANES)
template <>
inline V16 splat<V16>(float s) {
  return V16{s, s, s, s, s, s, s, s, s, s, s, s, s, s, s, s};
}
#endif
// Lane-wise mask ? a : b for a comparison result (all-ones or all-zero lanes): exact, bitwise.
template <typename V, typename Mask>
inline V select(Mask mask, V a, V b) {
  Mask ai, bi;
  __builtin_memcpy(&ai, &a, sizeof a);
  __builtin_memcpy(&bi, &b, sizeof b);
  const Mask bits = (mask & ai) | (~mask & bi);
  V out;
  __builtin_memcpy(&out, &bits, sizeof out);
  return out;
}
// prelu(v) = v > 0 ? v : slope * v, lane by lane (a bitwise select on SIMD targets; on scalar
// ones the bits would have to move through integer registers).
template <typename V>
inline V prelu_lanes(V v, V slope) {
#if defined(TRAJMICRO_FLOAT_SIMD)
  return select(v > V{}, v, slope * v);
#else
  V out;
  for (int l = 0; l < static_cast<int>(sizeof(V) / sizeof(float)); ++l) out[l] = prelu(v[l], slope[l]);
  return out;
#endif
}

// Eight floats as one 8-lane vector (AVX2) or two 4-lane ones: lane l of the striped sums'
// accumulator is the reference's partial sum p_l (reference.hpp, "Striped sums"), so every build
// combines the same eight partial sums the same way.
struct F8 {
#if defined(TRAJMICRO_AVX2_LANES)
  V8 v;
  static F8 load(const float* p) { return {simd::load<V8>(p)}; }
  static F8 splat(float s) { return {simd::splat<V8>(s)}; }
  void store(float* p) const { simd::store(p, v); }
  friend F8 operator+(F8 a, F8 b) { return {a.v + b.v}; }
  friend F8 operator-(F8 a, F8 b) { return {a.v - b.v}; }
  friend F8 operator-(F8 a) { return {-a.v}; }  // a sign flip, as scalar negation
  friend F8 operator*(F8 a, F8 b) { return {a.v * b.v}; }
  friend F8 operator/(F8 a, F8 b) { return {a.v / b.v}; }
  friend F8 prelu8(F8 x, F8 slope) { return {prelu_lanes(x.v, slope.v)}; }
  friend F8 relu8(F8 x) { return {select(x.v > V8{}, x.v, V8{})}; }
#else
  V4 lo, hi;
  static F8 load(const float* p) { return {simd::load<V4>(p), simd::load<V4>(p + 4)}; }
  static F8 splat(float s) { return {simd::splat<V4>(s), simd::splat<V4>(s)}; }
  void store(float* p) const {
    simd::store(p, lo);
    simd::store(p + 4, hi);
  }
  friend F8 operator+(F8 a, F8 b) { return {a.lo + b.lo, a.hi + b.hi}; }
  friend F8 operator-(F8 a, F8 b) { return {a.lo - b.lo, a.hi - b.hi}; }
  friend F8 operator-(F8 a) { return {-a.lo, -a.hi}; }  // a sign flip, as scalar negation
  friend F8 operator*(F8 a, F8 b) { return {a.lo * b.lo, a.hi * b.hi}; }
  friend F8 operator/(F8 a, F8 b) { return {a.lo / b.lo, a.hi / b.hi}; }
  friend F8 prelu8(F8 x, F8 slope) { return {prelu_lanes(x.lo, slope.lo), prelu_lanes(x.hi, slope.hi)}; }
  friend F8 relu8(F8 x) {
#if defined(TRAJMICRO_FLOAT_SIMD)
    return {select(x.lo > V4{}, x.lo, V4{}), select(x.hi > V4{}, x.hi, V4{})};
#else
    F8 out;
    for (int l = 0; l < 4; ++l) {
      out.lo[l] = x.lo[l] > 0.0f ? x.lo[l] : 0.0f;
      out.hi[l] = x.hi[l] > 0.0f ? x.hi[l] : 0.0f;
    }
    return out;
#endif
  }
#endif
  // The reference's combination of the eight partial sums.
  float combine() const {
    float p[8];
    store(p);
    return ref::combine_stripes(p);
  }
};

}  // namespace trajmicro::kernels::simd

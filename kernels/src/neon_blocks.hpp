// aarch64 NEON blocks shared by the linear layers and the attention scores (private to
// kernels/src): sums[q][j] = sum over k ascending of x_q[k] * w[k][4 j ..] for an even number of
// rows q and kVec (2 or 4) vectors of outputs, each product rounded (FMUL by element), then added
// (FADD), as the reference's `acc += x * w`.
#pragma once

#include "simd.hpp"

#if defined(TRAJMICRO_FLOAT_SIMD) && defined(__aarch64__) && !defined(TRAJMICRO_16_LANES)
#define TRAJMICRO_NEON_BLOCKS 1

namespace trajmicro::kernels::simd {

// a0[j] += x0[kLane] * w[j] and a1[j] += x1[kLane] * w[j]: two rows (x0, x1 each hold 4
// consecutive inputs of a row) and kVec weight vectors. In asm so that each product is added as
// soon as it exists: written with vector types, GCC 12 computed a step's 16 products before their
// sums and spilled a block of 4 rows x 4 vectors.
template <int kLane, int kVec>
__attribute__((always_inline)) inline void row_pair_products(VF x0, VF x1, const VF (&w)[kVec], VF (&a0)[kVec],
                                                             VF (&a1)[kVec]) {
  static_assert(kVec == 2 || kVec == 4, "2 or 4 vectors");
  VF p0, p1;
  // clang-format off
#define TRAJMICRO_NEON_TWO_PRODUCTS(x, a, j0, j1)                \
  "fmul %[p0].4s, %[w" #j0 "].4s, %[" x "].s[%c[lane]]\n\t"      \
  "fmul %[p1].4s, %[w" #j1 "].4s, %[" x "].s[%c[lane]]\n\t"      \
  "fadd %[" a #j0 "].4s, %[" a #j0 "].4s, %[p0].4s\n\t"          \
  "fadd %[" a #j1 "].4s, %[" a #j1 "].4s, %[p1].4s\n\t"
  if constexpr (kVec == 4) {
    __asm__(TRAJMICRO_NEON_TWO_PRODUCTS("x0", "a", 0, 1) TRAJMICRO_NEON_TWO_PRODUCTS("x0", "a", 2, 3)
            TRAJMICRO_NEON_TWO_PRODUCTS("x1", "b", 0, 1) TRAJMICRO_NEON_TWO_PRODUCTS("x1", "b", 2, 3)
            : [a0] "+w"(a0[0]), [a1] "+w"(a0[1]), [a2] "+w"(a0[2]), [a3] "+w"(a0[3]), [b0] "+w"(a1[0]),
              [b1] "+w"(a1[1]), [b2] "+w"(a1[2]), [b3] "+w"(a1[3]), [p0] "=&w"(p0), [p1] "=&w"(p1)
            : [x0] "w"(x0), [x1] "w"(x1), [w0] "w"(w[0]), [w1] "w"(w[1]), [w2] "w"(w[2]), [w3] "w"(w[3]),
              [lane] "n"(kLane));
  } else {
    __asm__(TRAJMICRO_NEON_TWO_PRODUCTS("x0", "a", 0, 1) TRAJMICRO_NEON_TWO_PRODUCTS("x1", "b", 0, 1)
            : [a0] "+w"(a0[0]), [a1] "+w"(a0[1]), [b0] "+w"(a1[0]), [b1] "+w"(a1[1]), [p0] "=&w"(p0),
              [p1] "=&w"(p1)
            : [x0] "w"(x0), [x1] "w"(x1), [w0] "w"(w[0]), [w1] "w"(w[1]), [lane] "n"(kLane));
  }
#undef TRAJMICRO_NEON_TWO_PRODUCTS
  // clang-format on
}

// Input k (+ kLane) for every row pair: x[q] holds row q's inputs k - kLane .. k - kLane + 3, wk
// the weights of input k.
template <int kLane, int kRows, int kVec>
__attribute__((always_inline)) inline void row_block_step(const VF (&x)[kRows], const float* wk,
                                                          VF (&sums)[kRows][kVec]) {
  // The weight vectors by name (an array filled in a loop made GCC schedule the block worse).
  if constexpr (kVec == 4) {
    const VF w[4] = {load<VF>(wk), load<VF>(wk + 4), load<VF>(wk + 8), load<VF>(wk + 12)};
    for (int q = 0; q < kRows; q += 2) row_pair_products<kLane>(x[q], x[q + 1], w, sums[q], sums[q + 1]);
  } else {
    const VF w[2] = {load<VF>(wk), load<VF>(wk + 4)};
    for (int q = 0; q < kRows; q += 2) row_pair_products<kLane>(x[q], x[q + 1], w, sums[q], sums[q + 1]);
  }
}

// The block's sums over k = 0 .. in - 1 (rows at xr[q], input k's weights at w + k w_stride): 4
// inputs of each row loaded as one vector and used lane by lane, the last in % 4 one at a time.
template <int kRows, int kVec>
__attribute__((always_inline)) inline void row_block_sums(const float* const (&xr)[kRows], int in,
                                                          const float* __restrict w, int w_stride,
                                                          VF (&sums)[kRows][kVec]) {
  static_assert(kRows % 2 == 0, "row pairs");
  int k = 0;
  for (; k + 4 <= in; k += 4) {
    VF x[kRows];
    for (int q = 0; q < kRows; ++q) x[q] = load<VF>(xr[q] + k);
    const float* wk = w + k * w_stride;
    row_block_step<0>(x, wk, sums);
    row_block_step<1>(x, wk + w_stride, sums);
    row_block_step<2>(x, wk + 2 * w_stride, sums);
    row_block_step<3>(x, wk + 3 * w_stride, sums);
  }
  for (; k < in; ++k) {
    VF x[kRows];
    for (int q = 0; q < kRows; ++q) x[q] = splat<VF>(xr[q][k]);
    row_block_step<0>(x, w + k * w_stride, sums);
  }
}

}  // namespace trajmicro::kernels::simd

#endif

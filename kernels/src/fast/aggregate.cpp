// Hand-tuned graph aggregation (fast.hpp): exact-zero adjacency entries skipped (not by the Helium
// and aarch64 versions, which sum every column), sums in the reference's order.
#include "trajmicro/kernels/fast.hpp"

#include "../neon_blocks.hpp"
#include "../simd.hpp"
#if defined(TRAJMICRO_HELIUM)
#include "../helium/helium.hpp"
#endif

namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE {

using namespace ::trajmicro::kernels::simd;  // NOLINT: the vector helpers every fast kernel uses

// Whether an all-zero column is skipped: not with TRAJMICRO_DENSE_AGGREGATION (the CMake option of
// that name), where every column is summed and the cost is the same for every mask.
#if defined(TRAJMICRO_DENSE_AGGREGATION)
constexpr bool kSkipZeroColumns = false;
#else
constexpr bool kSkipZeroColumns = true;
#endif

// Reference: for i, f: sum over j. Here, when features is 1, 2 or 4 vectors: 4 rows at a time,
// for j: for the rows: for the feature vectors (4 x kVecF independent vector sums); a column j
// whose four z are all exact zeros is skipped, and a zero z inside a column that is not skipped
// adds 0 * x = +-0 (both leave the sum's bits unchanged: reference.hpp, aggregate). Otherwise for i: for j with
// z != 0: for f.
namespace {
template <typename V, int kVecF>
void aggregate_4xv_vec(const float* __restrict z, int rows, int len, const float* __restrict x, int x_row_stride,
                       float* __restrict y) {
  constexpr int kRows = 4;
  constexpr int kL = static_cast<int>(sizeof(V) / sizeof(float));
  constexpr int kFeatures = kVecF * kL;
  for (int i0 = 0; i0 < rows; i0 += kRows) {
    const int ni = min_int(kRows, rows - i0);
    const float* zr[kRows];
    block_rows(z, i0, ni, len, zr);
    V acc[kRows][kVecF] = {};
    for (int j = 0; j < len; ++j) {
      const float z0 = zr[0][j], z1 = zr[1][j], z2 = zr[2][j], z3 = zr[3][j];
      if (kSkipZeroColumns && z0 == 0.0f && z1 == 0.0f && z2 == 0.0f && z3 == 0.0f) continue;
      const float* xj = x + j * x_row_stride;
      V xv[kVecF];
      for (int v = 0; v < kVecF; ++v) xv[v] = load<V>(xj + kL * v);
      const float zs[kRows] = {z0, z1, z2, z3};
      for (int t = 0; t < kRows; ++t) {
        const V s = splat<V>(zs[t]);
        for (int v = 0; v < kVecF; ++v) acc[t][v] = acc[t][v] + s * xv[v];
      }
    }
    for (int t = 0; t < ni; ++t) {
      for (int v = 0; v < kVecF; ++v) store(y + (i0 + t) * kFeatures + kL * v, acc[t][v]);
    }
  }
}

#if defined(TRAJMICRO_NEON_BLOCKS)
// aarch64: blocks of 16 vector sums, 8 rows x 8 features or 4 x 16, every column summed
// (neon_blocks.hpp: 4 entries of each z row loaded as one vector and used lane by lane; a zero z
// adds 0 * x = +-0 as above). Fewer instructions than the 4-row blocks above even where they skip,
// and the same for every mask.
template <int kVecF>
void aggregate_neon(const float* __restrict z, int rows, int len, const float* __restrict x, int x_row_stride,
                    float* __restrict y) {
  constexpr int kRows = 16 / kVecF;
  constexpr int kFeatures = kVecF * kLanes;
  for (int i0 = 0; i0 < rows; i0 += kRows) {
    const int ni = min_int(kRows, rows - i0);
    const float* zr[kRows];
    block_rows(z, i0, ni, len, zr);
    VF acc[kRows][kVecF] = {};
    row_block_sums(zr, len, x, x_row_stride, acc);
    for (int t = 0; t < kRows; ++t) {
      if (t >= ni) break;  // t to the constant kRows: acc indexed by constants stays in registers
      for (int v = 0; v < kVecF; ++v) store(y + (i0 + t) * kFeatures + kLanes * v, acc[t][v]);
    }
  }
}
#endif

#if !defined(TRAJMICRO_FLOAT_SIMD)
// Scalar targets: 2 rows x 8 features of sums in registers (the vector blocks' 4 rows x 8 or 16
// features spill), a column skipped when both z are exact zeros.
void aggregate_2x8_scalar(const float* __restrict z, int rows, int len, const float* __restrict x, int x_row_stride,
                          int features, float* __restrict y) {
  constexpr int kF = 8;
  for (int i = 0; i < rows; i += 2) {
    const bool pair = i + 1 < rows;
    const float* z0 = z + i * len;
    const float* z1 = pair ? z0 + len : z0;  // a lone last row runs twice, stored once
    for (int f0 = 0; f0 < features; f0 += kF) {
      float acc0[kF] = {}, acc1[kF] = {};
      for (int j = 0; j < len; ++j) {
        const float a = z0[j], c = z1[j];
        if (kSkipZeroColumns && a == 0.0f && c == 0.0f) continue;
        float xj[kF];
        load8(x + j * x_row_stride + f0, xj);
        for (int f = 0; f < kF; ++f) {
          acc0[f] = add_product(acc0[f], a, xj[f]);
          acc1[f] = add_product(acc1[f], c, xj[f]);
        }
      }
      for (int f = 0; f < kF; ++f) {
        y[i * features + f0 + f] = acc0[f];
        if (pair) y[(i + 1) * features + f0 + f] = acc1[f];
      }
    }
  }
}
#endif
}  // namespace

void aggregate(const float* z, int rows, int len, const float* x, int x_row_stride, int features, float* y) {
#if defined(TRAJMICRO_HELIUM)
  // False when Helium declined the shape or flushed a subnormal: then the code below.
  if (helium::aggregate(z, rows, len, x, x_row_stride, features, y)) return;
#endif
#if !defined(TRAJMICRO_FLOAT_SIMD)
  if (features % 8 == 0) return aggregate_2x8_scalar(z, rows, len, x, x_row_stride, features, y);
#endif
#if defined(TRAJMICRO_NEON_BLOCKS)
  if (features == 8) return aggregate_neon<2>(z, rows, len, x, x_row_stride, y);
  if (features == 16) return aggregate_neon<4>(z, rows, len, x, x_row_stride, y);
#endif
  if (features == kLanes) return aggregate_4xv_vec<VF, 1>(z, rows, len, x, x_row_stride, y);
  if (features == 2 * kLanes) return aggregate_4xv_vec<VF, 2>(z, rows, len, x, x_row_stride, y);
  if (features == 4 * kLanes) return aggregate_4xv_vec<VF, 4>(z, rows, len, x, x_row_stride, y);
#if defined(TRAJMICRO_16_LANES)
  // Multiclass-SGCN's graph-convolution input (dx, dy and six class flags) on SDD: one 8-lane
  // vector (through the per-feature loop below it took 9% of the 16-lane forward at n = 64).
  if (features == 8) return aggregate_4xv_vec<V8, 1>(z, rows, len, x, x_row_stride, y);
#endif
  for (int i = 0; i < rows; ++i) {
    float* __restrict acc = y + i * features;
    for (int f = 0; f < features; ++f) acc[f] = 0.0f;
    for (int j = 0; j < len; ++j) {
      const float zv = z[i * len + j];
      if (kSkipZeroColumns && zv == 0.0f) continue;  // exact zero of the sparse mask: adds nothing (see reference.hpp)
      const float* __restrict xj = x + j * x_row_stride;
      for (int f = 0; f < features; ++f) acc[f] += zv * xj[f];
    }
  }
}

}  // namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE

// Hand-tuned attention scores (fast.hpp): blocks of keys transposed into a tile, several queries
// at a time, each dot product in the reference's order, then the softmax of each row.
#include "trajmicro/kernels/fast.hpp"

#include "../neon_blocks.hpp"
#include "../simd.hpp"
#if defined(TRAJMICRO_HELIUM)
#include "../helium/helium.hpp"
#endif

namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE {

using namespace ::trajmicro::kernels::simd;  // NOLINT: the vector helpers every fast kernel uses

// Reference: for h, i, j: dot over c. Here: for h, blocks of 16 keys (transposed into a 4 KiB
// tile, so a key block's c-th components are one run of 16 floats), kQueries queries at a time:
// for c: for the block's vectors (8 vector sums side by side, 16 with aarch64's 32 registers:
// 2 queries x 4 vectors with 4 lanes, 4 x 4 on aarch64, 4 x 2 with 8); then the softmax of each
// row as in the reference. A block of at most half the keys (the temporal attention's 8 steps)
// runs half the vectors for twice the queries, so no lane repeats a key.
#if defined(TRAJMICRO_FLOAT_SIMD)
namespace {
constexpr int kKeys = kAttentionKeyBlock;

// kt[c * kKeys + jj] = key j0 + jj's component c (keys at k, width apart), for jj < block_keys:
// lanes past the last key repeat it (their dots are never stored).
inline void transpose_keys(const float* k, int width, int head_dim, int j0, int nj, int block_keys, float* kt) {
  int c0 = 0;
#if defined(TRAJMICRO_NEON_BLOCKS)
  // 4 keys x 4 components at a time: four loads, a 4 x 4 transpose in registers (TRN, then ZIP
  // of their halves), four stores.
  typedef int V4i __attribute__((vector_size(16)));
  for (; c0 + 4 <= head_dim; c0 += 4) {
    for (int jj = 0; jj < block_keys; jj += 4) {
      V4 r[4];
      for (int t = 0; t < 4; ++t) r[t] = load<V4>(k + (j0 + min_int(jj + t, nj - 1)) * width + c0);
      const V4 t0 = __builtin_shuffle(r[0], r[1], V4i{0, 4, 2, 6}), t1 = __builtin_shuffle(r[0], r[1], V4i{1, 5, 3, 7});
      const V4 t2 = __builtin_shuffle(r[2], r[3], V4i{0, 4, 2, 6}), t3 = __builtin_shuffle(r[2], r[3], V4i{1, 5, 3, 7});
      store(kt + (c0 + 0) * kKeys + jj, __builtin_shuffle(t0, t2, V4i{0, 1, 4, 5}));
      store(kt + (c0 + 1) * kKeys + jj, __builtin_shuffle(t1, t3, V4i{0, 1, 4, 5}));
      store(kt + (c0 + 2) * kKeys + jj, __builtin_shuffle(t0, t2, V4i{2, 3, 6, 7}));
      store(kt + (c0 + 3) * kKeys + jj, __builtin_shuffle(t1, t3, V4i{2, 3, 6, 7}));
    }
  }
#endif
  for (int jj = 0; jj < block_keys; ++jj) {
    const int j = j0 + min_int(jj, nj - 1);
    for (int c = c0; c < head_dim; ++c) kt[c * kKeys + jj] = k[j * width + c];
  }
}

// Queries [i0, len) of head h against the kVec vectors of keys at kt (key block j0, nj keys).
template <int kVec, int kQueries>
void score_key_block(const float* kt, const float* q, int len, int width, int h, int head_dim, int j0, int nj,
                     VF scale_v, float* scores) {
  for (int i0 = 0; i0 < len; i0 += kQueries) {
    const int ni = min_int(kQueries, len - i0);
    const float* qi[kQueries];
    block_rows(q + h * head_dim, i0, ni, width, qi);
    VF acc[kQueries][kVec] = {};
#if defined(TRAJMICRO_NEON_BLOCKS)
    row_block_sums(qi, head_dim, kt, kKeys, acc);  // neon_blocks.hpp: the same sums
#else
    for (int c = 0; c < head_dim; ++c) {
      VF kv[kVec];
      for (int v = 0; v < kVec; ++v) kv[v] = load<VF>(kt + c * kKeys + kLanes * v);
      for (int t = 0; t < kQueries; ++t) {
        const VF s = splat<VF>(qi[t][c]);
        for (int v = 0; v < kVec; ++v) acc[t][v] = acc[t][v] + s * kv[v];
      }
    }
#endif
    for (int t = 0; t < kQueries; ++t) {
      if (t >= ni) break;  // t to the constant kQueries: acc indexed by constants stays in registers
      float* row = scores + (h * len + i0 + t) * len + j0;
      if (nj == kVec * kLanes) {  // straight into the row (GCC made the copy below a rep movs)
        for (int v = 0; v < kVec; ++v) store(row + kLanes * v, acc[t][v] / scale_v);
        continue;
      }
      float dots[kVec * kLanes];
      for (int v = 0; v < kVec; ++v) store(dots + kLanes * v, acc[t][v] / scale_v);
      for (int jj = 0; jj < nj; ++jj) row[jj] = dots[jj];
    }
  }
}
}  // namespace

void attention_scores(const float* q, const float* k, int len, int heads, int head_dim, float scale, float* scores) {
  constexpr int kVec = kKeys / kLanes;
  constexpr int kSums = kVectorRegisters >= 32 && kLanes == 4 ? 16 : 8;
  constexpr int kQueries = kSums / kVec;
  constexpr bool kHalfBlocks = kVec % 2 == 0;
  const int width = heads * head_dim;
  const VF scale_v = splat<VF>(scale);
  float kt[kMaxHeadDim * kKeys];
  static_assert(sizeof kt + sizeof(float) * kKeys <= kAttentionScoresScratchBytes, "declared scratch");
  for (int h = 0; h < heads; ++h) {
    for (int j0 = 0; j0 < len; j0 += kKeys) {
      const int nj = min_int(kKeys, len - j0);
      const bool half = kHalfBlocks && 2 * nj <= kKeys;
      const int block_keys = half ? kKeys / 2 : kKeys;
      transpose_keys(k + h * head_dim, width, head_dim, j0, nj, block_keys, kt);
      if constexpr (kHalfBlocks) {
        if (half) {
          score_key_block<kVec / 2, 2 * kQueries>(kt, q, len, width, h, head_dim, j0, nj, scale_v, scores);
          continue;
        }
      }
      score_key_block<kVec, kQueries>(kt, q, len, width, h, head_dim, j0, nj, scale_v, scores);
    }
    softmax_rows(scores + h * len * len, len, len);
  }
}
#else
// Scalar targets: one query at a time, its 16 sums in registers, each key run loaded 8 at a time
// (load8) and multiply-accumulated (add_product).
void attention_scores(const float* q, const float* k, int len, int heads, int head_dim, float scale, float* scores) {
  constexpr int kBlock = kAttentionKeyBlock;
  static_assert(kBlock == 16, "two runs of 8 keys");
  const int width = heads * head_dim;
  float kt[kMaxHeadDim * kBlock];
  static_assert(sizeof kt + sizeof(float) * kBlock <= kAttentionScoresScratchBytes, "declared scratch");
#if defined(TRAJMICRO_HELIUM)
  static_assert(helium::kMaxHeadDim == kMaxHeadDim && helium::kKeyBlock == kBlock, "helium.hpp's copies");
  // Every head's dots through Helium's linear blocks; false when it declined the scale or a block
  // flushed a subnormal: then the code below computes them all again.
  if (helium::attention_dots(q, k, len, heads, head_dim, scale, kt, scores)) {
    for (int h = 0; h < heads; ++h) softmax_rows(scores + h * len * len, len, len);
    return;
  }
#endif
  for (int h = 0; h < heads; ++h) {
    for (int j0 = 0; j0 < len; j0 += kBlock) {
      const int nj = min_int(kBlock, len - j0);
      for (int jj = 0; jj < nj; ++jj) {
        for (int c = 0; c < head_dim; ++c) kt[c * kBlock + jj] = k[(j0 + jj) * width + h * head_dim + c];
      }
#if defined(TRAJMICRO_HELIUM)
      // Keys past the last are zeros, not a previous block's (never stored; a stale subnormal there
      // would only send the query to the scalar code below).
      const int block_keys = nj <= 8 ? 8 : kBlock;
      for (int jj = nj; jj < block_keys; ++jj) {
        for (int c = 0; c < head_dim; ++c) kt[c * kBlock + jj] = 0.0f;
      }
#endif
      for (int i = 0; i < len; ++i) {
        const float* qi = q + i * width + h * head_dim;
        float* row = scores + (h * len + i) * len + j0;
        float acc[kBlock];
#if defined(TRAJMICRO_HELIUM)
        static_assert(helium::kKeyBlock == kBlock, "helium.hpp's copy");
        if (helium::key_block_dots(kt, head_dim, qi, block_keys, acc)) {
          for (int jj = 0; jj < nj; ++jj) row[jj] = acc[jj] / scale;
          continue;
        }
#endif
        float lo[8] = {}, hi[8] = {};  // keys 0-7 and 8-15 of the block (two arrays stay in registers)
        if (nj <= 8) {                 // a short block (the temporal attention's 8 steps): its first half only
          for (int c = 0; c < head_dim; ++c) {
            const float qv = qi[c];
            float keys[8];
            load8(kt + c * kBlock, keys);
            for (int jj = 0; jj < 8; ++jj) lo[jj] = add_product(lo[jj], qv, keys[jj]);
          }
        } else {
          for (int c = 0; c < head_dim; ++c) {
            const float qv = qi[c];
            float keys[8];
            load8(kt + c * kBlock, keys);
            for (int jj = 0; jj < 8; ++jj) lo[jj] = add_product(lo[jj], qv, keys[jj]);
            load8(kt + c * kBlock + 8, keys);
            for (int jj = 0; jj < 8; ++jj) hi[jj] = add_product(hi[jj], qv, keys[jj]);
          }
        }
        for (int jj = 0; jj < 8; ++jj) acc[jj] = lo[jj], acc[8 + jj] = hi[jj];
        for (int jj = 0; jj < nj; ++jj) row[jj] = acc[jj] / scale;
      }
    }
    softmax_rows(scores + h * len * len, len, len);
  }
}
#endif

// Reference: per head, query and channel, the sum over keys. Here the channels of a head eight at a
// time (F8) with the keys inside; a head width that is not a multiple of 8 takes the reference.
void attention_context(const float* probs, const float* v, int len, int heads, int head_dim, float* out) {
  if (head_dim % 8 != 0 || head_dim > kMaxHeadDim) return ref::attention_context(probs, v, len, heads, head_dim, out);
  const int width = heads * head_dim;
  for (int h = 0; h < heads; ++h) {
    for (int i = 0; i < len; ++i) {
      const float* p = probs + (h * len + i) * len;
      F8 acc[kMaxHeadDim / 8];
      for (int b = 0; b < head_dim / 8; ++b) acc[b] = F8::splat(0.0f);
      for (int j = 0; j < len; ++j) {
        const F8 pj = F8::splat(p[j]);
        const float* vj = v + j * width + h * head_dim;
        for (int b = 0; b < head_dim / 8; ++b) acc[b] = acc[b] + pj * F8::load(vj + 8 * b);
      }
      for (int b = 0; b < head_dim / 8; ++b) acc[b].store(out + i * width + h * head_dim + 8 * b);
    }
  }
}

}  // namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE

// Hand-tuned kernels: the same arithmetic as reference.hpp, element for element, arranged so the
// compiler can run independent outputs side by side in SIMD lanes. Each output's sum keeps the
// reference's term order (the loops are interchanged so the innermost loop runs over independent
// outputs, never over a sum), so the results are bit-identical to the reference;
// tests/kernels/fast_kernels_test.cpp checks that on random shapes and values.
//
// Differences in the calling convention, all for speed:
//  - linear / linear_prelu take their weights pre-packed as (in, out) — the transpose of PyTorch's
//    (out, in) — so a row of outputs is one contiguous vector per input; trajmicro-codegen emits
//    the weights packed for these kernels.
//  - aggregate skips exact-zero adjacency entries (the sparse masks make many): bit-exact because
//    the sum starts at +0 and never becomes -0 (reference.hpp, aggregate). The Helium (Cortex-M55)
//    and aarch64 versions sum every column.
// softmax_row, sigmoid and zero_softmax evaluate their exponentials through det::exp_n, four
// lanes at a time. Kernels without a tuned version are the reference ones (the using-declarations
// at the end).
//
// Stack use: at most a few KiB per call (fixed-size blocks, declared below), no heap.
// Preconditions (not checked here, to keep firmware code small; trajmicro-codegen refuses a model
// whose calls break them, kernel table in codegen/src/kernels.cpp): attention_scores head_dim <=
// kMaxHeadDim; conv3x3_prelu width <= kMaxRowLength. The other fixed blocks fall back to a
// general path when a shape does not fit them.
#pragma once

#include <cstddef>

#include "trajmicro/kernels/reference.hpp"

// The namespace is `fast`. The host test build compiles the same sources a second time as
// `scalar_blocks` with the scalar-target (Cortex-M) code paths (kernels/CMakeLists.txt), so that
// every variant is checked against the reference on the host.
#ifndef TRAJMICRO_FAST_NAMESPACE
#define TRAJMICRO_FAST_NAMESPACE fast
#endif

namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE {

inline constexpr int kMaxRowLength = 256;         // widest image row / agent set (MaxAgents <= 256)
inline constexpr int kMaxPaddedRows = 64;         // conv3x3_prelu on rows of 16: in_channels * height
inline constexpr int kTcnWidth = 16;              // the row width conv3x3_prelu's fast path takes
inline constexpr int kConv3x3TableChannels = 12;  // conv3x3_prelu's Helium path: in_channels (weight table)
inline constexpr int kHeliumPaddedRows = 48;      // and its in_channels * height
inline constexpr int kMaxNarrowIn = 32;           // linear with out < 16 (the output head): inputs
inline constexpr int kMaxHeadDim = 64;            // attention_scores
inline constexpr int kAttentionKeyBlock = 16;
inline constexpr int kMaskChannels = 4;  // asymmetric_conv's fast path
inline constexpr int kConv1x1Chunk = 64;

// Stack scratch of each hand-tuned kernel: the bytes of its local blocks in its largest variant
// (CMSIS-NN's *_get_buffer_size habit; src/fast/*.cpp static_assert each block against it). Register
// blocks of a few vectors are not counted: the painted-stack measurement covers them. The code
// generator reports the largest over a model's calls (kKernelScratchBytes).
// conv3x3_prelu: the zero-bordered rows; the Helium path's fewer rows and its table of six
// channels' weights (two floats of slack).
inline constexpr std::size_t kConv3x3PreluScratchBytes =
    sizeof(float) *
    (kMaxPaddedRows * (kTcnWidth + 2) > kHeliumPaddedRows * (kTcnWidth + 2) + kConv3x3TableChannels * 54 + 2
         ? kMaxPaddedRows * (kTcnWidth + 2)
         : kHeliumPaddedRows * (kTcnWidth + 2) + kConv3x3TableChannels * 54 + 2);
// linear_4xnarrow_vec's padded weight rows: up to 4 vectors of 8 lanes (AVX2) per row.
inline constexpr std::size_t kLinearScratchBytes = sizeof(float) * (kMaxNarrowIn + 2) * 32;
inline constexpr std::size_t kAttentionScoresScratchBytes = sizeof(float) * (kMaxHeadDim + 1) * kAttentionKeyBlock;
inline constexpr std::size_t kConv1x1ScratchBytes = sizeof(float) * kConv1x1Chunk;
inline constexpr std::size_t kAsymmetricConvScratchBytes = sizeof(float) * kMaskChannels * (kMaxRowLength + 2);
inline constexpr int kInPlaceRows = 4;  // linear_in_place's rows copied aside at once
inline constexpr std::size_t kLinearInPlaceScratchBytes = sizeof(float) * kInPlaceRows * ref::kMaxInPlaceWidth;
// soft_dtw_batch's group of series side by side (a multiple of every build's lane count): their
// transposed points, one row of the table, and the exponentials' and logarithms' operands.
inline constexpr int kSoftDtwGroup = 16;
// gelu_erf's chunk of erf arguments.
inline constexpr std::size_t kGeluErfScratchBytes = sizeof(float) * 256;
inline constexpr std::size_t kSoftDtwScratchBytes =
    sizeof(float) * kSoftDtwGroup * (2 * ref::kMaxSoftDtwLength + (ref::kMaxSoftDtwLength + 1) + 3 + 3);

// This build's variant, `<namespace>__<isa>` (XNNPACK's naming habit): fast__avx2, fast__sse2,
// fast__neon, fast__scalar (Cortex-M4F/M7), scalar_blocks__scalar (the host's Cortex-M build).
// Inside, the blocks are named <kernel>_<tile>_<vec|scalar> (linear_2x8_scalar: 2 rows x 8
// outputs of scalar sums; C++ reserves names with a double underscore).
const char* variant_name();

// y[r][o] = (sum over k ascending of x[r][k] * w_io[k][o]) + b[o]; w_io is (in, out).
void linear(const float* x, int rows, int in, int x_row_stride, const float* w_io, const float* b, int out, float* y);
void linear_prelu(const float* x, int rows, int in, const float* w_io, const float* b, int out, float slope, float* y);

void attention_scores(const float* q, const float* k, int len, int heads, int head_dim, float scale, float* scores);
void conv1x1(const float* x, int in_channels, int x_channel_stride, int plane, const float* w, const float* b,
             int out_channels, int y_channel_stride, float* y);
void fusion_channel(const float* x, int channels, int x_channel_stride, int plane, const float* w, const float* b,
                    float slope, int c, float* y);
void asymmetric_conv(const float* x, int channels, int height, int width, const float* w31, const float* w13,
                     const float* b13, float slope, float* y);
void softmax_row(float* x, int len);
// softmax_row on each of `rows` consecutive rows of len.
void softmax_rows(float* x, int rows, int len);
void sigmoid(float* v, int count);
void zero_softmax(const float* a, const float* m, int rows, int len, float* z);
void mask_adaptive(float* m, int heads, int rows, int cols);
void aggregate(const float* z, int rows, int len, const float* x, int x_row_stride, int features, float* y);
void conv3x3_prelu(const float* x, int in_channels, int height, int width, const float* w, const float* b,
                   int out_channels, float slope, bool residual, float* y);

// UniEdge's kernels. linear_in_place takes packed (in, out) weights, like linear. gatv2,
// layer_norm and layer_norm_all need width % 8 == 0, edge_scatter, fusion_combine and
// hodge_laguerre too;
// attention_context's fast path takes head_dim % 8 == 0 (up to kMaxHeadDim), others the reference.
void linear_in_place(float* x, int rows, int width, const float* w_io, const float* b);
void gatv2(const float* xl, float* xr_h, int nodes, int width, const float* rows, const float* neighbours,
           const float* att, const float* bias, float slope, float* scores);
void edge_scatter(const float* y, int width, const float* xy, int agents, int point_stride, int first_step,
                  int patch_len, float eps, const float* rows, const float* neighbours, const float* slope,
                  const float* intercept, float* agg);
void fusion_combine(float* z, const float* y, const float* bias, int rows, int width);
void hodge_laguerre(const float* x, int count, int width, const float* rows, const float* sources, const float* weights,
                    int terms, float* basis);
void layer_norm(const float* x, int rows, int width, const float* gamma, const float* beta, float eps, float* y);
void layer_norm_all(float* x, int rows, int width, float eps);
void attention_context(const float* probs, const float* v, int len, int heads, int head_dim, float* out);
// Goal retrieval: lengths as the reference's; the queries' and series' squared distances and the
// table's values finite (the callers' features are finite: goals::nearest_entries checks them).
void soft_dtw_batch(const float* query, int query_len, const float* series, int series_len, int count, float gamma,
                    float* values);
// GELU (exact erf) in place; its erf through det::erf_n.
void gelu_erf(float* x, int count);

// Element-wise: with float SIMD a vector at a time (the reference's where the target has none).
// y and x are the same array or do not overlap.
void copy_rows(const float* x, int rows, int cols, int x_row_stride, float* y, int y_row_stride);
void add(float* y, const float* x, int count);
void axpy(float* y, float a, const float* x, int count);
void zero(float* y, int count);

using ref::mask_fixed;
using ref::mean_of;
using ref::patch_graph;

}  // namespace trajmicro::kernels::TRAJMICRO_FAST_NAMESPACE

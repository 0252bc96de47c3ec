// Helium (Armv8.1-M MVE) versions of the hot fast kernels, for Cortex-M55-class cores
// (TRAJMICRO_KERNEL_VECTOR=helium, toolchains/cortex-m55.cmake).
//
// Helium's float instructions compute with the standard FPSCR value: a subnormal input counts as
// zero and a subnormal result becomes zero, where the scalar FPU and the reference keep both
// (docs/firmware.md, "Cortex-M55 and Helium"). Each flush sets a cumulative FPSCR flag, IDC for an
// input and UFC for a result. So every function here clears those two flags, computes, and
// returns false if either is set afterwards (or if it does not take the shape): the fast kernel
// that called it then computes the same call with its scalar code, from inputs no Helium function
// writes. A true return means every output has the reference's bits. exp_n, which runs in place,
// checks each block of four before storing it and recomputes a flushed block itself.
//
// Only these files are compiled with Helium's float instructions (kernels/CMakeLists.txt); they
// include no header with inline float code, so no shared inline function is ever emitted with
// them (scripts/check-no-helium-float.sh checks that every Helium float instruction in an image
// is inside trajmicro::kernels::helium).
#pragma once

#include <cstdint>

namespace trajmicro::kernels::helium {

// FPSCR's cumulative flags that a Helium flush sets: IDC (bit 7) and UFC (bit 3).
inline constexpr std::uint32_t kFlushFlags = (1u << 7) | (1u << 3);

// Clears the flush flags for the call and puts the caller's back at the end, dropping those the
// Helium code raised: afterwards FPSCR holds the flags the scalar code would have left (a flushed
// call's scalar recomputation sets its own).
class FlushCheck {
 public:
  FlushCheck() : saved_(read()) { write(saved_ & ~kFlushFlags); }
  ~FlushCheck() { write((read() & ~kFlushFlags) | (saved_ & kFlushFlags)); }
  FlushCheck(const FlushCheck&) = delete;
  FlushCheck& operator=(const FlushCheck&) = delete;
  // Whether a flush happened since construction. The "memory" clobbers order the FPSCR accesses
  // against the loads and stores, and every Helium result reaches memory before this reads it.
  bool flushed() const { return (read() & kFlushFlags) != 0; }

 private:
  static std::uint32_t read() {
    std::uint32_t v;
    __asm__ volatile("vmrs %0, fpscr" : "=r"(v) : : "memory");
    return v;
  }
  static void write(std::uint32_t v) { __asm__ volatile("vmsr fpscr, %0" : : "r"(v) : "memory"); }
  std::uint32_t saved_;
};

// fast.hpp's limits, repeated here (fast/convolution.cpp asserts they agree): these files include
// no header with inline float code.
inline constexpr int kTcnWidth = 16;
inline constexpr int kMaxPaddedRows = 64;
inline constexpr int kConv3x3TableChannels = 12;
// The Helium conv3x3_prelu's zero-bordered rows (in_channels * height), fewer than fast's so that
// its stack frame, weight table included, stays within the three-channel version's (the TCN's
// 12 channels x 4 rows fill it).
inline constexpr int kHeliumPaddedRows = 48;
inline constexpr int kMaskChannels = 4;
inline constexpr int kMaxRowLength = 256;
inline constexpr int kKeyBlock = 16;  // kAttentionKeyBlock
inline constexpr int kMaxHeadDim = 64;

// fast::linear's contract (fast.hpp); takes out % 4 == 0.
bool linear(const float* x, int rows, int in, int x_row_stride, const float* w_io, const float* b, int out, float* y);
// fast::linear_prelu's, the PReLU in the same blocks; takes out % 4 == 0 and 0 < slope <= 1.
bool linear_prelu(const float* x, int rows, int in, const float* w_io, const float* b, int out, float slope, float* y);
// fast::aggregate's, summing every column (no zero skipping); takes features % 4 == 0.
bool aggregate(const float* z, int rows, int len, const float* x, int x_row_stride, int features, float* y);
// fast::conv3x3_prelu's; takes width == kTcnWidth, in_channels * height <= kHeliumPaddedRows and
// in_channels <= kConv3x3TableChannels.
bool conv3x3_prelu(const float* x, int in_channels, int height, int width, const float* w, const float* b,
                   int out_channels, float slope, bool residual, float* y);
// fast::asymmetric_conv's (x and y apart); takes channels == kMaskChannels, height >= 2, width % 4 == 0,
// width <= kMaxRowLength and 0 < slope <= 1.
bool asymmetric_conv(const float* x, int channels, int height, int width, const float* w31, const float* w13,
                     const float* b13, float slope, float* y);
// attention_scores' scores before the softmax: scores[h][i][j] = (sum over c < head_dim of
// q[i][h * head_dim + c] * k[j][h * head_dim + c]) / scale, in the reference's order; takes
// head_dim <= kMaxHeadDim and a scale that is a power of two (its division then a multiplication);
// kt: kMaxHeadDim * kKeyBlock floats of scratch.
bool attention_dots(const float* q, const float* k, int len, int heads, int head_dim, float scale, float* kt,
                    float* scores);
// The dot products of attention_scores' scalar-target path for one query: out[j] = sum over c < head_dim
// of q[c] * kt[c * kKeyBlock + j] for j < keys; takes keys 8 or kKeyBlock.
bool key_block_dots(const float* kt, int head_dim, const float* q, int keys, float* out);
// The element-wise kernels' contracts (fast.hpp; x == y allowed), always complete: add and axpy
// store a block only when it raised no flush and recompute any other block through the reference
// (elementwise.cpp); copy_rows and zero move bits with integer instructions.
void add(float* y, const float* x, int count);
void axpy(float* y, float a, const float* x, int count);
void copy_rows(const float* x, int rows, int cols, int x_row_stride, float* y, int y_row_stride);
void zero(float* y, int count);
// y[i] = prelu(y[i], slope) for the first i it returns, a multiple of 4: it stops at the first
// block of four that raised a flush (not stored) or at the last count % 4; the caller does the rest.
int prelu_in_place(float* y, int count, float slope);
// fast::fusion_channel's contract for the positions [0, p) it returns, a multiple of 4: it stops at
// the first block of positions that raised a flush (not stored) or at the last plane % 4.
int fusion_channel(const float* x, int channels, int x_channel_stride, int plane, const float* w, const float* b,
                   float slope, int c, float* y);
// mask_adaptive's threshold step for 4 heads of `map` positions (heads map apart), in place, on
// the positions [0, p) it returns, as fusion_channel; the caller does the rest and the identity.
int mask_adaptive4(float* m, int map);
// The exponential steps of fast/softmax.cpp, each on the first values [0, i) it returns (a
// multiple of 4: it stops at the first block of four that raised a flush, not stored, or at the
// last count % 4), the caller doing the rest with its scalar code:
//  - softmax_exp4 on 4 rows of len (block, in place): maxima[q] = row q's running maximum (the
//    reference's m = x > m ? x : m from x[0]), then exp(x - maxima[q]) over each row, the rows'
//    values in order; -1, nothing stored, if the maxima flushed; len >= 1.
//  - zero_softmax_terms: z = (exp(a * m) - 1)^2 (z may be a or m).
//  - sigmoid_terms: v = 1 + exp(-v), in place.
int softmax_exp4(float* block, int len, float* maxima);
int zero_softmax_terms(const float* a, const float* m, int count, float* z);
int sigmoid_terms(float* v, int count);
// sums[q] = sum over j ascending of block[q * len + j] for 4 rows; false, nothing stored, on a flush.
bool row_sums4(const float* block, int len, float* sums);
// det::exp_n's contract (x == y allowed), always complete: each block of four is checked on its own
// and stored only when exact, any other block goes value by value through det::exp (exp.cpp).
void exp_n(const float* x, float* y, int count);

}  // namespace trajmicro::kernels::helium

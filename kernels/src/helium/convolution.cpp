// Helium convolutions (helium.hpp). A tap outside the image adds nothing: conv3x3_prelu copies its
// rows between two zeros and asymmetric_conv loads a border column's tap with that lane
// predicated off (zero, never read); a zero tap adds ±0 to a sum that starts at +0 and so is never
// -0, which is exact. Rows outside the image are skipped, as in the reference. Each input vector is
// loaded once per tap and multiplied by every output channel's weight from a core register
// (VMUL's vector-by-scalar form), then added (VADD): every sum in the reference's order, the
// product rounded first.
//  - conv3x3_prelu on rows of 16: blocks of 6 output channels x 4 columns (six Q accumulators),
//    sums over (ci, kr, kc); then bias, PReLU (helium::Prelu) and the residual.
//  - asymmetric_conv (the interaction mask's 4 channels): blocks of 4 columns, all 4 output
//    channels, in two passes over the image: the 1x3 sums over (ci, kc) plus the bias into y,
//    then the 3x1 sums over (ci, kr), each in four Q accumulators, and y = prelu(y + c31) + x.
#include "blocks.hpp"

namespace trajmicro::kernels::helium {
namespace {

// Core registers for the blocks' LDM lists, which must ascend, so they are fixed: s0, s1, ... in
// r3, r4, r5, r6, r8, r9, r10, r11, r12 (r7 stays with the frame).
#define TRAJMICRO_LDM_REGISTERS_4          \
  register std::uint32_t s0 __asm__("r3"); \
  register std::uint32_t s1 __asm__("r4"); \
  register std::uint32_t s2 __asm__("r5"); \
  register std::uint32_t s3 __asm__("r6");
#define TRAJMICRO_LDM_REGISTERS_6          \
  TRAJMICRO_LDM_REGISTERS_4                \
  register std::uint32_t s4 __asm__("r8"); \
  register std::uint32_t s5 __asm__("r9");
#define TRAJMICRO_LDM_REGISTERS_9           \
  TRAJMICRO_LDM_REGISTERS_6                 \
  register std::uint32_t s6 __asm__("r10"); \
  register std::uint32_t s7 __asm__("r11"); \
  register std::uint32_t s8 __asm__("r12");

// The asymmetric convolution's weights with the 4 output channels side by side, one tap after
// another: table[tap * 4 + co] = w[co * 12 + tap] for tap = ci * 3 + k, so that one tap's four
// weights are two LDRDs. One gather load per tap (loads do not flush).
void four_channel_table(const float* __restrict w, float* __restrict table) {
  static_assert(kMaskChannels == 4, "one vector per tap");
  constexpr int kTaps = kMaskChannels * 3;
  const uint32x4_t channel_offsets = vmulq_n_u32(vidupq_n_u32(0u, 1), static_cast<std::uint32_t>(kTaps));
  for (int tap = 0; tap < kTaps; ++tap)
    vst1q_f32(table + tap * 4, vldrwq_gather_shifted_offset_f32(w + tap, channel_offsets));
}

// One tap of a 4 output channels x 4 columns block: the input vector from `load`, the tap's four
// weights by one LDM (the table steps on by them), VMUL by each, then VADD.
// clang-format off
#define TRAJMICRO_MASK_TAP(load)                    \
  load                                              \
  "ldm %[table]!, {%[s0], %[s1], %[s2], %[s3]}\n\t" \
  "vmul.f32 %q[p0], %q[x], %[s0]\n\t"               \
  "vmul.f32 %q[p1], %q[x], %[s1]\n\t"               \
  "vadd.f32 %q[a0], %q[a0], %q[p0]\n\t"             \
  "vadd.f32 %q[a1], %q[a1], %q[p1]\n\t"             \
  "vmul.f32 %q[p0], %q[x], %[s2]\n\t"               \
  "vmul.f32 %q[p1], %q[x], %[s3]\n\t"               \
  "vadd.f32 %q[a2], %q[a2], %q[p0]\n\t"             \
  "vadd.f32 %q[a3], %q[a3], %q[p1]\n\t"
#define TRAJMICRO_MASK_ZERO                                                                 \
  "vmov.i32 %q[a0], #0\n\t" "vmov.i32 %q[a1], #0\n\t" "vmov.i32 %q[a2], #0\n\t" "vmov.i32 %q[a3], #0\n\t"
// clang-format on
#define TRAJMICRO_MASK_OPERANDS                                                                                 \
  [a0] "=&w"(a0), [a1] "=&w"(a1), [a2] "=&w"(a2), [a3] "=&w"(a3), [x] "=&w"(x), [p0] "=&w"(p0), [p1] "=&w"(p1), \
      [s0] "=&r"(s0), [s1] "=&r"(s1), [s2] "=&r"(s2), [s3] "=&r"(s3), [table] "+r"(table)

// The 1x3 sums over (ci, kc) plus the bias for the 4 output channels, 4 columns at a time, stored
// in y, which rows_down then finishes. Two passes, because the eight accumulators both sums need
// at once would leave no Q register for the input. A tap outside the row is a predicated load:
// its lane is zero and its address never read, and a zero tap adds ±0 to a sum that starts at +0
// and so is never -0, which is exact. Each block's twelve taps are one inline assembly
// statement: with a statement per tap, GCC 12 moved accumulators between Q registers and
// reloaded the table from the stack.
__attribute__((noinline)) void image_across(const float* __restrict x_image, int plane, int height, int width,
                                            const float* __restrict table13, const float* __restrict b13,
                                            float* __restrict y) {
  const float b0 = b13[0], b1 = b13[1], b2 = b13[2], b3 = b13[3];
  const int plane_bytes = plane * 4;
  // P0's lanes 1 to 3 (the left border's tap) and 0 to 2 (the right border's).
  constexpr std::uint32_t kLeftLanes = 0xfff0u, kRightLanes = 0x0fffu;
  for (int r = 0; r < height; ++r) {
    for (int c0 = 0; c0 < width; c0 += 4) {
      float32x4_t a0, a1, a2, a3, x, p0, p1;
      TRAJMICRO_LDM_REGISTERS_4
      const float* table = table13;
      const float* row = x_image + r * width + c0;
// clang-format off
#define TRAJMICRO_MASK_LEFT "vldrw.u32 %q[x], [%[row], #-4]\n\t"
#define TRAJMICRO_MASK_RIGHT "vldrw.u32 %q[x], [%[row], #4]\n\t"
#define TRAJMICRO_MASK_LEFT_PREDICATED "vmsr p0, %[left]\n\t" "vpst\n\t" "vldrwt.u32 %q[x], [%[row], #-4]\n\t"
#define TRAJMICRO_MASK_RIGHT_PREDICATED "vmsr p0, %[right]\n\t" "vpst\n\t" "vldrwt.u32 %q[x], [%[row], #4]\n\t"
#define TRAJMICRO_MASK_ACROSS_BLOCK(load_left, load_right)                                                       \
  __asm__ volatile(TRAJMICRO_MASK_ZERO                                                                \
                   TRAJMICRO_MASK_TAP(load_left) TRAJMICRO_MASK_TAP("vldrw.u32 %q[x], [%[row]]\n\t")      \
                   TRAJMICRO_MASK_TAP(load_right) "add %[row], %[row], %[plane]\n\t"                       \
                   TRAJMICRO_MASK_TAP(load_left) TRAJMICRO_MASK_TAP("vldrw.u32 %q[x], [%[row]]\n\t")      \
                   TRAJMICRO_MASK_TAP(load_right) "add %[row], %[row], %[plane]\n\t"                       \
                   TRAJMICRO_MASK_TAP(load_left) TRAJMICRO_MASK_TAP("vldrw.u32 %q[x], [%[row]]\n\t")      \
                   TRAJMICRO_MASK_TAP(load_right) "add %[row], %[row], %[plane]\n\t"                       \
                   TRAJMICRO_MASK_TAP(load_left) TRAJMICRO_MASK_TAP("vldrw.u32 %q[x], [%[row]]\n\t")      \
                   TRAJMICRO_MASK_TAP(load_right)                                                          \
                   : TRAJMICRO_MASK_OPERANDS, [row] "+&r"(row)                                        \
                   : [plane] "r"(plane_bytes), [left] "r"(kLeftLanes), [right] "r"(kRightLanes)       \
                   : "memory", "p0")
      const bool at_left = c0 == 0, at_right = c0 + 4 == width;
      if (!at_left && !at_right) {
        TRAJMICRO_MASK_ACROSS_BLOCK(TRAJMICRO_MASK_LEFT, TRAJMICRO_MASK_RIGHT);
      } else if (!at_right) {
        TRAJMICRO_MASK_ACROSS_BLOCK(TRAJMICRO_MASK_LEFT_PREDICATED, TRAJMICRO_MASK_RIGHT);
      } else if (!at_left) {
        TRAJMICRO_MASK_ACROSS_BLOCK(TRAJMICRO_MASK_LEFT, TRAJMICRO_MASK_RIGHT_PREDICATED);
      } else {
        TRAJMICRO_MASK_ACROSS_BLOCK(TRAJMICRO_MASK_LEFT_PREDICATED, TRAJMICRO_MASK_RIGHT_PREDICATED);
      }
#undef TRAJMICRO_MASK_ACROSS_BLOCK
#undef TRAJMICRO_MASK_RIGHT_PREDICATED
#undef TRAJMICRO_MASK_LEFT_PREDICATED
#undef TRAJMICRO_MASK_RIGHT
#undef TRAJMICRO_MASK_LEFT
      // clang-format on
      float* out = y + r * width + c0;
      vst1q_f32(out, vaddq_n_f32(a0, b0));
      vst1q_f32(out + plane, vaddq_n_f32(a1, b1));
      vst1q_f32(out + 2 * plane, vaddq_n_f32(a2, b2));
      vst1q_f32(out + 3 * plane, vaddq_n_f32(a3, b3));
    }
  }
}

// Rows [r_begin, r_end)'s 3x1 sums over (ci, kr) from x, kernel rows kKrFirst..kKrEnd - 1 (the
// others lie outside the image: their weights are stepped over), 4 columns at a time, as
// image_across; then y = prelu(y + c31) + x with y holding image_across's c13 + b, the PReLU as max(v, slope * v)
// (helium::Prelu's form; the caller takes only 0 < slope <= 1). One statement per block, taps and
// finish: with the finish in intrinsics GCC 12 spilled the output pointers. One function per
// border case.
template <int kKrFirst, int kKrEnd>
__attribute__((noinline)) void rows_down(const float* __restrict x_image, int plane, int width, int r_begin, int r_end,
                                         const float* __restrict table31, float slope, float* __restrict y) {
  static_assert((kKrFirst == 0 || kKrFirst == 1) && (kKrEnd == 2 || kKrEnd == 3) && kKrEnd - kKrFirst >= 2,
                "the rows a block can skip");
  const int near = width * 4;
  const int far = (plane - (kKrEnd - kKrFirst - 1) * width) * 4;
  const int plane_bytes = plane * 4;
  for (int r = r_begin; r < r_end; ++r) {
    for (int c0 = 0; c0 < width; c0 += 4) {
      float32x4_t a0, a1, a2, a3, x, p0, p1;
      TRAJMICRO_LDM_REGISTERS_4
      const float* table = table31;
      const float* at = x_image + (r + kKrFirst - 1) * width + c0;
      float* out = y + r * width + c0;
      const float* own = x_image + r * width + c0;
// clang-format off
#define TRAJMICRO_MASK_DOWN_TAP(step) \
  TRAJMICRO_MASK_TAP("vldrw.u32 %q[x], [%[at]]\n\t" "add %[at], %[at], %[" step "]\n\t")
#define TRAJMICRO_MASK_SKIP_TAP "add %[table], %[table], #16\n\t"
// Channel a: (c13 + b) + c31, max(v, slope * v), + x; the pointers step on by a plane.
#define TRAJMICRO_MASK_FINISH(a)                   \
  "vldrw.u32 %q[x], [%[out]]\n\t"                  \
  "vadd.f32 %q[" a "], %q[x], %q[" a "]\n\t"       \
  "vmul.f32 %q[p0], %q[" a "], %[slope]\n\t"       \
  "vmaxnm.f32 %q[" a "], %q[" a "], %q[p0]\n\t"    \
  "vldrw.u32 %q[x], [%[own]]\n\t"                  \
  "vadd.f32 %q[" a "], %q[" a "], %q[x]\n\t"       \
  "vstrw.32 %q[" a "], [%[out]]\n\t"               \
  "add %[out], %[out], %[plane]\n\t"               \
  "add %[own], %[own], %[plane]\n\t"
#define TRAJMICRO_MASK_DOWN_BLOCK(channel)                                                     \
  __asm__ volatile(TRAJMICRO_MASK_ZERO channel channel channel channel                         \
                   TRAJMICRO_MASK_FINISH("a0") TRAJMICRO_MASK_FINISH("a1")                     \
                   TRAJMICRO_MASK_FINISH("a2") TRAJMICRO_MASK_FINISH("a3")                     \
                   : TRAJMICRO_MASK_OPERANDS, [at] "+&r"(at), [out] "+&r"(out), [own] "+&r"(own) \
                   : [near] "r"(near), [far] "r"(far), [plane] "r"(plane_bytes), [slope] "r"(slope) \
                   : "memory")
    if constexpr (kKrFirst == 0 && kKrEnd == 3) {
      TRAJMICRO_MASK_DOWN_BLOCK(TRAJMICRO_MASK_DOWN_TAP("near") TRAJMICRO_MASK_DOWN_TAP("near")
                                TRAJMICRO_MASK_DOWN_TAP("far"));
    } else if constexpr (kKrFirst == 1) {
      TRAJMICRO_MASK_DOWN_BLOCK(TRAJMICRO_MASK_SKIP_TAP TRAJMICRO_MASK_DOWN_TAP("near")
                                TRAJMICRO_MASK_DOWN_TAP("far"));
    } else {
      TRAJMICRO_MASK_DOWN_BLOCK(TRAJMICRO_MASK_DOWN_TAP("near") TRAJMICRO_MASK_DOWN_TAP("far")
                                TRAJMICRO_MASK_SKIP_TAP);
    }
#undef TRAJMICRO_MASK_DOWN_BLOCK
#undef TRAJMICRO_MASK_FINISH
#undef TRAJMICRO_MASK_SKIP_TAP
#undef TRAJMICRO_MASK_DOWN_TAP
      // clang-format on
    }
  }
}
#undef TRAJMICRO_MASK_OPERANDS
#undef TRAJMICRO_MASK_ZERO
#undef TRAJMICRO_MASK_TAP

// What every block of one conv3x3_prelu call shares.
struct Conv3x3Rows {
  const float* padded;  // [in_channels * height][kTcnWidth + 2], each row between two zeros
  const float* x;
  int in_channels;
  int height;
  const float* b;
  Prelu prelu;
  bool residual;
  float* y;
};

// The weights of output channels co..co + 5 (the last one repeated when fewer remain) side by side
// per (ci, kr): table[(ci * 3 + kr) * 18 + kc * 6 + k] = w[co + k][ci][kr][kc], so that two LDMs
// of nine load a kernel row's eighteen weights in the order its taps use them. Five gathers per
// (ci, kr), lane j of gather g from offset (j' % 6) * in_channels * 9 + j' / 6 for j' = 4g + j
// (loads, which do not flush); the last one's two spare lanes land past the row and are
// overwritten by the next (the table has two floats of slack).
void conv3x3_sextuple_table(const float* w, int in_channels, int co, int count, float* table) {
  std::uint32_t offsets[20];
  for (int j = 0; j < 20; ++j) {
    const int k = j < 18 ? j % 6 : 0;
    offsets[j] =
        static_cast<std::uint32_t>((co + (k < count ? k : count - 1)) * in_channels * 9 + (j < 18 ? j / 6 : 0));
  }
  const uint32x4_t o0 = vld1q_u32(offsets), o1 = vld1q_u32(offsets + 4), o2 = vld1q_u32(offsets + 8);
  const uint32x4_t o3 = vld1q_u32(offsets + 12), o4 = vld1q_u32(offsets + 16);
  for (int row = 0; row < in_channels * 3; ++row, table += 18) {
    const float* from = w + row * 3;  // w[.][ci][kr][0] for row = ci * 3 + kr
    vst1q_f32(table, vldrwq_gather_shifted_offset_f32(from, o0));
    vst1q_f32(table + 4, vldrwq_gather_shifted_offset_f32(from, o1));
    vst1q_f32(table + 8, vldrwq_gather_shifted_offset_f32(from, o2));
    vst1q_f32(table + 12, vldrwq_gather_shifted_offset_f32(from, o3));
    vst1q_f32(table + 16, vldrwq_gather_shifted_offset_f32(from, o4));
  }
}

// Kernel row kKr's three taps (kc ascending) for 6 output channels x 4 columns: the input vectors
// from the block's centre row, the eighteen weights by two LDMs of nine from the sextuple table,
// which steps on to the next kernel row. Each input vector serves six channels: 41 instructions
// per 144 FLOP (three channels x 8 columns took 43). The first LDM brings tap 0's six weights and
// tap 1's first three, the second tap 1's last three and tap 2's six, so that nine core registers
// serve. Written as inline assembly because GCC 12 spills such a block when it allocates it
// itself (80 stack accesses per 9 taps in an intrinsic version, 0.58 instructions per FLOP); here
// six accumulators, the input and one product fill Helium's eight Q registers. The weights go to
// fixed core registers because an LDM's list must ascend. VMUL by a core register, then VADD:
// the product rounded, then the sum, as in the reference.
template <int kKr>
inline void conv3x3_kernel_row(const float* centre, const float*& table, float32x4_t& a0, float32x4_t& a1,
                               float32x4_t& a2, float32x4_t& a3, float32x4_t& a4, float32x4_t& a5) {
  constexpr int kOffset = (kKr - 1) * (kTcnWidth + 2) * 4;  // bytes from centre to the tap row
  TRAJMICRO_LDM_REGISTERS_9
  float32x4_t x, p;
// clang-format off
#define TRAJMICRO_CONV3X3_PRODUCT(s, a)      \
  "vmul.f32 %q[p], %q[x], %[" s "]\n\t"     \
  "vadd.f32 %q[" a "], %q[" a "], %q[p]\n\t"
#define TRAJMICRO_CONV3X3_LOAD(offset) "vldrw.u32 %q[x], [%[centre], " offset "]\n\t"
#define TRAJMICRO_CONV3X3_LDM "ldm %[table]!, {%[s0], %[s1], %[s2], %[s3], %[s4], %[s5], %[s6], %[s7], %[s8]}\n\t"
  __asm__(
      TRAJMICRO_CONV3X3_LDM
      TRAJMICRO_CONV3X3_LOAD("%[o]")
      TRAJMICRO_CONV3X3_PRODUCT("s0", "a0") TRAJMICRO_CONV3X3_PRODUCT("s1", "a1")
      TRAJMICRO_CONV3X3_PRODUCT("s2", "a2") TRAJMICRO_CONV3X3_PRODUCT("s3", "a3")
      TRAJMICRO_CONV3X3_PRODUCT("s4", "a4") TRAJMICRO_CONV3X3_PRODUCT("s5", "a5")
      TRAJMICRO_CONV3X3_LOAD("%[o] + 4")
      TRAJMICRO_CONV3X3_PRODUCT("s6", "a0") TRAJMICRO_CONV3X3_PRODUCT("s7", "a1")
      TRAJMICRO_CONV3X3_PRODUCT("s8", "a2")
      TRAJMICRO_CONV3X3_LDM
      TRAJMICRO_CONV3X3_PRODUCT("s0", "a3") TRAJMICRO_CONV3X3_PRODUCT("s1", "a4")
      TRAJMICRO_CONV3X3_PRODUCT("s2", "a5")
      TRAJMICRO_CONV3X3_LOAD("%[o] + 8")
      TRAJMICRO_CONV3X3_PRODUCT("s3", "a0") TRAJMICRO_CONV3X3_PRODUCT("s4", "a1")
      TRAJMICRO_CONV3X3_PRODUCT("s5", "a2") TRAJMICRO_CONV3X3_PRODUCT("s6", "a3")
      TRAJMICRO_CONV3X3_PRODUCT("s7", "a4") TRAJMICRO_CONV3X3_PRODUCT("s8", "a5")
           // clang-format on
           : [a0] "+w"(a0), [a1] "+w"(a1), [a2] "+w"(a2), [a3] "+w"(a3), [a4] "+w"(a4), [a5] "+w"(a5), [x] "=&w"(x),
             [p] "=&w"(p), [s0] "=&r"(s0), [s1] "=&r"(s1), [s2] "=&r"(s2), [s3] "=&r"(s3), [s4] "=&r"(s4),
             [s5] "=&r"(s5), [s6] "=&r"(s6), [s7] "=&r"(s7), [s8] "=&r"(s8), [table] "+r"(table)
           : [centre] "r"(centre), [o] "n"(kOffset)
           : "memory");
#undef TRAJMICRO_CONV3X3_LDM
#undef TRAJMICRO_CONV3X3_LOAD
#undef TRAJMICRO_CONV3X3_PRODUCT
}

// 6 output channels (count of them stored) x 4 columns at (r, c0), kernel rows kKrFirst..kKrEnd - 1
// (the others lie outside the image): sums over (ci, kr, kc), then bias, PReLU and the residual.
template <int kKrFirst, int kKrEnd>
void conv3x3_block(const Conv3x3Rows& s, int co, int count, int r, int c0, const float* table) {
  static_assert(kKrFirst >= 0 && kKrFirst <= 1 && kKrEnd >= 2 && kKrEnd <= 3, "the rows a block can skip");
  constexpr int kStride = kTcnWidth + 2;
  float32x4_t a0 = vdupq_n_f32(0.0f), a1 = a0, a2 = a0, a3 = a0, a4 = a0, a5 = a0;
  const float* centre = s.padded + r * kStride + c0;  // channel 0's row r, column c0 - 1
  const int channel_step = s.height * kStride;
  for (int ci = 0; ci < s.in_channels; ++ci, centre += channel_step) {
    // Each kernel row's LDMs step the table on by 18; a row outside the image is stepped over.
    if constexpr (kKrFirst == 0) {
      conv3x3_kernel_row<0>(centre, table, a0, a1, a2, a3, a4, a5);
    } else {
      table += 18;
    }
    conv3x3_kernel_row<1>(centre, table, a0, a1, a2, a3, a4, a5);
    if constexpr (kKrEnd == 3) {
      conv3x3_kernel_row<2>(centre, table, a0, a1, a2, a3, a4, a5);
    } else {
      table += 18;
    }
  }
  const int plane = s.height * kTcnWidth;
  if (count == 6 && s.prelu.max_form()) {
    // All six channels with the maximum-form PReLU (the common case) in one statement: their
    // biases by one LDM, then per channel VADD of the bias, VMUL and VMAXNM, the residual, the
    // store; GCC 12 spent three more instructions per channel on it.
    TRAJMICRO_LDM_REGISTERS_6  // the biases
        const float* bias = s.b + co;
    float* out = s.y + co * plane + r * kTcnWidth + c0;
    const float* own = s.x + co * plane + r * kTcnWidth + c0;
    float32x4_t x, p;
// clang-format off
#define TRAJMICRO_CONV3X3_FINISH(a, bias_register, residual) \
  "vadd.f32 %q[" a "], %q[" a "], %[" bias_register "]\n\t"  \
  "vmul.f32 %q[p], %q[" a "], %[slope]\n\t"                 \
  "vmaxnm.f32 %q[" a "], %q[" a "], %q[p]\n\t"              \
  residual                                                   \
  "vstrw.32 %q[" a "], [%[out]]\n\t"                        \
  "add %[out], %[out], %[plane]\n\t"
#define TRAJMICRO_CONV3X3_RESIDUAL(a) \
  "vldrw.u32 %q[x], [%[own]]\n\t" "vadd.f32 %q[" a "], %q[" a "], %q[x]\n\t" "add %[own], %[own], %[plane]\n\t"
#define TRAJMICRO_CONV3X3_FINISH_ALL(r0, r1, r2, r3, r4, r5)                                                \
  __asm__ volatile("ldm %[bias], {%[b0], %[b1], %[b2], %[b3], %[b4], %[b5]}\n\t"                          \
                   TRAJMICRO_CONV3X3_FINISH("a0", "b0", r0) TRAJMICRO_CONV3X3_FINISH("a1", "b1", r1)       \
                   TRAJMICRO_CONV3X3_FINISH("a2", "b2", r2) TRAJMICRO_CONV3X3_FINISH("a3", "b3", r3)       \
                   TRAJMICRO_CONV3X3_FINISH("a4", "b4", r4) TRAJMICRO_CONV3X3_FINISH("a5", "b5", r5)       \
                   : [a0] "+&w"(a0), [a1] "+&w"(a1), [a2] "+&w"(a2), [a3] "+&w"(a3), [a4] "+&w"(a4),       \
                     [a5] "+&w"(a5), [x] "=&w"(x), [p] "=&w"(p), [b0] "=&r"(s0), [b1] "=&r"(s1),           \
                     [b2] "=&r"(s2), [b3] "=&r"(s3), [b4] "=&r"(s4), [b5] "=&r"(s5), [out] "+&r"(out),     \
                     [own] "+&r"(own)                                                                       \
                   : [bias] "r"(bias), [slope] "r"(s.prelu.slope()), [plane] "r"(plane * 4)                \
                   : "memory")
    if (s.residual) {
      TRAJMICRO_CONV3X3_FINISH_ALL(TRAJMICRO_CONV3X3_RESIDUAL("a0"), TRAJMICRO_CONV3X3_RESIDUAL("a1"),
                                   TRAJMICRO_CONV3X3_RESIDUAL("a2"), TRAJMICRO_CONV3X3_RESIDUAL("a3"),
                                   TRAJMICRO_CONV3X3_RESIDUAL("a4"), TRAJMICRO_CONV3X3_RESIDUAL("a5"));
    } else {
      TRAJMICRO_CONV3X3_FINISH_ALL("", "", "", "", "", "");
    }
#undef TRAJMICRO_CONV3X3_FINISH_ALL
#undef TRAJMICRO_CONV3X3_RESIDUAL
#undef TRAJMICRO_CONV3X3_FINISH
    // clang-format on
    return;
  }
  const float32x4_t sums[6] = {a0, a1, a2, a3, a4, a5};
  for (int k = 0; k < count; ++k) {
    const int at = (co + k) * plane + r * kTcnWidth + c0;
    float32x4_t v = s.prelu(vaddq_n_f32(sums[k], s.b[co + k]));
    if (s.residual) v = vaddq_f32(v, vld1q_f32(s.x + at));
    vst1q_f32(s.y + at, v);
  }
}
}  // namespace

bool asymmetric_conv(const float* x, int channels, int height, int width, const float* w31, const float* w13,
                     const float* b13, float slope, float* y) {
  constexpr int kC = kMaskChannels;
  // row_down's PReLU form holds for these slopes only (helium::Prelu).
  const bool max_form_prelu = slope > 0.0f && slope <= 1.0f;
  if (channels != kC || height < 2 || width % 4 != 0 || width > kMaxRowLength || !max_form_prelu) return false;
  const FlushCheck check;
  const int plane = height * width;
  float table31[kC * 3 * kC], table13[kC * 3 * kC];
  four_channel_table(w31, table31);
  four_channel_table(w13, table13);
  image_across(x, plane, height, width, table13, b13, y);
  rows_down<1, 3>(x, plane, width, 0, 1, table31, slope, y);
  rows_down<0, 3>(x, plane, width, 1, height - 1, table31, slope, y);
  rows_down<0, 2>(x, plane, width, height - 1, height, table31, slope, y);
  return !check.flushed();
}

bool conv3x3_prelu(const float* x, int in_channels, int height, int width, const float* w, const float* b,
                   int out_channels, float slope, bool residual, float* y) {
  constexpr int kW = kTcnWidth;
  if (width != kW || height < 2 || in_channels * height > kHeliumPaddedRows || in_channels > kConv3x3TableChannels)
    return false;
  const FlushCheck check;
  float padded[kHeliumPaddedRows][kW + 2];
  for (int row = 0; row < in_channels * height; ++row) {
    padded[row][0] = 0.0f;
    for (int c = 0; c < kW; c += 4) vst1q_f32(&padded[row][1 + c], vld1q_f32(x + row * kW + c));
    padded[row][kW + 1] = 0.0f;
  }
  const Conv3x3Rows rows{&padded[0][0], x, in_channels, height, b, Prelu(slope), residual, y};
  float table[kConv3x3TableChannels * 3 * 18 + 2];  // two floats of slack (conv3x3_sextuple_table)
  for (int co = 0; co < out_channels; co += 6) {
    const int count = out_channels - co < 6 ? out_channels - co : 6;
    conv3x3_sextuple_table(w, in_channels, co, count, table);
    for (int r = 0; r < height; ++r) {
      for (int c0 = 0; c0 < kW; c0 += 4) {
        if (r == 0) {
          conv3x3_block<1, 3>(rows, co, count, r, c0, table);
        } else if (r == height - 1) {
          conv3x3_block<0, 2>(rows, co, count, r, c0, table);
        } else {
          conv3x3_block<0, 3>(rows, co, count, r, c0, table);
        }
      }
    }
  }
  return !check.flushed();
}

#undef TRAJMICRO_LDM_REGISTERS_9
#undef TRAJMICRO_LDM_REGISTERS_6
#undef TRAJMICRO_LDM_REGISTERS_4

}  // namespace trajmicro::kernels::helium

// Helium element-wise kernels (helium.hpp). add and axpy in blocks of four Q registers (16 floats),
// then of one (4): a block's results are all computed, FPSCR is read, and they are stored only if
// the block raised no flush; otherwise the block goes through the reference (compiled without
// Helium) from its inputs, which no store has touched yet, so in-place calls (x == y) stay exact.
// The last count % 4 floats take the reference too. copy_rows and zero move bits with integer
// loads and stores (VLDRW, VSTRW), no float instruction: nothing to flush. prelu_in_place stops at
// the first block that raised a flush and says how far it got.
#include "blocks.hpp"

namespace trajmicro::kernels {
namespace ref {  // reference.hpp's declarations (it holds inline float code, which these files avoid)
void add(float* y, const float* x, int count);
void axpy(float* y, float a, const float* x, int count);
}  // namespace ref

namespace helium {
namespace {

// y[i] = op(y[i], x[i]) by blocks: Op::vector on four lanes, Op::scalar (the reference) on a run.
template <class Op>
void by_blocks(float* y, const float* x, int count, Op op) {
  const FlushCheck check;
  int i = 0;
  for (; i + 16 <= count; i += 16) {
    const float32x4_t r0 = op.vector(vld1q_f32(y + i), vld1q_f32(x + i));
    const float32x4_t r1 = op.vector(vld1q_f32(y + i + 4), vld1q_f32(x + i + 4));
    const float32x4_t r2 = op.vector(vld1q_f32(y + i + 8), vld1q_f32(x + i + 8));
    const float32x4_t r3 = op.vector(vld1q_f32(y + i + 12), vld1q_f32(x + i + 12));
    const std::uint32_t flags = fpscr_after(r0, r1, r2, r3);
    if ((flags & kFlushFlags) == 0) {
      vst1q_f32(y + i, r0);
      vst1q_f32(y + i + 4, r1);
      vst1q_f32(y + i + 8, r2);
      vst1q_f32(y + i + 12, r3);
      continue;
    }
    write_fpscr(flags & ~kFlushFlags);
    op.scalar(y + i, x + i, 16);
    write_fpscr(fpscr_after(r0) & ~kFlushFlags);  // what the reference raised is not a flush
  }
  for (; i + 4 <= count; i += 4) {
    const float32x4_t r = op.vector(vld1q_f32(y + i), vld1q_f32(x + i));
    const std::uint32_t flags = fpscr_after(r);
    if ((flags & kFlushFlags) == 0) {
      vst1q_f32(y + i, r);
      continue;
    }
    write_fpscr(flags & ~kFlushFlags);
    op.scalar(y + i, x + i, 4);
    write_fpscr(fpscr_after(r) & ~kFlushFlags);
  }
  if (i < count) op.scalar(y + i, x + i, count - i);
}

struct Add {
  float32x4_t vector(float32x4_t y, float32x4_t x) const { return vaddq_f32(y, x); }
  void scalar(float* y, const float* x, int count) const { ref::add(y, x, count); }
};
struct Axpy {
  float a;
  // The product rounded, then the sum (VMUL then VADD; VFMA would fuse them).
  float32x4_t vector(float32x4_t y, float32x4_t x) const { return vaddq_f32(y, vmulq_n_f32(x, a)); }
  void scalar(float* y, const float* x, int count) const { ref::axpy(y, a, x, count); }
};

}  // namespace

void add(float* y, const float* x, int count) { by_blocks(y, x, count, Add{}); }

void axpy(float* y, float a, const float* x, int count) { by_blocks(y, x, count, Axpy{a}); }

int prelu_in_place(float* y, int count, float slope) {
  const FlushCheck check;
  const Prelu prelu(slope);
  int i = 0;
  for (; i + 16 <= count; i += 16) {
    const float32x4_t r0 = prelu(vld1q_f32(y + i)), r1 = prelu(vld1q_f32(y + i + 4));
    const float32x4_t r2 = prelu(vld1q_f32(y + i + 8)), r3 = prelu(vld1q_f32(y + i + 12));
    if (!store_16_unless_flushed(y + i, r0, r1, r2, r3)) return i;
  }
  for (; i + 4 <= count; i += 4) {
    const float32x4_t r = prelu(vld1q_f32(y + i));
    if (flushed_after(r)) return i;
    vst1q_f32(y + i, r);
  }
  return i;
}

void copy_rows(const float* x, int rows, int cols, int x_row_stride, float* y, int y_row_stride) {
  for (int r = 0; r < rows; ++r) {
    const std::uint32_t* from = reinterpret_cast<const std::uint32_t*>(x + r * x_row_stride);
    std::uint32_t* to = reinterpret_cast<std::uint32_t*>(y + r * y_row_stride);
    int c = 0;
    for (; c + 4 <= cols; c += 4) vst1q_u32(to + c, vld1q_u32(from + c));
    for (; c < cols; ++c) to[c] = from[c];
  }
}

void zero(float* y, int count) {
  std::uint32_t* to = reinterpret_cast<std::uint32_t*>(y);
  const uint32x4_t zeros = vdupq_n_u32(0);
  int i = 0;
  for (; i + 4 <= count; i += 4) vst1q_u32(to + i, zeros);
  for (; i < count; ++i) to[i] = 0;
}

}  // namespace helium
}  // namespace trajmicro::kernels

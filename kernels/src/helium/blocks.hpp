// What the Helium kernels share (kernels/src/helium only: it holds inline Helium float code, which
// no file outside this folder may include; helium.hpp says why).
#pragma once

#include <arm_mve.h>

#include <cstdint>

#include "helium.hpp"

namespace trajmicro::kernels::helium {

// v > 0 ? v : slope * v, four lanes: VMUL, then VCMP's predicate selects (VPSEL). (An inline
// assembly version, which would spare GCC 12's moves of the predicate through a core register,
// made GCC 12 fail with an internal compiler error in reload.)
inline float32x4_t prelu4(float32x4_t v, float slope) {
  return vpselq_f32(v, vmulq_n_f32(v, slope), vcmpgtq_n_f32(v, 0.0f));
}

// max(v, slope * v): prelu4's bits for 0 < slope <= 1 (see Prelu).
inline float32x4_t max_form_prelu(float32x4_t v, float slope) { return vmaxnmq_f32(v, vmulq_n_f32(v, slope)); }
template <class... V>
inline void max_form_prelu_all(float slope, V&... v) {
  ((v = max_form_prelu(v, slope)), ...);
}

// One call's PReLU. For 0 < slope <= 1 it is max(v, slope * v) by VMAXNM, the same bits as
// prelu4's (for v > 0 the rounded slope * v is at most v, for v < 0 at least v; zeros keep their
// sign; infinities and NaNs give what prelu4 gives, the reason slope 0 is left out), and no
// predicate to move.
class Prelu {
 public:
  explicit Prelu(float slope) : slope_(slope), max_form_(slope > 0.0f && slope <= 1.0f) {}
  float32x4_t operator()(float32x4_t v) const { return max_form_ ? max_form_prelu(v, slope_) : prelu4(v, slope_); }
  // For kernels that write the maximum form themselves.
  bool max_form() const { return max_form_; }
  float slope() const { return slope_; }

 private:
  float slope_;
  bool max_form_;
};

// Lane q: the float at addresses[q] + 4, the addresses moved on by one float (a gather with
// writeback). Inline assembly: GCC 12's vldrwq_gather_base_wb_f32 emits a second gather for the
// writeback.
inline float32x4_t gather_next_float(uint32x4_t& addresses) {
  float32x4_t v;
  __asm__ volatile("vldrw.u32 %q[v], [%q[addresses], #4]!" : [v] "=&w"(v), [addresses] "+w"(addresses) : : "memory");
  return v;
}

// FPSCR once a block's results exist: they are the asm's inputs, so their instructions come
// before the read; the "memory" clobber keeps the block's stores after it.
inline std::uint32_t fpscr_after(float32x4_t r0, float32x4_t r1, float32x4_t r2, float32x4_t r3) {
  std::uint32_t v;
  __asm__ volatile("vmrs %0, fpscr" : "=r"(v) : "w"(r0), "w"(r1), "w"(r2), "w"(r3) : "memory");
  return v;
}
inline std::uint32_t fpscr_after(float32x4_t r0) { return fpscr_after(r0, r0, r0, r0); }
inline bool flushed_after(float32x4_t r0, float32x4_t r1, float32x4_t r2, float32x4_t r3) {
  return (fpscr_after(r0, r1, r2, r3) & kFlushFlags) != 0;
}
inline bool flushed_after(float32x4_t r0) { return (fpscr_after(r0) & kFlushFlags) != 0; }
// Stores r0..r3 at y, y + 4, y + 8, y + 12 unless the block raised a flush; whether it stored them.
inline bool store_16_unless_flushed(float* y, float32x4_t r0, float32x4_t r1, float32x4_t r2, float32x4_t r3) {
  if (flushed_after(r0, r1, r2, r3)) return false;
  vst1q_f32(y, r0);
  vst1q_f32(y + 4, r1);
  vst1q_f32(y + 8, r2);
  vst1q_f32(y + 12, r3);
  return true;
}
inline void write_fpscr(std::uint32_t v) { __asm__ volatile("vmsr fpscr, %0" : : "r"(v) : "memory"); }
// Drops the flush flags raised so far (after a flushed block that the caller recomputes).
inline void clear_flush() { write_fpscr(fpscr_after(vdupq_n_f32(0.0f)) & ~kFlushFlags); }

}  // namespace trajmicro::kernels::helium

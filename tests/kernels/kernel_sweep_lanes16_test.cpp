// The kernel sweep (kernel_sweep.inc) on the 16-lane (AVX-512) code paths of the hand-tuned
// kernels, built on this machine as namespace lanes16 (kernels/CMakeLists.txt): the compiler splits
// each 16-lane operation where the machine's vectors are narrower, so the bits of the code that an
// x86-64-v4 build runs are checked here too.
#define TRAJMICRO_FAST_NAMESPACE lanes16
#include "trajmicro/kernels/fast.hpp"

#define SWEEP_SUITE KernelSweepLanes16
#include "kernel_sweep.inc"

// The 16-lane paths name themselves: avx512 in an AVX-512 build, lanes16 in a narrower one (x86-64
// only: kernels/CMakeLists.txt).
TEST(KernelSweepLanes16, VariantName) {
#if defined(__AVX512F__)
  EXPECT_STREQ(trajmicro::kernels::lanes16::variant_name(), "lanes16__avx512");
#else
  EXPECT_STREQ(trajmicro::kernels::lanes16::variant_name(), "lanes16__lanes16");
#endif
}

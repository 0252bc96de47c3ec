// The kernel sweep (kernel_sweep.inc) on the 16-lane (AVX-512) code paths of the hand-tuned
// kernels, built on this machine as namespace lanes16 (kernels/CMakeLists.txt): the compiler splits
// each 16-lane operation where the machine's vectors are narrower, so the bits of the code that an
// x86-64-v4 build runs are checked here too.
#define TRAJMICRO_FAST_NAMESPACE lanes16
#include "trajmicro/kernels/fast.hpp"

#define SWEEP_SUITE KernelSweepLanes16
#include "kernel_sweep.inc"

// The 16-lane paths name themselves (lanes16, or avx512 where the build machine has AVX-512); a
// target without float SIMD has no vector paths, so there it is the scalar build.
TEST(KernelSweepLanes16, VariantName) {
  const std::string name = trajmicro::kernels::lanes16::variant_name();
#if defined(__AVX512F__)
  EXPECT_EQ(name, "lanes16__avx512");
#elif defined(__SSE2__) || defined(__ARM_NEON)
  EXPECT_EQ(name, "lanes16__lanes16");
#else
  EXPECT_EQ(name.rfind("lanes16__", 0), 0u) << name;
#endif
}

// The kernel sweep (kernel_sweep.inc) on the scalar-target (Cortex-M) code paths of the hand-tuned
// kernels, built on this machine as namespace scalar_blocks (kernels/CMakeLists.txt).
#define TRAJMICRO_FAST_NAMESPACE scalar_blocks
#include "trajmicro/kernels/fast.hpp"

#define SWEEP_SUITE KernelSweepScalarBlocks
#include "kernel_sweep.inc"

// The Cortex-M paths report themselves as such (bench and test output name the variant).
TEST(KernelSweepScalarBlocks, VariantName) {
  EXPECT_STREQ(trajmicro::kernels::scalar_blocks::variant_name(), "scalar_blocks__scalar");
}

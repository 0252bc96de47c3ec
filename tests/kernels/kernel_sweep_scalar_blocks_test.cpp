// The kernel sweep (kernel_sweep.inc) on the scalar-target (Cortex-M) code paths of the hand-tuned
// kernels, built on this machine as namespace scalar_blocks (kernels/CMakeLists.txt).
#define TRAJMICRO_FAST_NAMESPACE scalar_blocks
#include "trajmicro/kernels/fast.hpp"

#define SWEEP_SUITE KernelSweepScalarBlocks
#include "kernel_sweep.inc"

// The kernel sweep (kernel_sweep.inc) on this machine's code paths of the hand-tuned kernels.
#include "trajmicro/kernels/fast.hpp"

#define SWEEP_SUITE KernelSweepFast
#include "kernel_sweep.inc"

// The hand-tuned kernels against their scalar references on the target itself: every target
// compiles its own loop nests (vector blocks with SIMD, register-sized scalar blocks on the
// Cortex-M parts), so each one's fast == reference is checked where it runs.
#pragma once

#include <cstdint>

namespace trajmicro::target {

// FNV-1a over the fast kernels' outputs on fixed pseudo-random cases (random shapes of every
// kernel in tests/support/kernel_cases.hpp's list), or 0 if any output's bits differ from the
// reference kernel's.
std::uint32_t fast_kernels_digest();
// The same with subnormal inputs (half of each kernel's first input scaled by 2^-140), on each
// tuned kernel's model shape and a random one: the case a flush-to-zero vector unit gets wrong.
std::uint32_t fast_kernels_subnormal_digest();
// The same with the whole first input subnormal and the bias zero, so that the outputs are mostly
// subnormal: each flush check's own test (with half the input subnormal, many kernels' outputs stay
// normal numbers, whose bits a flushed term does not change).
std::uint32_t fast_kernels_subnormal_outputs_digest();
// Both for the element-wise kernels (their own list in kernel_cases.hpp).
std::uint32_t fast_elementwise_digest();

}  // namespace trajmicro::target

// Instruction counter for bare-metal images on QEMU run with `-icount shift=0`: virtual time then
// advances 1 ns per executed instruction, so a timer clocked at F MHz ticks once per 1000/F
// instructions. Cortex-M (mps2 boards): SysTick on the 25 MHz processor clock, 40 instructions per
// tick (checked on these boards under QEMU; toolchains/README.md). aarch64 (virt board): the generic timer's virtual
// count at 62.5 MHz, 16 instructions per tick. Counts are exact and repeatable - an emulator's instruction count, not a
// cycle count of real silicon.
#pragma once

#include <cstdint>

namespace trajmicro::target {

#if defined(__aarch64__)
inline constexpr std::uint32_t kInstructionsPerTick = 16;
#else
inline constexpr std::uint32_t kInstructionsPerTick = 40;
#endif

// Starts counting from zero.
void counter_start();
// Instructions executed since counter_start(), in units of kInstructionsPerTick.
std::uint64_t counter_ticks();

}  // namespace trajmicro::target

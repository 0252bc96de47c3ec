// Instruction counter for bare-metal images on QEMU run with `-icount shift=0`: virtual time then
// advances 1 ns per executed instruction, so a timer clocked at F MHz ticks once per 1000/F
// instructions. Cortex-M: SysTick on the processor clock, 25 MHz on the mps2 boards (40
// instructions per tick) and 32 MHz on mps3-an547 (31.25: a count is then exact to within one tick);
// checked on these boards under QEMU, toolchains/README.md. aarch64 (virt board): the generic timer's virtual
// count at 62.5 MHz, 16 instructions per tick. Counts are exact and repeatable - an emulator's instruction count, not a
// cycle count of real silicon.
#pragma once

#include <cstdint>

namespace trajmicro::target {

#if defined(__aarch64__)
inline constexpr double kInstructionsPerTick = 16;
#else
// The board's processor clock (cmake/BareMetal.cmake, from the toolchain file).
inline constexpr double kInstructionsPerTick = 1000.0 / TRAJMICRO_BOARD_CLOCK_MHZ;
#endif

// Starts counting from zero.
void counter_start();
// Instructions executed since counter_start(), in units of kInstructionsPerTick.
std::uint64_t counter_ticks();

}  // namespace trajmicro::target

// Instruction counter for bare-metal images on QEMU's mps2 boards run with `-icount shift=0`:
// virtual time then advances 1 ns per executed instruction, and SysTick, clocked from the 25 MHz
// processor clock, ticks once per 40 instructions (../shared/docs/FIRMWARE.md). Counts are exact
// and repeatable - an emulator's instruction count, not a cycle count of real silicon.
#pragma once

#include <cstdint>

namespace trajmicro::target {

inline constexpr std::uint32_t kInstructionsPerTick = 40;

// Starts SysTick from zero (24-bit down-counter; its wrap interrupt extends it to 64 bits).
void counter_start();
// Instructions executed since counter_start(), in units of kInstructionsPerTick.
std::uint64_t counter_ticks();

}  // namespace trajmicro::target

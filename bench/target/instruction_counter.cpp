#include "instruction_counter.hpp"

namespace trajmicro::target {

#if defined(__aarch64__)

namespace {
std::uint64_t g_start = 0;
std::uint64_t virtual_count() {
  std::uint64_t v;
  __asm__ volatile("isb\n\tmrs %0, cntvct_el0" : "=r"(v) : : "memory");  // isb: no early read
  return v;
}
}  // namespace

void counter_start() {
  // Start on a tick edge, as the SysTick version does, so the phase of the first tick is fixed.
  const std::uint64_t now = virtual_count();
  do {
    g_start = virtual_count();
  } while (g_start == now);
}
std::uint64_t counter_ticks() { return virtual_count() - g_start; }

#else

namespace {

// SysTick registers (Armv7-M architecture reference manual, B3.3).
volatile std::uint32_t* const kSysTickCsr = reinterpret_cast<volatile std::uint32_t*>(0xE000E010u);
volatile std::uint32_t* const kSysTickRvr = reinterpret_cast<volatile std::uint32_t*>(0xE000E014u);
volatile std::uint32_t* const kSysTickCvr = reinterpret_cast<volatile std::uint32_t*>(0xE000E018u);
constexpr std::uint32_t kReload = 0x00FFFFFFu;
constexpr std::uint32_t kCsrEnable = 1u << 0, kCsrTickInt = 1u << 1, kCsrProcessorClock = 1u << 2;

volatile std::uint32_t g_wraps = 0;

}  // namespace

void counter_start() {
  *kSysTickCsr = 0;
  *kSysTickRvr = kReload;
  *kSysTickCvr = 0;  // any write clears the counter; it reloads on the next tick
  *kSysTickCsr = kCsrEnable | kCsrTickInt | kCsrProcessorClock;
  while (*kSysTickCvr == 0) {
  }  // wait for that reload, so counting starts from kReload
  g_wraps = 0;
}

std::uint64_t counter_ticks() {
  std::uint32_t wraps, current;
  do {  // a wrap between the two reads would pair a stale count with a fresh value
    wraps = g_wraps;
    current = *kSysTickCvr;
  } while (wraps != g_wraps);
  return static_cast<std::uint64_t>(wraps) * (kReload + 1u) + (kReload - current);
}

#endif

}  // namespace trajmicro::target

#if !defined(__aarch64__)
// The 24-bit SysTick wraps every 2^24 ticks; its interrupt extends the count.
extern "C" void SysTick_Handler() { trajmicro::target::g_wraps = trajmicro::target::g_wraps + 1u; }
#endif

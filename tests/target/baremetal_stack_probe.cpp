// Checks the stack high-water mark of the startup code: after a function that touches a 16 KiB
// local buffer, the mark must be at least 16 KiB and not far above it.
#include <cstdint>
#include <cstdio>

#include "cortex-m-board.h"

namespace {

constexpr std::uint32_t kProbeBytes = 16384;

__attribute__((noinline)) std::uint32_t touch_stack() {
  volatile std::uint8_t buffer[kProbeBytes];
  for (std::uint32_t i = 0; i < kProbeBytes; ++i) buffer[i] = static_cast<std::uint8_t>(i);
  std::uint32_t sum = 0;
  for (std::uint32_t i = 0; i < kProbeBytes; i += 509) sum += buffer[i];
  return sum;
}

}  // namespace

int main() {
  const std::uint32_t before = trajmicro_stack_high_water_bytes();
  const std::uint32_t sum = touch_stack();
  const std::uint32_t after = trajmicro_stack_high_water_bytes();
  // printf itself needs ~2 KiB of stack; allow 4 KiB above the probe for it and the frames.
  const bool ok = after >= kProbeBytes && after <= kProbeBytes + 4096 && before < kProbeBytes;
  std::printf("stack high-water before %u, after a %u-byte frame %u (checksum %u): %s\n", static_cast<unsigned>(before),
              static_cast<unsigned>(kProbeBytes), static_cast<unsigned>(after), static_cast<unsigned>(sum),
              ok ? "ok" : "FAIL");
  return ok ? 0 : 1;
}

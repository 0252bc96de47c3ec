// Runner of the target checks on any target: prints each digest (stdout; semihosting on bare metal)
// and exits with the number of mismatches (QEMU passes the exit code on, so ctest sees it).
#include <cstdio>

#include "target_checks.hpp"

#ifdef TRAJMICRO_CORTEX_M
#include "cortex-m-board.h"
#endif

int main() {
  int count = 0;
  const trajmicro::target::Check* checks = trajmicro::target::all_checks(&count);
  int failures = 0;
  for (int i = 0; i < count; ++i) {
    const unsigned got = checks[i].digest();
    const bool ok = got == checks[i].expected;
    failures += ok ? 0 : 1;
    std::printf("%s %-20s 0x%08x (expected 0x%08x)\n", ok ? "ok  " : "FAIL", checks[i].name, got,
                static_cast<unsigned>(checks[i].expected));
  }
#ifdef TRAJMICRO_CORTEX_M
  std::printf("stack high-water %u of %u bytes\n", static_cast<unsigned>(trajmicro_stack_high_water_bytes()),
              static_cast<unsigned>(trajmicro_stack_reserved_bytes()));
#endif
  if (failures == 0) std::printf("all %d checks ok\n", count);
  return failures;
}

// Proves that a failing bare-metal run reaches ctest as a failure and never hangs the emulator:
// built twice, once returning a nonzero status from main and once executing an undefined
// instruction (a fault, which the board's exception handler turns into exit status 101).
#include <cstdio>

int main() {
#ifdef TRAJMICRO_FAULT
  std::printf("executing an undefined instruction\n");
  __asm volatile("udf #0");
  return 0;
#else
  std::printf("returning 3\n");
  return 3;
#endif
}

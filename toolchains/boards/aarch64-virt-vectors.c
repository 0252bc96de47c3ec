/* Exception vectors for the aarch64 virt board. picolibc 1.8's crt0 installs none, so a fault
   would jump through VBAR_EL1 = 0 and hang the emulator; with these, every exception ends the run
   with status 101 over semihosting, as the Cortex-M fault handler does. */
#include <stdlib.h>

void trajmicro_exception_entry(void) { _Exit(101); }

/* 16 entries (4 exception kinds x 4 origins), 128 bytes each, the table 2 KiB aligned. */
__asm__(
    ".section .text.trajmicro_vectors,\"ax\"\n"
    ".balign 2048\n"
    ".global trajmicro_vectors\n"
    "trajmicro_vectors:\n"
    ".rept 16\n"
    "  b trajmicro_exception_entry\n"
    "  .balign 128\n"
    ".endr\n"
    ".text\n");

extern char trajmicro_vectors[];

/* Runs from __libc_init_array, before main. */
__attribute__((constructor)) static void install_vectors(void) {
  __asm__ volatile("msr vbar_el1, %0\n\tisb" : : "r"(trajmicro_vectors) : "memory");
}

/* Startup code for the Cortex-M boards: vector table, reset handler, fault handler. The reset
   handler brings the C runtime up by hand (the images link with -nostartfiles): copy .data, zero
   .bss, enable the FPU, run static constructors, open the semihosting streams, call main, and pass
   main's result to exit(), which QEMU turns into its own exit status. */
#include <stdint.h>
#include <stdlib.h>

#include "cortex-m-board.h"

extern uint32_t __data_load[], __data_start[], __data_end[], __bss_start[], __bss_end[], __stack_top[], __stack_limit[];
extern int main(void);
extern void __libc_init_array(void);
extern void initialise_monitor_handles(void);

void Reset_Handler(void);
void Fault_Handler(void);
/* Weak: an image that uses SysTick (the instruction counter) defines its own. */
void SysTick_Handler(void) __attribute__((weak, alias("Fault_Handler")));

/* newlib's __libc_init_array calls _init and exit calls _fini; with -nostartfiles nothing else
   provides them. */
void _init(void) {}
void _fini(void) {}

/* Initial stack pointer, then the 15 system exception handlers (no device interrupts are used). */
struct VectorTable {
  uint32_t* initial_sp;
  void (*handlers[15])(void);
};

__attribute__((section(".vectors"), used)) const struct VectorTable vector_table = {
    __stack_top,
    {Reset_Handler, Fault_Handler /* NMI */, Fault_Handler /* HardFault */, Fault_Handler /* MemManage */,
     Fault_Handler /* BusFault */, Fault_Handler /* UsageFault */, 0, 0, 0, 0, Fault_Handler /* SVCall */,
     Fault_Handler /* DebugMonitor */, 0, Fault_Handler /* PendSV */, SysTick_Handler}};

/* The stack is painted with this word at reset; the lowest overwritten word is the high-water mark. */
#define STACK_PAINT 0xA5A5A5A5u

uint32_t trajmicro_stack_high_water_bytes(void) {
  const uint32_t* p = __stack_limit;
  while (p < __stack_top && *p == STACK_PAINT) ++p;
  return (uint32_t)((uintptr_t)__stack_top - (uintptr_t)p);
}

/* Paints the unused stack again (below the caller's frame, with the same 64-byte margin), so the
 * next high-water reading measures from here on: the caller's depth plus what it calls next. */
__attribute__((noinline)) void trajmicro_stack_repaint(void) {
  uint32_t* sp;
  __asm volatile("mov %0, sp" : "=r"(sp));
  for (uint32_t* p = __stack_limit; p < sp - 16; ++p) *p = STACK_PAINT;
}

uint32_t trajmicro_stack_reserved_bytes(void) { return (uint32_t)((uintptr_t)__stack_top - (uintptr_t)__stack_limit); }

void Reset_Handler(void) {
  /* Paint the stack below this function's own frame (a 64-byte margin keeps it clear). */
  uint32_t* sp;
  __asm volatile("mov %0, sp" : "=r"(sp));
  for (uint32_t* p = __stack_limit; p < sp - 16; ++p) *p = STACK_PAINT;
  for (uint32_t *src = __data_load, *dst = __data_start; dst < __data_end;) *dst++ = *src++;
  for (uint32_t* dst = __bss_start; dst < __bss_end;) *dst++ = 0u;
  /* CPACR: full access to coprocessors 10 and 11 (the FPU) before the first float instruction. */
  volatile uint32_t* const cpacr = (volatile uint32_t*)0xE000ED88u;
  *cpacr |= 0xFu << 20;
  __asm volatile("dsb\n\tisb" ::: "memory");
  __libc_init_array();
  initialise_monitor_handles();
  exit(main());
}

/* Any fault ends the run with a distinctive status instead of hanging the emulator. */
void Fault_Handler(void) { _Exit(101); }

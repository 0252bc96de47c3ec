/* Services of the Cortex-M startup code (cortex-m-startup.c) to bare-metal images. */
#ifndef TRAJMICRO_CORTEX_M_BOARD_H
#define TRAJMICRO_CORTEX_M_BOARD_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Deepest stack use since reset, in bytes (the stack is painted at reset; measured, not estimated). */
uint32_t trajmicro_stack_high_water_bytes(void);
/* Paints the unused stack again: later high-water readings measure the deepest use from the
 * caller's frame on (the frames above it included), not since reset. */
void trajmicro_stack_repaint(void);
/* Size of the stack region the linker script reserves. */
uint32_t trajmicro_stack_reserved_bytes(void);

#ifdef __cplusplus
}
#endif

#endif

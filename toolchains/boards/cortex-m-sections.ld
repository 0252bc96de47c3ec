/* Section layout shared by the Cortex-M boards; the board script defines ROM and RAM first, and
   VECTORS: the region the core reads its vector table from at reset (ROM itself, or an alias).
   Symbols used by cortex-m-startup.c: __data_load/__data_start/__data_end (copied at reset),
   __bss_start/__bss_end (zeroed), __stack_top (initial SP), __stack_limit (bottom of the reserved
   stack, painted at reset for the high-water mark); newlib's sbrk grows from `end`. */
ENTRY(Reset_Handler)
__stack_size = 64K;

SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > VECTORS

  .text :
  {
    *(.text*)
    KEEP(*(.init))
    KEEP(*(.fini))
    *(.rodata*)
    . = ALIGN(4);
  } > ROM

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > ROM
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > ROM

  .preinit_array :
  {
    PROVIDE_HIDDEN(__preinit_array_start = .);
    KEEP(*(.preinit_array*))
    PROVIDE_HIDDEN(__preinit_array_end = .);
  } > ROM
  .init_array :
  {
    PROVIDE_HIDDEN(__init_array_start = .);
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array*))
    PROVIDE_HIDDEN(__init_array_end = .);
  } > ROM
  .fini_array :
  {
    PROVIDE_HIDDEN(__fini_array_start = .);
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array*))
    PROVIDE_HIDDEN(__fini_array_end = .);
  } > ROM

  .data :
  {
    . = ALIGN(4);
    __data_start = .;
    *(.data*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > ROM
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) :
  {
    . = ALIGN(4);
    __bss_start = .;
    *(.bss*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM

  . = ALIGN(8);
  end = .;
  PROVIDE(_end = .);

  __stack_top = ORIGIN(RAM) + LENGTH(RAM);
  __stack_limit = __stack_top - __stack_size;
  /* The heap (newlib's sbrk, from `end`) and the stack share what is left; keep room for both. */
  ASSERT(end <= __stack_limit, "RAM overflow: static data leaves no room for the stack")
}

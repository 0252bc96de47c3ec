/* Arm MPS3 FPGA image AN547 (Cortex-M55, SSE-300) as QEMU models it. The core boots with VTOR = 0,
   the ITCM (512 KiB at 0x00000000), which holds the vector table only: the images outgrow it. The
   rest of the image sits in the QSPI flash (8 MiB at 0x28000000, read-only as on the board); SRAM 2
   (4 MiB at 0x21000000) is data, heap, stack. The core runs Secure with the SAU off, so every
   address is Secure and the memory protection controllers, which reset to Secure, let it through. */
MEMORY
{
  ITCM (rx) : ORIGIN = 0x00000000, LENGTH = 512K
  ROM (rx)  : ORIGIN = 0x28000000, LENGTH = 8M
  RAM (rwx) : ORIGIN = 0x21000000, LENGTH = 4M
}
REGION_ALIAS("VECTORS", ITCM);
INCLUDE cortex-m-sections.ld

/* Arm MPS2 FPGA image AN386 (Cortex-M4) as QEMU models it: ZBT SSRAM1 (4 MiB) at 0x00000000
   holds the image, vector table first; ZBT SSRAM2/3 (4 MiB) at 0x20000000 is data, heap, stack. */
MEMORY
{
  ROM (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
REGION_ALIAS("VECTORS", ROM);
INCLUDE cortex-m-sections.ld

# Cortex-M7 with the single-precision FPv5 (as on STM32F7-class parts), run on QEMU's mps2-an500.
set(TRAJMICRO_CPU_FLAGS "-mcpu=cortex-m7 -mthumb -mfloat-abi=hard -mfpu=fpv5-sp-d16")
set(TRAJMICRO_BOARD mps2-an500)
set(TRAJMICRO_BOARD_CLOCK_MHZ 25)
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
# Its scalar kernel blocks multiply-accumulate with VMLA.F32 (product and sum each rounded, so the
# bits of VMUL then VADD); not on Cortex-M4, where VMLA takes 3 cycles against 2 (docs/firmware.md).
set(TRAJMICRO_KERNEL_MAC vmla CACHE STRING "multiply-accumulate of the scalar kernel blocks (kernels/CMakeLists.txt)")

# Cortex-M55 (Armv8.1-M with Helium, the M-profile vector extension, and the FPv5 FPU), run on
# QEMU's mps3-an547 board. Helium's float instructions are left out (+nomve.fp): the architecture
# runs them with the standard FPSCR value, which flushes subnormal inputs and results to zero,
# where the scalar FPU and every other target keep them (docs/firmware.md, "Helium"). Integer
# Helium stays on.
set(TRAJMICRO_CPU_FLAGS "-mcpu=cortex-m55+nomve.fp -mthumb -mfloat-abi=hard")
set(TRAJMICRO_BOARD mps3-an547)
set(TRAJMICRO_BOARD_CLOCK_MHZ 32)
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)

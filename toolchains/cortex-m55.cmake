# Cortex-M55 (Armv8.1-M with Helium, the M-profile vector extension, and the FPv5 FPU), run on
# QEMU's mps3-an547 board. Helium's float instructions are left out of the image (+nomve.fp): the
# architecture runs them with the standard FPSCR value, which flushes subnormal inputs and results
# to zero, where the scalar FPU and every other target keep them (docs/firmware.md, "Cortex-M55
# and Helium"). Integer Helium stays on. Only the Helium kernel files (kernels/src/helium) get the
# float instructions, and each of their calls is checked for a flush.
set(TRAJMICRO_CPU_FLAGS "-mcpu=cortex-m55+nomve.fp -mthumb -mfloat-abi=hard")
set(TRAJMICRO_BOARD mps3-an547)
set(TRAJMICRO_BOARD_CLOCK_MHZ 32)
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
set(TRAJMICRO_KERNEL_VECTOR helium CACHE STRING "vector extension of extra kernel versions (kernels/CMakeLists.txt)")

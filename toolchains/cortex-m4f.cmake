# Cortex-M4F (single-precision FPv4), run on QEMU's mps2-an386 board.
set(TRAJMICRO_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
set(TRAJMICRO_BOARD mps2-an386)
set(TRAJMICRO_BOARD_CLOCK_MHZ 25)
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)

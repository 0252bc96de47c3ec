# Cortex-M7 with the single-precision FPv5 (as on STM32F7-class parts), run on QEMU's mps2-an500.
set(TRAJMICRO_CPU_FLAGS "-mcpu=cortex-m7 -mthumb -mfloat-abi=hard -mfpu=fpv5-sp-d16")
set(TRAJMICRO_BOARD mps2-an500)
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)

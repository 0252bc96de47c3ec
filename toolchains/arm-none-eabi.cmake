# Shared part of the bare-metal Arm toolchains (Debian gcc-arm-none-eabi + newlib); included by
# cortex-m4f.cmake / cortex-m7.cmake / cortex-m55.cmake after they set TRAJMICRO_CPU_FLAGS,
# TRAJMICRO_BOARD and TRAJMICRO_BOARD_CLOCK_MHZ.
set(TRAJMICRO_CROSS_PREFIX arm-none-eabi)
set(TRAJMICRO_CROSS_PROCESSOR arm)
set(TRAJMICRO_CROSS_ROOT /usr/lib/arm-none-eabi)
include(${CMAKE_CURRENT_LIST_DIR}/bare-metal.cmake)

# Board (startup code and linker script in toolchains/boards/) and how ctest runs an image on it:
# QEMU's mps2 / mps3 board with semihosting for output and the exit code.
set(TRAJMICRO_BOARD ${TRAJMICRO_BOARD} CACHE STRING "bare-metal board (toolchains/boards/<board>.ld)")
set(TRAJMICRO_BOARD_CLOCK_MHZ ${TRAJMICRO_BOARD_CLOCK_MHZ} CACHE STRING "the board's processor clock as QEMU models it (SysTick's count)")
set(TRAJMICRO_BOARD_EMULATOR qemu-system-arm;-M;${TRAJMICRO_BOARD};-nographic;-semihosting)
set(CMAKE_CROSSCOMPILING_EMULATOR ${TRAJMICRO_BOARD_EMULATOR};-kernel)

# Shared part of the bare-metal Arm toolchains (Debian gcc-arm-none-eabi + newlib); included by
# cortex-m4f.cmake / cortex-m7.cmake after they set TRAJMICRO_CPU_FLAGS and TRAJMICRO_BOARD.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
# No OS to link a test executable against during compiler checks.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# Sections per function/object so the linker drops what the image does not reach.
set(CMAKE_C_FLAGS_INIT "${TRAJMICRO_CPU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${TRAJMICRO_CPU_FLAGS} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-Wl,--gc-sections")

set(CMAKE_FIND_ROOT_PATH /usr/lib/arm-none-eabi)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Board (startup code and linker script in toolchains/boards/) and how ctest runs an image on it:
# QEMU's mps2 board with semihosting for output and the exit code.
set(TRAJMICRO_BOARD ${TRAJMICRO_BOARD} CACHE STRING "bare-metal board (toolchains/boards/<board>.ld)")
set(TRAJMICRO_BOARD_EMULATOR qemu-system-arm;-M;${TRAJMICRO_BOARD};-nographic;-semihosting)
set(CMAKE_CROSSCOMPILING_EMULATOR ${TRAJMICRO_BOARD_EMULATOR};-kernel)

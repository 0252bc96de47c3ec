# Bare-metal 64-bit Arm (Cortex-A53) on QEMU's `virt` board: Debian's aarch64-linux-gnu-g++ with
# picolibc (Debian picolibc-aarch64-linux-gnu) and its semihosting crt0 for output and the exit
# code. Used for exact instruction counts under -icount (bench/target); qemu-user cannot count.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# picolibc.specs puts picolibc's headers first and links its crt0 and libc instead of glibc's.
set(TRAJMICRO_CPU_FLAGS "-mcpu=cortex-a53 --specs=picolibc.specs")
set(CMAKE_C_FLAGS_INIT "${TRAJMICRO_CPU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${TRAJMICRO_CPU_FLAGS} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-Wl,--gc-sections")

set(CMAKE_FIND_ROOT_PATH /usr/lib/picolibc/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

set(TRAJMICRO_BOARD qemu-virt-aarch64 CACHE STRING "bare-metal board")
# QEMU's virt board has RAM from 0x40000000; -nic none: no network device (and no EFI ROM needed).
set(TRAJMICRO_BOARD_EMULATOR qemu-system-aarch64;-M;virt;-cpu;cortex-a53;-nic;none;-nographic;-semihosting)
set(CMAKE_CROSSCOMPILING_EMULATOR ${TRAJMICRO_BOARD_EMULATOR};-kernel)

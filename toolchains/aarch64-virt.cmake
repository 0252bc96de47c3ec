# Bare-metal 64-bit Arm (Cortex-A53) on QEMU's `virt` board: Debian's aarch64-linux-gnu-g++ with
# picolibc (Debian picolibc-aarch64-linux-gnu) and its semihosting crt0 for output and the exit
# code. Used for exact instruction counts under -icount (bench/target); qemu-user cannot count.
set(TRAJMICRO_CROSS_PREFIX aarch64-linux-gnu)
set(TRAJMICRO_CROSS_PROCESSOR aarch64)
set(TRAJMICRO_CROSS_ROOT /usr/lib/picolibc/aarch64-linux-gnu)
# picolibc.specs puts picolibc's headers first and links its crt0 and libc instead of glibc's.
# -fno-tree-loop-distribute-patterns: picolibc-aarch64's memset and memcpy are byte loops (about 4
# instructions per byte), so GCC's replacing our fill and copy loops with calls to them cost 0.36 M
# instructions of a Multiclass-SGCN forward at n = 16 (docs/results.md, issue 19).
set(TRAJMICRO_CPU_FLAGS "-mcpu=cortex-a53 --specs=picolibc.specs -fno-tree-loop-distribute-patterns")
# Debian's libstdc++ for this compiler is configured for glibc: with picolibc only its freestanding
# headers work (<cstdint>, <cstddef>, <cstring>, <cstdio>), not <cstdlib> or <cmath>. Core, kernels
# and generated code use only those.
include(${CMAKE_CURRENT_LIST_DIR}/bare-metal.cmake)

set(TRAJMICRO_BOARD qemu-virt-aarch64 CACHE STRING "bare-metal board")
# QEMU's virt board has RAM from 0x40000000; -nic none: no network device (and no EFI ROM needed).
set(TRAJMICRO_BOARD_EMULATOR qemu-system-aarch64;-M;virt;-cpu;cortex-a53;-nic;none;-nographic;-semihosting)
set(CMAKE_CROSSCOMPILING_EMULATOR ${TRAJMICRO_BOARD_EMULATOR};-kernel)

# 64-bit RISC-V Linux (Debian g++-riscv64-linux-gnu, rv64gc); tests run under qemu-riscv64.
set(TRAJMICRO_CROSS_TRIPLE riscv64-linux-gnu)
set(TRAJMICRO_CROSS_PROCESSOR riscv64)
set(TRAJMICRO_QEMU qemu-riscv64)
include(${CMAKE_CURRENT_LIST_DIR}/linux-cross.cmake)

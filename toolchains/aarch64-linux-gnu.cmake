# 64-bit Arm Linux (Debian g++-aarch64-linux-gnu); tests run under qemu-aarch64.
set(TRAJMICRO_CROSS_TRIPLE aarch64-linux-gnu)
set(TRAJMICRO_CROSS_PROCESSOR aarch64)
set(TRAJMICRO_QEMU qemu-aarch64)
include(${CMAKE_CURRENT_LIST_DIR}/linux-cross.cmake)

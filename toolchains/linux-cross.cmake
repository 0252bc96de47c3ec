# Shared part of the Debian cross toolchains for Linux targets; included by <triple>.cmake after it
# sets TRAJMICRO_CROSS_TRIPLE, TRAJMICRO_CROSS_PROCESSOR and TRAJMICRO_QEMU.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR ${TRAJMICRO_CROSS_PROCESSOR})
set(CMAKE_C_COMPILER ${TRAJMICRO_CROSS_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${TRAJMICRO_CROSS_TRIPLE}-g++)

# Target libraries and headers come only from the cross sysroot, never from the host's /usr; the
# header-only dependencies are wired up by cmake/CrossDependencies.cmake instead of find_package.
set(CMAKE_FIND_ROOT_PATH /usr/${TRAJMICRO_CROSS_TRIPLE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# ctest (and gtest_discover_tests) run the target binaries through qemu-user; -L points the
# emulated dynamic loader at the cross sysroot.
set(CMAKE_CROSSCOMPILING_EMULATOR ${TRAJMICRO_QEMU};-L;/usr/${TRAJMICRO_CROSS_TRIPLE})

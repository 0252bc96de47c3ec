# Shared part of the bare-metal toolchains; included by arm-none-eabi.cmake and aarch64-virt.cmake
# after they set TRAJMICRO_CROSS_PREFIX (compiler prefix), TRAJMICRO_CROSS_PROCESSOR,
# TRAJMICRO_CPU_FLAGS and TRAJMICRO_CROSS_ROOT (the C library's prefix).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR ${TRAJMICRO_CROSS_PROCESSOR})
set(CMAKE_C_COMPILER ${TRAJMICRO_CROSS_PREFIX}-gcc)
set(CMAKE_CXX_COMPILER ${TRAJMICRO_CROSS_PREFIX}-g++)
# No OS to link a test executable against during compiler checks.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# Sections per function/object so the linker drops what the image does not reach; a .su file of
# stack frames beside every object (the footprint report reads them).
set(CMAKE_C_FLAGS_INIT "${TRAJMICRO_CPU_FLAGS} -ffunction-sections -fdata-sections -fstack-usage")
set(CMAKE_CXX_FLAGS_INIT "${TRAJMICRO_CPU_FLAGS} -ffunction-sections -fdata-sections -fstack-usage -fno-exceptions -fno-rtti")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-Wl,--gc-sections")

set(CMAKE_FIND_ROOT_PATH ${TRAJMICRO_CROSS_ROOT})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

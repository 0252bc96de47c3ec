# trajmicro_add_firmware_executable(NAME SOURCE...): a bare-metal image for TRAJMICRO_BOARD.
#  - Cortex-M boards (mps2-an386, mps2-an500, mps3-an547): the project's startup code and the board's
#    linker script (toolchains/boards/), newlib with semihosting (rdimon); TRAJMICRO_BOARD_CLOCK_MHZ
#    (the processor clock, which SysTick counts) comes from the toolchain file. The image can read its measured
#    stack high-water mark (toolchains/boards/cortex-m-board.h; TRAJMICRO_CORTEX_M is defined).
#  - qemu-virt-aarch64: picolibc's semihosting crt0 and linker script, RAM at 0x40000000, plus the
#    project's exception vectors (boards/aarch64-virt-vectors.c).
# Every image gets NAME.map and per-function stack usage (.su files); TRAJMICRO_BARE_METAL is defined.
enable_language(C)
set(TRAJMICRO_BOARD_DIR ${PROJECT_SOURCE_DIR}/toolchains/boards)

if(TRAJMICRO_BOARD MATCHES "^mps[23]-")
  if(NOT EXISTS ${TRAJMICRO_BOARD_DIR}/${TRAJMICRO_BOARD}.ld)
    message(FATAL_ERROR "no linker script for board '${TRAJMICRO_BOARD}' in ${TRAJMICRO_BOARD_DIR}")
  endif()
  add_library(trajmicro_startup OBJECT ${TRAJMICRO_BOARD_DIR}/cortex-m-startup.c)
  set(TRAJMICRO_BOARD_DEFINITIONS TRAJMICRO_BARE_METAL=1 TRAJMICRO_CORTEX_M=1 TRAJMICRO_BOARD_CLOCK_MHZ=${TRAJMICRO_BOARD_CLOCK_MHZ})
  set(TRAJMICRO_BOARD_LINK_OPTIONS -nostartfiles --specs=rdimon.specs -L${TRAJMICRO_BOARD_DIR}
      -T${TRAJMICRO_BOARD_DIR}/${TRAJMICRO_BOARD}.ld)
  set(TRAJMICRO_BOARD_LINK_DEPENDS ${TRAJMICRO_BOARD_DIR}/${TRAJMICRO_BOARD}.ld ${TRAJMICRO_BOARD_DIR}/cortex-m-sections.ld)
elseif(TRAJMICRO_BOARD STREQUAL "qemu-virt-aarch64")
  add_library(trajmicro_startup OBJECT ${TRAJMICRO_BOARD_DIR}/aarch64-virt-vectors.c)
  set(TRAJMICRO_BOARD_DEFINITIONS TRAJMICRO_BARE_METAL=1)
  # 4 MiB for the image, then 16 MiB of RAM for data, heap and a 64 KiB stack.
  # (picolibc.specs itself comes with the compile flags, which the link line repeats.)
  set(TRAJMICRO_BOARD_LINK_OPTIONS --oslib=semihost --crt0=semihost
      -Wl,--defsym=__flash=0x40000000 -Wl,--defsym=__flash_size=0x400000
      -Wl,--defsym=__ram=0x40400000 -Wl,--defsym=__ram_size=0x1000000 -Wl,--defsym=__stack_size=0x10000)
  set(TRAJMICRO_BOARD_LINK_DEPENDS "")
else()
  message(FATAL_ERROR "unknown bare-metal board '${TRAJMICRO_BOARD}'")
endif()
target_compile_options(trajmicro_startup PRIVATE -std=c11)
target_include_directories(trajmicro_startup PUBLIC ${TRAJMICRO_BOARD_DIR})

function(trajmicro_add_firmware_executable name)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:trajmicro_startup>)
  target_compile_options(${name} PRIVATE -fstack-usage)
  target_include_directories(${name} PRIVATE ${TRAJMICRO_BOARD_DIR})
  target_compile_definitions(${name} PRIVATE ${TRAJMICRO_BOARD_DEFINITIONS})
  target_link_options(${name} PRIVATE ${TRAJMICRO_BOARD_LINK_OPTIONS} -Wl,-Map=${name}.map)
  set_target_properties(${name} PROPERTIES SUFFIX .elf LINK_DEPENDS "${TRAJMICRO_BOARD_LINK_DEPENDS}")
endfunction()

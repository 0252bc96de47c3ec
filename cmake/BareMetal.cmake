# trajmicro_add_firmware_executable(NAME SOURCE...): a bare-metal image for TRAJMICRO_BOARD with
# the project's startup code and the board's linker script; newlib with semihosting (rdimon) for
# output and the exit code. Also writes NAME.map and per-function stack usage (.su files); the
# image can read its measured stack high-water mark (toolchains/boards/cortex-m-board.h).
enable_language(C)
set(TRAJMICRO_BOARD_DIR ${PROJECT_SOURCE_DIR}/toolchains/boards)
if(NOT EXISTS ${TRAJMICRO_BOARD_DIR}/${TRAJMICRO_BOARD}.ld)
  message(FATAL_ERROR "no linker script for board '${TRAJMICRO_BOARD}' in ${TRAJMICRO_BOARD_DIR}")
endif()

add_library(trajmicro_startup OBJECT ${TRAJMICRO_BOARD_DIR}/cortex-m-startup.c)
target_compile_options(trajmicro_startup PRIVATE -std=c11)
target_include_directories(trajmicro_startup PUBLIC ${TRAJMICRO_BOARD_DIR})

function(trajmicro_add_firmware_executable name)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:trajmicro_startup>)
  target_compile_options(${name} PRIVATE -fstack-usage)
  target_include_directories(${name} PRIVATE ${TRAJMICRO_BOARD_DIR})
  target_compile_definitions(${name} PRIVATE TRAJMICRO_BARE_METAL=1)
  target_link_options(${name} PRIVATE -nostartfiles --specs=rdimon.specs -L${TRAJMICRO_BOARD_DIR}
                      -T${TRAJMICRO_BOARD_DIR}/${TRAJMICRO_BOARD}.ld -Wl,-Map=${name}.map)
  set_target_properties(${name} PROPERTIES SUFFIX .elf
                        LINK_DEPENDS "${TRAJMICRO_BOARD_DIR}/${TRAJMICRO_BOARD}.ld;${TRAJMICRO_BOARD_DIR}/cortex-m-sections.ld")
endfunction()

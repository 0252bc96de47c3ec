# Instruction counts per call on the bare-metal boards (QEMU -icount, see instruction_counter.hpp).
# ctest runs the image (target.instruction_counter), which fails unless the counter calibrates
# within 1%; scripts/target-bench.sh prints its table.
trajmicro_add_firmware_executable(trajmicro_target_bench bench_main.cpp instruction_counter.cpp)
target_link_libraries(trajmicro_target_bench PRIVATE trajmicro_core trajmicro_firmware_flags)
target_include_directories(trajmicro_target_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME target.instruction_counter
         COMMAND ${TRAJMICRO_BOARD_EMULATOR} -icount shift=0 -kernel $<TARGET_FILE:trajmicro_target_bench>)
set_tests_properties(target.instruction_counter PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "calibration ok.*done")

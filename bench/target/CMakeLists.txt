# Instruction counts per call on the bare-metal boards (QEMU -icount, see instruction_counter.hpp).
# Run with scripts/target-bench.sh; ctest checks that the counter calibrates (within 1%).
trajmicro_add_firmware_executable(trajmicro_target_bench bench_main.cpp instruction_counter.cpp)
target_link_libraries(trajmicro_target_bench PRIVATE trajmicro_core trajmicro_firmware_flags)
target_include_directories(trajmicro_target_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME target.instruction_counter
         COMMAND qemu-system-arm -M ${TRAJMICRO_BOARD} -icount shift=0 -nographic -semihosting
                 -kernel $<TARGET_FILE:trajmicro_target_bench>)
set_tests_properties(target.instruction_counter PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "calibration ok.*done")

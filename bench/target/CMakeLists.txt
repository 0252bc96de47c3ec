# Instruction counts per call on the bare-metal boards (QEMU -icount, see instruction_counter.hpp).
# ctest runs the image (target.instruction_counter), which fails unless the counter calibrates
# within 1%; scripts/target-bench.sh prints its table.
trajmicro_add_firmware_executable(trajmicro_target_bench bench_main.cpp instruction_counter.cpp)
target_link_libraries(trajmicro_target_bench PRIVATE trajmicro_core trajmicro_firmware_flags)
target_include_directories(trajmicro_target_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME target.instruction_counter
         COMMAND ${TRAJMICRO_BOARD_EMULATOR} -icount shift=0 -kernel $<TARGET_FILE:trajmicro_target_bench>)
set_tests_properties(target.instruction_counter PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "calibration ok.*done")

# The generated Multiclass-SGCN (authors' SDD checkpoint, MaxAgents 32) when ../shared has it
# (the model registry, cmake/models.cmake).
trajmicro_model_field(official_spec mcsgcn_sdd_official SPEC)
if(official_spec)
  trajmicro_add_model(target_bench_mcsgcn_32 SPEC ${official_spec} MAX_AGENTS 32)
  # The same model with per-op counting hooks (op_counts.hpp): the forward's ops counted apart.
  trajmicro_add_model(target_bench_mcsgcn_32_ops SPEC ${official_spec} MAX_AGENTS 32)
  target_compile_definitions(target_bench_mcsgcn_32_ops PRIVATE TRAJMICRO_OP_HOOKS="op_counts.hpp")
  if(TRAJMICRO_BOARD_CLOCK_MHZ)  # the hooks read the counter (instruction_counter.hpp)
    target_compile_definitions(target_bench_mcsgcn_32_ops PRIVATE TRAJMICRO_BOARD_CLOCK_MHZ=${TRAJMICRO_BOARD_CLOCK_MHZ})
  endif()
  target_include_directories(target_bench_mcsgcn_32_ops PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(trajmicro_target_bench PRIVATE target_bench_mcsgcn_32 target_bench_mcsgcn_32_ops)
  target_compile_definitions(trajmicro_target_bench PRIVATE TRAJMICRO_BENCH_MCSGCN=1)
endif()

# The generated UniEdge (authors' ETH checkpoint, MaxAgents 32), likewise.
trajmicro_model_field(uniedge_spec uniedge_eth_official SPEC)
if(uniedge_spec)
  trajmicro_add_model(target_bench_uniedge_32 SPEC ${uniedge_spec} MAX_AGENTS 32)
  target_link_libraries(trajmicro_target_bench PRIVATE target_bench_uniedge_32)
  target_compile_definitions(trajmicro_target_bench PRIVATE TRAJMICRO_BENCH_UNIEDGE=1)
endif()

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

# Where the instructions go (scripts/target_profile.py): an image with one forward of each official
# model between profile marks, its models compiled with op marks (profile_marks.hpp). The test runs
# it under QEMU's execution trace, prints each function's and op's instructions, and fails unless
# the trace adds up to the board counter's count of the same segments.
if(official_spec AND uniedge_spec)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  trajmicro_add_firmware_executable(trajmicro_target_profile profile_main.cpp instruction_counter.cpp)
  foreach(family mcsgcn uniedge)
    if(family STREQUAL "mcsgcn")
      set(spec ${official_spec})
    else()
      set(spec ${uniedge_spec})
    endif()
    trajmicro_add_model(target_profile_${family}_32 SPEC ${spec} MAX_AGENTS 32)
    target_compile_definitions(target_profile_${family}_32 PRIVATE TRAJMICRO_OP_HOOKS="profile_marks.hpp")
    target_include_directories(target_profile_${family}_32 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(trajmicro_target_profile PRIVATE target_profile_${family}_32)
  endforeach()
  target_link_libraries(trajmicro_target_profile PRIVATE trajmicro_core trajmicro_firmware_flags)
  target_include_directories(trajmicro_target_profile PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(TRAJMICRO_BOARD MATCHES "^mps")
    set(profile_isa thumb)
  else()
    set(profile_isa a64)
  endif()
  add_test(NAME target.profile
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/target_profile.py
                   --elf $<TARGET_FILE:trajmicro_target_profile> --isa ${profile_isa}
                   -- ${TRAJMICRO_BOARD_EMULATOR} -kernel)
  set_tests_properties(target.profile PROPERTIES TIMEOUT 600)
endif()

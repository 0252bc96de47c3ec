# Bit-exactness checks shared by every target (see target_checks.hpp), built with the firmware
# flags so they compile wherever the core does.
add_library(trajmicro_target_checks STATIC target_checks.cpp model_checks.cpp)
target_include_directories(trajmicro_target_checks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(trajmicro_target_checks PUBLIC trajmicro_core PRIVATE trajmicro_firmware_flags)

# The generated models whose output bits every target must reproduce, at MaxAgents 16: our SGCN
# (weights/) always, Multiclass-SGCN from the authors' checkpoint when ../shared has it.
trajmicro_add_model(target_sgcn_eth_16 SPEC ${PROJECT_SOURCE_DIR}/weights/sgcn_eth.json MAX_AGENTS 16)
target_link_libraries(trajmicro_target_checks PRIVATE target_sgcn_eth_16)
target_compile_definitions(trajmicro_target_checks PRIVATE TRAJMICRO_TARGET_MODEL_SGCN_ETH=1)
if(EXISTS ${PROJECT_SOURCE_DIR}/../shared/checkpoints/multiclass-sgcn-sdd/val_best.safetensors)
  trajmicro_add_model(target_mcsgcn_official_16 SPEC ${PROJECT_SOURCE_DIR}/codegen/specs/mcsgcn_sdd_official.json
                      MAX_AGENTS 16)
  target_link_libraries(trajmicro_target_checks PRIVATE target_mcsgcn_official_16)
  target_compile_definitions(trajmicro_target_checks PRIVATE TRAJMICRO_TARGET_MODEL_MCSGCN_OFFICIAL=1)
endif()
set_target_properties(trajmicro_target_checks PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)

# The runner prints every digest and exits with the number of mismatches. ctest runs it natively,
# through qemu-user (Linux cross presets) or on the QEMU board (bare metal): the toolchain file's
# emulator. The pass pattern proves the checks ran (the line is printed only when all agree).
if(TRAJMICRO_BOARD)
  trajmicro_add_firmware_executable(trajmicro_target_tests target_main.cpp)
else()
  add_executable(trajmicro_target_tests target_main.cpp)
  target_link_libraries(trajmicro_target_tests PRIVATE trajmicro_firmware_flags)
endif()
target_link_libraries(trajmicro_target_tests PRIVATE trajmicro_target_checks)
add_test(NAME target.checks COMMAND trajmicro_target_tests)
set_tests_properties(target.checks PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "all [0-9]+ checks ok")

if(TRAJMICRO_BOARD)
  # The bare-metal harness itself: a nonzero exit and a fault must both fail (WILL_FAIL), quickly (a hang
  # would time out, which fails even a WILL_FAIL test).
  trajmicro_add_firmware_executable(trajmicro_must_fail_exit baremetal_must_fail.cpp)
  trajmicro_add_firmware_executable(trajmicro_must_fail_fault baremetal_must_fail.cpp)
  target_compile_definitions(trajmicro_must_fail_fault PRIVATE TRAJMICRO_FAULT)
  add_test(NAME target.harness_nonzero_exit_fails COMMAND trajmicro_must_fail_exit)
  add_test(NAME target.harness_fault_fails COMMAND trajmicro_must_fail_fault)
  set_tests_properties(target.harness_nonzero_exit_fails target.harness_fault_fails PROPERTIES WILL_FAIL TRUE TIMEOUT 30)

  # The measured stack high-water mark (Cortex-M startup code) sees a known 16 KiB frame.
  if(TRAJMICRO_BOARD MATCHES "^mps2-")
    trajmicro_add_firmware_executable(trajmicro_stack_probe baremetal_stack_probe.cpp)
    add_test(NAME target.stack_high_water COMMAND trajmicro_stack_probe)
    set_tests_properties(target.stack_high_water PROPERTIES TIMEOUT 30)
  endif()
endif()

# The plain-C firmware example (toolchains/example/firmware_main.c) over the C interface of one
# generated model: it must print the committed checksum of its output bits on every target.
enable_language(C)
trajmicro_add_model(firmware_sgcn SPEC ${PROJECT_SOURCE_DIR}/weights/sgcn_eth.json MAX_AGENTS 8)
set(example_source ${PROJECT_SOURCE_DIR}/toolchains/example/firmware_main.c)
if(TRAJMICRO_BOARD)
  trajmicro_add_firmware_executable(trajmicro_firmware_example ${example_source})
else()
  add_executable(trajmicro_firmware_example ${example_source})
endif()
target_link_libraries(trajmicro_firmware_example PRIVATE firmware_sgcn)
set_target_properties(trajmicro_firmware_example PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
add_test(NAME target.firmware_c_example COMMAND trajmicro_firmware_example)
set_tests_properties(target.firmware_c_example PROPERTIES TIMEOUT 60
                     PASS_REGULAR_EXPRESSION "empty scene: no_agents.*checksum 0x000360dd")

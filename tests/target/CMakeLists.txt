# Bit-exactness checks shared by every target (see target_checks.hpp), built with the firmware
# flags so they compile wherever the core does.
add_library(trajmicro_target_checks STATIC target_checks.cpp model_checks.cpp kernel_checks.cpp)
target_include_directories(trajmicro_target_checks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(trajmicro_target_checks PUBLIC trajmicro_core PRIVATE trajmicro_firmware_flags)

# The generated models whose output bits every target must reproduce, at MaxAgents 16: every model of
# the registry with a committed target digest (cmake/models.cmake) whose weights this build has.
# model_checks.cpp and target_checks.cpp include the lists written here.
trajmicro_model_field(official_spec mcsgcn_sdd_official SPEC)
trajmicro_models(registered_models)
set(target_model_headers "")
set(target_model_lines "")
foreach(id ${registered_models})
  trajmicro_model_field(digest ${id} TARGET_DIGEST)
  if(NOT digest)
    continue()
  endif()
  trajmicro_add_registered_model(target_${id}_16 ${id} 16 target_model_headers)
  target_link_libraries(trajmicro_target_checks PRIVATE target_${id}_16)
  string(APPEND target_model_lines "TRAJMICRO_TARGET_MODEL(target_${id}_16, \"${id}\", ${digest}u)\n")
  string(APPEND target_model_headers "#include \"target_${id}_16_c.h\"\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/target_model_headers.inc CONTENT "${target_model_headers}")
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/target_models.inc CONTENT "${target_model_lines}")
target_include_directories(trajmicro_target_checks PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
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

  # Cortex-M55: no Helium float instruction in the image outside the Helium kernels (they flush
  # subnormals; the preset turns them off with +nomve.fp, and only kernels/src/helium, whose calls
  # check for a flush, has them). The check must fail on an object built with them on (the later
  # -mcpu wins).
  if(TRAJMICRO_BOARD STREQUAL "mps3-an547")
    set(helium_check ${PROJECT_SOURCE_DIR}/scripts/check-no-helium-float.sh)
    add_test(NAME target.no_helium_float COMMAND ${helium_check} ${CMAKE_OBJDUMP} $<TARGET_FILE:trajmicro_target_tests>)
    add_library(trajmicro_helium_float_probe OBJECT helium_float_probe.cpp)
    target_compile_options(trajmicro_helium_float_probe PRIVATE -mcpu=cortex-m55)
    add_test(NAME target.no_helium_float_check_fails
             COMMAND ${helium_check} ${CMAKE_OBJDUMP} $<TARGET_OBJECTS:trajmicro_helium_float_probe>)
    set_tests_properties(target.no_helium_float_check_fails PROPERTIES PASS_REGULAR_EXPRESSION
                         "Helium kernels, [1-9][0-9]* outside")
  endif()

  # The measured stack high-water mark (Cortex-M startup code) sees a known 16 KiB frame.
  if(TRAJMICRO_BOARD MATCHES "^mps[23]-")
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
                     PASS_REGULAR_EXPRESSION "empty scene: no_agents.*checksum 0x000360dd.*streamed: 3 tracks at t = 2800 ms, track 1 first, .* checksum 0x000360dd \\(the fixed scene's\\)")

# Footprint report (issue 5) from linked images, one per generated model and MaxAgents, on the
# cores with committed numbers (tests/target/footprint_<core>.json, the core named by the toolchain
# file: cortex-m7, cortex-m55): flash (weights, code), RAM (arena, other static), stack (measured on
# the board, and the .su chain); each test fails if a number grows more than 3% over the committed
# one (after a deliberate change, commit the new numbers: scripts/footprint-report.sh prints them).
set(footprint_expected "")
if(TRAJMICRO_BOARD AND CMAKE_TOOLCHAIN_FILE)
  get_filename_component(footprint_core ${CMAKE_TOOLCHAIN_FILE} NAME_WE)
  string(REPLACE "-" "_" footprint_core ${footprint_core})
  set(footprint_expected ${CMAKE_CURRENT_SOURCE_DIR}/footprint_${footprint_core}.json)
endif()
if(footprint_expected AND EXISTS ${footprint_expected})
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  find_program(TRAJMICRO_SIZE_TOOL ${TRAJMICRO_CROSS_PREFIX}-size REQUIRED)
  set(footprint_models sgcn_eth)
  set(footprint_spec_sgcn_eth ${PROJECT_SOURCE_DIR}/weights/sgcn_eth.json)
  if(official_spec)
    list(APPEND footprint_models mcsgcn_official)
    set(footprint_spec_mcsgcn_official ${official_spec})
  endif()
  trajmicro_model_field(uniedge_spec uniedge_eth_official SPEC)
  if(uniedge_spec)
    list(APPEND footprint_models uniedge_official)
    set(footprint_spec_uniedge_official ${uniedge_spec})
  endif()
  foreach(model ${footprint_models})
    foreach(m 8 16 32 64)
      set(name footprint_${model}_${m})
      trajmicro_add_model(${name}_model SPEC ${footprint_spec_${model}} MAX_AGENTS ${m} NAME ${name})
      trajmicro_add_firmware_executable(${name} footprint_main.cpp)
      target_compile_definitions(${name} PRIVATE TRAJMICRO_FOOTPRINT_MODEL=${name})
      target_link_libraries(${name} PRIVATE ${name}_model trajmicro_core)
      add_test(NAME footprint.${model}_${m}
               COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/footprint.py --elf $<TARGET_FILE:${name}>
                       --nm ${CMAKE_NM} --size ${TRAJMICRO_SIZE_TOOL} --key ${model}_${m}
                       --su-dir ${PROJECT_BINARY_DIR}/kernels --su-dir ${PROJECT_BINARY_DIR}/core
                       --su-dir ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/${name}_model.dir
                       --expected ${footprint_expected} -- ${TRAJMICRO_BOARD_EMULATOR} -kernel)
      set_tests_properties(footprint.${model}_${m} PROPERTIES TIMEOUT 600 PASS_REGULAR_EXPRESSION "within the committed")
    endforeach()
  endforeach()
  # The check itself: against committed values 10% below what the image has, it must fail.
  file(READ ${footprint_expected} committed_footprint)
  string(JSON committed_arena GET ${committed_footprint} sgcn_eth_8 arena_bytes)
  math(EXPR shrunk_arena "${committed_arena} * 9 / 10")
  string(JSON shrunk_footprint SET ${committed_footprint} sgcn_eth_8 arena_bytes ${shrunk_arena})
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/footprint_shrunk.json ${shrunk_footprint})
  add_test(NAME footprint.check_fails_on_growth
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/footprint.py --elf $<TARGET_FILE:footprint_sgcn_eth_8>
                   --nm ${CMAKE_NM} --size ${TRAJMICRO_SIZE_TOOL} --key sgcn_eth_8
                   --expected ${CMAKE_CURRENT_BINARY_DIR}/footprint_shrunk.json -- ${TRAJMICRO_BOARD_EMULATOR} -kernel)
  set_tests_properties(footprint.check_fails_on_growth PROPERTIES TIMEOUT 120
                       PASS_REGULAR_EXPRESSION "arena_bytes: [0-9]+ grew more than 3% over the committed ${shrunk_arena}")
endif()

# libFuzzer harnesses (the fuzz preset: clang++, ASan + UBSan, -fsanitize=fuzzer-no-link on every
# object, -fsanitize=fuzzer on these executables). ctest runs each for TRAJMICRO_FUZZ_SECONDS from
# its committed seeds (tests/fuzz/corpus/<harness>, plus the tree's own data where it fits); new
# inputs go to the build folder, never into the tree. A longer run: scripts/fuzz.sh.
set(TRAJMICRO_FUZZ_SECONDS 30 CACHE STRING "seconds each fuzzer runs under ctest")

add_library(trajmicro_fuzz_alloc_guard OBJECT ../support/alloc_guard.cpp)
target_compile_features(trajmicro_fuzz_alloc_guard PRIVATE cxx_std_20)

# At MaxAgents 16, each with the fast kernels and with the reference ones: the registry's first
# model of each model kind (the spec's "model") and weight source (the authors' checkpoint, our
# training). The registry's other models differ from one of these in their weights only, and every
# model generated gets one more pair of sanitized builds here.
trajmicro_models(registry_ids)
set(fuzz_model_ids "")
set(fuzzed_kinds "")
foreach(id ${registry_ids})
  trajmicro_model_field(model ${id} MODEL)
  trajmicro_model_field(kind ${id} KIND)
  if(NOT "${model}/${kind}" IN_LIST fuzzed_kinds)
    list(APPEND fuzzed_kinds "${model}/${kind}")
    list(APPEND fuzz_model_ids ${id})
  endif()
endforeach()
set(fuzz_model_headers "")
set(fuzz_model_lines "")
set(fuzz_model_targets "")
foreach(id ${fuzz_model_ids})
  trajmicro_model_field(spec ${id} SPEC)
  trajmicro_add_model(fuzz_${id}_16 SPEC ${spec} MAX_AGENTS 16)
  trajmicro_add_model(fuzz_${id}_16_ref SPEC ${spec} MAX_AGENTS 16 KERNELS ref)
  string(APPEND fuzz_model_headers "#include \"fuzz_${id}_16.hpp\"\n#include \"fuzz_${id}_16_c.h\"\n"
                "#include \"fuzz_${id}_16_ref.hpp\"\n")
  string(APPEND fuzz_model_lines "TRAJMICRO_FUZZ_MODEL(fuzz_${id}_16, fuzz_${id}_16_ref)\n")
  list(APPEND fuzz_model_targets fuzz_${id}_16 fuzz_${id}_16_ref)
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/fuzz_models.inc CONTENT "${fuzz_model_headers}")
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/fuzz_model_list.inc CONTENT "${fuzz_model_lines}")

# name, seed folders (the first, committed, under corpus/), libraries, and the seconds one input
# may take before libFuzzer calls it a hang (default 20)
function(trajmicro_add_fuzzer name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "INPUT_TIMEOUT" "SEEDS;LIBS")
  if(NOT ARG_INPUT_TIMEOUT)
    set(ARG_INPUT_TIMEOUT 20)
  endif()
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE TRAJMICRO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  add_test(NAME fuzz.${name}
           COMMAND $<TARGET_FILE:${name}> -max_total_time=${TRAJMICRO_FUZZ_SECONDS} -timeout=${ARG_INPUT_TIMEOUT} -rss_limit_mb=2048
                   -print_final_stats=1 ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${ARG_SEEDS})
  set_tests_properties(fuzz.${name} PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED fuzz_corpus)
endfunction()

add_test(NAME fuzz.make_corpus_folders
         COMMAND ${CMAKE_COMMAND} -E make_directory
                 ${CMAKE_CURRENT_BINARY_DIR}/corpus/fuzz_safetensors ${CMAKE_CURRENT_BINARY_DIR}/corpus/fuzz_track_reader
                 ${CMAKE_CURRENT_BINARY_DIR}/corpus/fuzz_spec_graph ${CMAKE_CURRENT_BINARY_DIR}/corpus/fuzz_models
                 ${CMAKE_CURRENT_BINARY_DIR}/corpus/fuzz_track_buffer)
set_tests_properties(fuzz.make_corpus_folders PROPERTIES FIXTURES_SETUP fuzz_corpus)

trajmicro_add_fuzzer(fuzz_safetensors LIBS trajmicro_host)
trajmicro_add_fuzzer(fuzz_track_buffer LIBS trajmicro_core trajmicro_fuzz_alloc_guard)
trajmicro_add_fuzzer(fuzz_track_reader SEEDS ${PROJECT_SOURCE_DIR}/tests/data/malformed/test LIBS trajmicro_host)
# A spec the family accepts is planned at all 256 capacities: about 6 s under ASan on a 2-core
# machine, 30 s and more when that machine is busy (a 20 s limit once took it for a hang).
trajmicro_add_fuzzer(fuzz_spec_graph INPUT_TIMEOUT 120 LIBS trajmicro_codegen_lib)
# Three forward passes and two samplers of a 16-agent model per input: up to 12 s on a busy machine.
trajmicro_add_fuzzer(fuzz_models INPUT_TIMEOUT 60 LIBS ${fuzz_model_targets} trajmicro_fuzz_alloc_guard)
target_include_directories(fuzz_models PRIVATE ${CMAKE_CURRENT_BINARY_DIR})

# trajmicro_add_model(<target> SPEC <spec.json> MAX_AGENTS <n> [WEIGHTS <file.safetensors>]
#                     [NAME <c++ name>] [KERNELS ref|fast] [C_SAMPLES <k>])
#
# Runs trajmicro-codegen at build time into <binary dir>/generated/<name>/ and wraps the result in
# a static library <target> (C++17, no exceptions, no RTTI) that links trajmicro::core. Include
# "<name>.hpp"; the model lives in namespace trajmicro::models::<name>. C firmware includes
# "<name>_c.h" instead (<name>_predict, <name>_sample; C_SAMPLES sets its sample capacity, 20). NAME defaults to the target
# name, WEIGHTS to the spec's own "weights" entry, KERNELS to fast. The generated files depend on
# the spec, the weights and the generator, so they are never stale.
function(trajmicro_add_model target)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "SPEC;WEIGHTS;MAX_AGENTS;NAME;KERNELS;C_SAMPLES" "")
  if(NOT ARG_SPEC OR NOT ARG_MAX_AGENTS)
    message(FATAL_ERROR "trajmicro_add_model(${target}): SPEC and MAX_AGENTS are required")
  endif()
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "trajmicro_add_model(${target}): unknown arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT ARG_NAME)
    set(ARG_NAME ${target})
  endif()
  if(NOT ARG_KERNELS)
    set(ARG_KERNELS fast)
  endif()
  if(NOT ARG_C_SAMPLES)
    set(ARG_C_SAMPLES 20)
  endif()
  if(TARGET trajmicro-codegen)
    set(generator trajmicro-codegen)
  elseif(TARGET trajmicro::codegen)
    set(generator trajmicro::codegen)
  else()
    message(FATAL_ERROR "trajmicro_add_model: no trajmicro-codegen (build it in-tree or find_package(trajmicro))")
  endif()
  get_filename_component(spec "${ARG_SPEC}" ABSOLUTE)
  set(weights_args)
  set(weights_dep)
  if(ARG_WEIGHTS)
    get_filename_component(weights "${ARG_WEIGHTS}" ABSOLUTE)
    set(weights_args --weights ${weights})
    set(weights_dep ${weights})
  endif()
  set(out ${CMAKE_CURRENT_BINARY_DIR}/generated/${ARG_NAME})
  # An imported generator (cmake/HostCodegen.cmake) is a file dependency, plus the nested build
  # that makes it, if any.
  get_target_property(generator_imported ${generator} IMPORTED)
  if(generator_imported)
    set(generator_dep $<TARGET_FILE:${generator}>)
  else()
    set(generator_dep ${generator})
  endif()
  add_custom_command(
    OUTPUT ${out}/${ARG_NAME}.hpp ${out}/${ARG_NAME}.cpp ${out}/${ARG_NAME}_c.h
    COMMAND $<TARGET_FILE:${generator}> --spec ${spec} ${weights_args} --max-agents ${ARG_MAX_AGENTS}
            --name ${ARG_NAME} --out-dir ${out} --kernels ${ARG_KERNELS} --c-samples ${ARG_C_SAMPLES}
    DEPENDS ${spec} ${weights_dep} ${generator_dep}
    COMMENT "trajmicro-codegen: ${ARG_NAME} (MaxAgents ${ARG_MAX_AGENTS})"
    VERBATIM)
  add_library(${target} STATIC ${out}/${ARG_NAME}.cpp ${out}/${ARG_NAME}.hpp ${out}/${ARG_NAME}_c.h)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${out}>)
  target_link_libraries(${target} PUBLIC trajmicro::core PRIVATE trajmicro::firmware_flags)
  set_target_properties(${target} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
  get_property(generator_build GLOBAL PROPERTY TRAJMICRO_CODEGEN_BUILD_TARGET)
  if(generator_build)
    add_dependencies(${target} ${generator_build})
  endif()
endfunction()

# The code generator runs on the build machine, so a build that cannot build it in-tree (a cross or
# bare-metal preset, or a native build without the host parts) still needs a native one for
# trajmicro_add_model(). Either
#   - TRAJMICRO_CODEGEN names an existing native trajmicro-codegen (e.g. a release build's), or
#   - this file builds one from the same sources in a nested native project (ExternalProject,
#     <build>/host-codegen, the build machine's default C++ compiler), rebuilt whenever the
#     generator's sources change, so one preset is all a firmware build needs.
# Either way the result is the imported executable trajmicro::codegen.
set(TRAJMICRO_CODEGEN "" CACHE FILEPATH "native trajmicro-codegen for builds that do not build it in-tree")
if(TARGET trajmicro-codegen OR TARGET trajmicro::codegen)
  return()
endif()

add_executable(trajmicro::codegen IMPORTED GLOBAL)
if(TRAJMICRO_CODEGEN)
  if(NOT EXISTS ${TRAJMICRO_CODEGEN})
    message(FATAL_ERROR "TRAJMICRO_CODEGEN=${TRAJMICRO_CODEGEN} does not exist")
  endif()
  set_target_properties(trajmicro::codegen PROPERTIES IMPORTED_LOCATION ${TRAJMICRO_CODEGEN})
  return()
endif()

include(ExternalProject)
set(host_codegen_dir ${CMAKE_BINARY_DIR}/host-codegen)
set(host_codegen ${host_codegen_dir}/codegen/trajmicro-codegen)
ExternalProject_Add(trajmicro_host_codegen
  SOURCE_DIR ${PROJECT_SOURCE_DIR}
  BINARY_DIR ${host_codegen_dir}
  # No toolchain file: the nested project compiles for the build machine.
  CMAKE_ARGS -DCMAKE_BUILD_TYPE=Release -DTRAJMICRO_CODEGEN_ONLY=ON -DTRAJMICRO_BUILD_TESTS=OFF
             -DTRAJMICRO_BUILD_BENCH=OFF
  BUILD_COMMAND ${CMAKE_COMMAND} --build ${host_codegen_dir} --target trajmicro-codegen
  BUILD_BYPRODUCTS ${host_codegen}
  INSTALL_COMMAND ""
  BUILD_ALWAYS ON
  USES_TERMINAL_BUILD ON)
set_target_properties(trajmicro::codegen PROPERTIES IMPORTED_LOCATION ${host_codegen})
# trajmicro_add_model() makes each model depend on this target (an imported executable carries no
# build dependency of its own).
set_property(GLOBAL PROPERTY TRAJMICRO_CODEGEN_BUILD_TARGET trajmicro_host_codegen)

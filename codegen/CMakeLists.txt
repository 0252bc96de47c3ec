# trajmicro-codegen (host tool): spec + safetensors -> generated C++ forward pass.
# The shared machinery (op graph, kernel table, planner, emitter) and every family's graph builder
# (codegen/models/*/), found through the registry written here.
get_property(family_sources GLOBAL PROPERTY TRAJMICRO_FAMILY_CODEGEN_SOURCES)
get_property(families GLOBAL PROPERTY TRAJMICRO_FAMILIES)
set(family_lines "")
foreach(family ${families})
  string(APPEND family_lines "TRAJMICRO_FAMILY(${family})\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/registry/trajmicro_families.inc CONTENT "${family_lines}")
add_library(trajmicro_codegen_lib STATIC src/size.cpp src/graph.cpp src/kernels.cpp src/family.cpp src/emit.cpp
                                         ${family_sources})
target_include_directories(trajmicro_codegen_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/registry)
target_link_libraries(trajmicro_codegen_lib PUBLIC trajmicro_host trajmicro_models_host)
target_compile_features(trajmicro_codegen_lib PUBLIC cxx_std_20)
target_compile_definitions(trajmicro_codegen_lib PRIVATE TRAJMICRO_CODEGEN_VERSION="${PROJECT_VERSION}")

add_executable(trajmicro-codegen src/main.cpp)
target_link_libraries(trajmicro-codegen PRIVATE trajmicro_codegen_lib trajmicro_host_digest CLI11::CLI11)
set_target_properties(trajmicro-codegen PROPERTIES EXPORT_NAME codegen)

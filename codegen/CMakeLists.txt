# trajmicro-codegen (host tool): spec + safetensors -> generated C++ forward pass.
add_library(trajmicro_codegen_lib STATIC src/graph.cpp src/sgcn_graph.cpp src/emit.cpp)
target_include_directories(trajmicro_codegen_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(trajmicro_codegen_lib PUBLIC trajmicro_host)
target_compile_features(trajmicro_codegen_lib PUBLIC cxx_std_20)

add_executable(trajmicro-codegen src/main.cpp)
target_link_libraries(trajmicro-codegen PRIVATE trajmicro_codegen_lib trajmicro_host_digest CLI11::CLI11)
set_target_properties(trajmicro-codegen PROPERTIES EXPORT_NAME codegen)

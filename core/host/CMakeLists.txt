# Host-only extras: dataset readers, scene windows and the evaluation harness. C++20, standard
# library allowed; never linked into firmware.
add_library(trajmicro_host STATIC src/dataset.cpp src/evaluate.cpp)
add_library(trajmicro::host ALIAS trajmicro_host)
target_include_directories(trajmicro_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(trajmicro_host PUBLIC trajmicro_core)
target_compile_features(trajmicro_host PUBLIC cxx_std_20)

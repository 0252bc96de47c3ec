# Firmware-safe public API: Scene, Prediction, Status, validation, RNG, sampling, metrics, goal
# retrieval's soft-DTW and k-means, and the constant-velocity baseline. C++17, no exceptions, no
# RTTI, no heap.
add_library(trajmicro_core STATIC src/status.cpp src/firmware_instantiation.cpp src/goals.cpp src/released_sampler.cpp
                           src/track_buffer.cpp)
add_library(trajmicro::core ALIAS trajmicro_core)
target_include_directories(trajmicro_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:include>)
target_link_libraries(trajmicro_core PUBLIC trajmicro_kernels PRIVATE trajmicro_firmware_flags)
target_compile_features(trajmicro_core PUBLIC cxx_std_17)
set_target_properties(trajmicro_core PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON EXPORT_NAME core)

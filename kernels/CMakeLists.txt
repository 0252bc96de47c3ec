# Numeric building blocks: scalar references, their hand-tuned twins, deterministic math.
add_library(trajmicro_kernels STATIC src/det_math.cpp src/reference.cpp src/fast.cpp)
add_library(trajmicro::kernels ALIAS trajmicro_kernels)
target_include_directories(trajmicro_kernels PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:include>)
target_link_libraries(trajmicro_kernels PRIVATE trajmicro_firmware_flags)
target_compile_features(trajmicro_kernels PUBLIC cxx_std_17)
set_target_properties(trajmicro_kernels PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON EXPORT_NAME kernels)

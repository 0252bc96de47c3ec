# Numeric building blocks: scalar references (src/reference/<op family>.cpp), their hand-tuned
# twins (src/fast/<op family>.cpp, sharing the vector helpers of src/simd.hpp), deterministic math.
set(kernel_families linear attention convolution softmax mask aggregate)
set(kernel_sources src/det_math.cpp src/reference/elementwise.cpp)
foreach(family ${kernel_families})
  list(APPEND kernel_sources src/reference/${family}.cpp src/fast/${family}.cpp)
endforeach()
add_library(trajmicro_kernels STATIC ${kernel_sources})
add_library(trajmicro::kernels ALIAS trajmicro_kernels)
target_include_directories(trajmicro_kernels PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:include>)
target_link_libraries(trajmicro_kernels PRIVATE trajmicro_firmware_flags)
target_compile_features(trajmicro_kernels PUBLIC cxx_std_17)
set_target_properties(trajmicro_kernels PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON EXPORT_NAME kernels)

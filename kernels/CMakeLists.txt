# Numeric building blocks: scalar references (src/reference/<op family>.cpp), their hand-tuned
# twins (src/fast/<op family>.cpp, sharing the vector helpers of src/simd.hpp), deterministic math.
set(kernel_families linear attention convolution softmax mask aggregate graph normalization soft_dtw elementwise)
set(kernel_sources src/det_math.cpp)
set(fast_sources)
foreach(family ${kernel_families})
  list(APPEND kernel_sources src/reference/${family}.cpp)
  list(APPEND fast_sources src/fast/${family}.cpp)
endforeach()
list(APPEND kernel_sources ${fast_sources})
add_library(trajmicro_kernels STATIC ${kernel_sources})
add_library(trajmicro::kernels ALIAS trajmicro_kernels)
target_include_directories(trajmicro_kernels PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:include>)
target_link_libraries(trajmicro_kernels PRIVATE trajmicro_firmware_flags)
# Multiply-accumulate instruction of the scalar blocks (src/simd.hpp, add_product): "vmla" where the
# core's documented timing makes VMLA.F32 no slower than VMUL + VADD (toolchains/cortex-m7.cmake).
if(TRAJMICRO_DENSE_AGGREGATION)
  target_compile_definitions(trajmicro_kernels PRIVATE TRAJMICRO_DENSE_AGGREGATION=1)
endif()
if(TRAJMICRO_KERNEL_MAC STREQUAL "vmla")
  target_compile_definitions(trajmicro_kernels PRIVATE TRAJMICRO_VMLA=1)
endif()
# Helium versions of the hot kernels (src/helium/, helium.hpp), for an Armv8.1-M core with MVE
# float, set by toolchains/cortex-m55.cmake. The image is built without Helium's float
# instructions (they flush subnormals); only these files get them, each call checked for a flush.
set(TRAJMICRO_KERNEL_VECTOR "" CACHE STRING "vector extension of extra kernel versions: helium, or empty (kernels/src/helium)")
if(TRAJMICRO_KERNEL_VECTOR STREQUAL "helium")
  set(helium_sources src/helium/linear.cpp src/helium/convolution.cpp src/helium/exp.cpp src/helium/attention.cpp
                      src/helium/elementwise.cpp src/helium/mask.cpp)
  target_sources(trajmicro_kernels PRIVATE ${helium_sources})
  set_source_files_properties(${helium_sources} PROPERTIES COMPILE_OPTIONS "-mcpu=cortex-m55")  # the later -mcpu wins
  target_compile_definitions(trajmicro_kernels PRIVATE TRAJMICRO_HELIUM=1)
elseif(TRAJMICRO_KERNEL_VECTOR)
  message(FATAL_ERROR "TRAJMICRO_KERNEL_VECTOR: unknown '${TRAJMICRO_KERNEL_VECTOR}'")
endif()
# Lanes of the widest kernel vector: empty for the widest the instruction set has (16 with
# AVX-512, 8 with AVX2, else 4); 16 on any machine with float SIMD checks the AVX-512 builds'
# code paths where AVX-512 is missing (the lanes16 preset; src/simd.hpp).
set(TRAJMICRO_KERNEL_LANES "" CACHE STRING "lanes of the kernels' widest vector: 16, or empty for the instruction set's")
if(TRAJMICRO_KERNEL_LANES STREQUAL "16")
  target_compile_definitions(trajmicro_kernels PRIVATE TRAJMICRO_KERNEL_LANES=16)
  # Without AVX-512, GCC warns that a 64-byte vector would be passed differently with it. Only the
  # kernels' own helpers take one, all compiled by this build, so no call mixes the two conventions.
  target_compile_options(trajmicro_kernels PRIVATE -Wno-psabi)
elseif(TRAJMICRO_KERNEL_LANES)
  message(FATAL_ERROR "TRAJMICRO_KERNEL_LANES: unknown '${TRAJMICRO_KERNEL_LANES}' (16, or empty)")
endif()
target_compile_features(trajmicro_kernels PUBLIC cxx_std_17)
set_target_properties(trajmicro_kernels PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON EXPORT_NAME kernels)

# The scalar-target (Cortex-M) code paths of the fast kernels, built on every non-board machine as
# namespace trajmicro::kernels::scalar_blocks so the host tests check them against the reference
# (tests/kernels/kernel_sweep_*_test.cpp). Never part of a firmware image.
if(TRAJMICRO_BUILD_TESTS AND NOT TRAJMICRO_BOARD)
  add_library(trajmicro_kernels_scalar_blocks STATIC ${fast_sources})
  target_compile_definitions(trajmicro_kernels_scalar_blocks PRIVATE TRAJMICRO_SCALAR_BLOCKS=1
                                                                      TRAJMICRO_FAST_NAMESPACE=scalar_blocks)
  target_link_libraries(trajmicro_kernels_scalar_blocks PUBLIC trajmicro_kernels PRIVATE trajmicro_firmware_flags)
  set_target_properties(trajmicro_kernels_scalar_blocks PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)

  # The 16-lane (AVX-512) code paths likewise, as namespace lanes16, on x86-64 (the one target with
  # 16-lane builds; tests/kernels/kernel_sweep_lanes16_test.cpp); the lanes16 preset checks their
  # digests.
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
    add_library(trajmicro_kernels_lanes16 STATIC ${fast_sources})
    target_compile_definitions(trajmicro_kernels_lanes16 PRIVATE TRAJMICRO_KERNEL_LANES=16
                                                                 TRAJMICRO_FAST_NAMESPACE=lanes16)
    target_compile_options(trajmicro_kernels_lanes16 PRIVATE -Wno-psabi)
    target_link_libraries(trajmicro_kernels_lanes16 PUBLIC trajmicro_kernels PRIVATE trajmicro_firmware_flags)
    set_target_properties(trajmicro_kernels_lanes16 PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
  endif()
endif()

# An out-of-tree firmware project: finds the installed trajmicro package, generates a model from a
# spec with trajmicro_add_model() and links it (tests/consumer/run.cmake drives it from ctest).
cmake_minimum_required(VERSION 3.25)
project(trajmicro_consumer LANGUAGES CXX)
find_package(trajmicro REQUIRED)
if(NOT MODEL_SPEC)
  message(FATAL_ERROR "set MODEL_SPEC to a trajmicro model spec")
endif()
trajmicro_add_model(consumer_model SPEC ${MODEL_SPEC} MAX_AGENTS 8)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE consumer_model)
target_compile_features(consumer PRIVATE cxx_std_17)
target_compile_options(consumer PRIVATE -fno-exceptions -fno-rtti -ffp-contract=off)
# The digest of the 3-agent scene's output for weights/sgcn_eth (tests/host/generated_model_test.cpp,
# ConsumerSceneDigest, prints the same value from the in-tree build).
target_compile_definitions(consumer PRIVATE EXPECTED_DIGEST=0x88f089ebu)

add_executable(trajmicro_bench bench_core.cpp)
target_link_libraries(trajmicro_bench PRIVATE trajmicro_core benchmark::benchmark)
target_compile_features(trajmicro_bench PRIVATE cxx_std_20)

add_executable(trajmicro_bench_kernels bench_kernels.cpp)
target_link_libraries(trajmicro_bench_kernels PRIVATE trajmicro_kernels benchmark::benchmark)
target_compile_features(trajmicro_bench_kernels PRIVATE cxx_std_20)

# Generated Multiclass-SGCN from the authors' SDD checkpoint (read from ../shared/checkpoints at
# build time): fast kernels at MaxAgents 16, 32 and 64, reference kernels at 64.
trajmicro_model_field(official_spec mcsgcn_sdd_official SPEC)  # the model registry, cmake/models.cmake
if(TARGET trajmicro-codegen AND official_spec)
  foreach(m 16 32 64)
    trajmicro_add_model(bench_mcsgcn_${m} SPEC ${official_spec} MAX_AGENTS ${m})
  endforeach()
  trajmicro_add_model(bench_mcsgcn_64_ref SPEC ${official_spec} MAX_AGENTS 64 KERNELS ref)
  add_executable(trajmicro_bench_models bench_models.cpp peak_flops.cpp)
  target_link_libraries(trajmicro_bench_models PRIVATE trajmicro_host trajmicro_models_host bench_mcsgcn_16 bench_mcsgcn_32 bench_mcsgcn_64
                                                       bench_mcsgcn_64_ref benchmark::benchmark)
  target_compile_features(trajmicro_bench_models PRIVATE cxx_std_20)
  target_compile_definitions(trajmicro_bench_models PRIVATE TRAJMICRO_OFFICIAL_SPEC="${official_spec}")
endif()

# Generated UniEdge from the authors' ETH checkpoint: fast and reference kernels at MaxAgents 64.
trajmicro_model_field(uniedge_spec uniedge_eth_official SPEC)
if(TARGET trajmicro-codegen AND uniedge_spec)
  trajmicro_add_model(bench_uniedge_64 SPEC ${uniedge_spec} MAX_AGENTS 64)
  trajmicro_add_model(bench_uniedge_64_ref SPEC ${uniedge_spec} MAX_AGENTS 64 KERNELS ref)
  # The same model with per-op timing hooks (op_hooks.hpp): the forward's stages timed apart.
  trajmicro_add_model(bench_uniedge_64_ops SPEC ${uniedge_spec} MAX_AGENTS 64)
  target_compile_definitions(bench_uniedge_64_ops PRIVATE TRAJMICRO_OP_HOOKS="op_hooks.hpp")
  target_include_directories(bench_uniedge_64_ops PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_executable(trajmicro_bench_uniedge bench_uniedge.cpp peak_flops.cpp)
  target_link_libraries(trajmicro_bench_uniedge PRIVATE trajmicro_host trajmicro_models_host bench_uniedge_64
                                                        bench_uniedge_64_ref bench_uniedge_64_ops benchmark::benchmark)
  target_compile_features(trajmicro_bench_uniedge PRIVATE cxx_std_20)
  target_compile_definitions(trajmicro_bench_uniedge PRIVATE TRAJMICRO_UNIEDGE_SPEC="${uniedge_spec}")
endif()

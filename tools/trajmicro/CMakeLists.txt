add_executable(trajmicro main.cpp generated_models.cpp)
target_link_libraries(trajmicro PRIVATE trajmicro_host nlohmann_json::nlohmann_json CLI11::CLI11)
# `trajmicro plot` draws with cairo (Debian's libcairo2-dev); cross builds have no target cairo.
if(TARGET PkgConfig::Cairo)
  target_sources(trajmicro PRIVATE plot.cpp)
  target_link_libraries(trajmicro PRIVATE PkgConfig::Cairo)
  target_compile_definitions(trajmicro PRIVATE TRAJMICRO_HAVE_PLOT=1)
endif()
target_compile_features(trajmicro PRIVATE cxx_std_20)

# Generated models for `trajmicro eval` (MaxAgents 64): the authors' Multiclass-SGCN SDD checkpoint
# (read from ../shared/checkpoints) and every SGCN this project trained (weights/sgcn_<split>.json;
# the glob re-runs when a new one is exported). Native builds only: the generator is a host tool.
if(TARGET trajmicro-codegen)
  if(EXISTS ${PROJECT_SOURCE_DIR}/../shared/checkpoints/multiclass-sgcn-sdd/val_best.safetensors)
    trajmicro_add_model(eval_mcsgcn_sdd_official SPEC ${PROJECT_SOURCE_DIR}/codegen/specs/mcsgcn_sdd_official.json
                        MAX_AGENTS 64)
    target_link_libraries(trajmicro PRIVATE eval_mcsgcn_sdd_official)
  endif()
  file(GLOB sgcn_specs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/weights/sgcn_*.json)
  foreach(spec ${sgcn_specs})
    get_filename_component(stem ${spec} NAME_WE)
    trajmicro_add_model(eval_${stem} SPEC ${spec} MAX_AGENTS 64)
    target_link_libraries(trajmicro PRIVATE eval_${stem})
  endforeach()
endif()

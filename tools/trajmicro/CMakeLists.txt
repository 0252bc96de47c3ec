add_executable(trajmicro main.cpp generated_models.cpp)
target_link_libraries(trajmicro PRIVATE trajmicro_host trajmicro_models_host nlohmann_json::nlohmann_json CLI11::CLI11)
# `trajmicro plot` draws with cairo (Debian's libcairo2-dev); cross builds have no target cairo.
if(TARGET PkgConfig::Cairo)
  target_sources(trajmicro PRIVATE plot.cpp)
  target_link_libraries(trajmicro PRIVATE PkgConfig::Cairo)
  target_compile_definitions(trajmicro PRIVATE TRAJMICRO_HAVE_PLOT=1)
endif()
target_compile_features(trajmicro PRIVATE cxx_std_20)

# Generated models for `trajmicro eval` (MaxAgents 64): the authors' Multiclass-SGCN SDD checkpoint
# (read from ../shared/checkpoints) and every model this project trained (weights/<model>_<split>.json,
# e.g. sgcn_eth, mcsgcn_sdd; the glob re-runs when a new one is exported). Native builds only: the
# generator is a host tool. The registry generated_models.cpp compiles is written from the same
# list (eval_model_headers.inc, eval_model_entries.inc), so a new weights file needs no code.
set(eval_model_headers "")
set(eval_model_entries "")
function(trajmicro_add_eval_model target model split source spec)
  trajmicro_add_model(${target} SPEC ${spec} MAX_AGENTS 64)
  target_link_libraries(trajmicro PRIVATE ${target})
  set(eval_model_headers "${eval_model_headers}#include \"${target}.hpp\"\n" PARENT_SCOPE)
  set(eval_model_entries
      "${eval_model_entries}  list.push_back(TRAJMICRO_GENERATED(${target}, \"${model}\", \"${split}\", \"${source}\"));\n"
      PARENT_SCOPE)
endfunction()
if(TARGET trajmicro-codegen)
  if(EXISTS ${PROJECT_SOURCE_DIR}/../shared/checkpoints/multiclass-sgcn-sdd/val_best.safetensors)
    trajmicro_add_eval_model(eval_mcsgcn_sdd_official mcsgcn-sdd-official "" "codegen/specs/mcsgcn_sdd_official.json + the authors' SDD checkpoint"
                             ${PROJECT_SOURCE_DIR}/codegen/specs/mcsgcn_sdd_official.json)
  endif()
  file(GLOB trained_specs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/weights/*_*.json)
  foreach(spec ${trained_specs})
    get_filename_component(stem ${spec} NAME_WE)
    string(FIND ${stem} "_" cut)
    string(SUBSTRING ${stem} 0 ${cut} model)
    math(EXPR split_begin "${cut} + 1")
    string(SUBSTRING ${stem} ${split_begin} -1 split)
    trajmicro_add_eval_model(eval_${stem} ${model} ${split} "weights/${stem}.json" ${spec})
  endforeach()
endif()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/eval_model_headers.inc CONTENT "${eval_model_headers}")
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/eval_model_entries.inc CONTENT "${eval_model_entries}")
target_include_directories(trajmicro PRIVATE ${CMAKE_CURRENT_BINARY_DIR})

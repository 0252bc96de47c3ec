# The model registry: every model the build generates for the CLI, the tests, the benchmarks and
# the target images, one entry each, with its family, model, split and spec as explicit fields.
# Included once by the top-level CMakeLists.txt after the families (codegen/models).
#
#   trajmicro_register_model(<id> SPEC <spec.json> CLI_NAME <--model value> KIND trained|official
#                            [SPLIT <split>] [SOURCE <text>])
#     MODEL is the spec's "model" and FAMILY the family that reads it (its MODELS list); the
#     weights path is the spec's own "weights" (for the authors' checkpoints a path into
#     ../shared/checkpoints, so that path is written once, in the spec). An entry whose weights
#     file is absent is not registered: the builds that use it skip it.
#   trajmicro_models(<out> [KIND trained|official])          the registered ids, in registry order
#   trajmicro_model_field(<out> <id> <FIELD>)                 SPEC, MODEL, FAMILY, SPLIT, CLI_NAME, KIND, SOURCE,
#                                                             TARGET_DIGEST
#   trajmicro_add_registered_model(<target> <id> <max agents> <headers var>)   generate one, note its header
#   trajmicro_model_target_digest(<id> <0x........>)          every target must reproduce this digest of the
#                                                             model's outputs (tests/target/model_checks.cpp)
#
# Our trained models are registered from weights/<stem>.json: the split is the folder name of the
# spec's "dataset" and the CLI name the stem without "_<split>" (weights/bp_sgcn_eth.json is
# model bp_sgcn on split eth, whatever its underscores).
# trajmicro_spec_weights(<out> <spec.json>): the absolute path of the spec's "weights".
function(trajmicro_spec_weights out spec)
  file(READ ${spec} spec_json)
  string(JSON weights GET "${spec_json}" weights)
  get_filename_component(spec_dir ${spec} DIRECTORY)
  get_filename_component(weights ${weights} ABSOLUTE BASE_DIR ${spec_dir})
  set(${out} ${weights} PARENT_SCOPE)
endfunction()

function(trajmicro_register_model id)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "SPEC;CLI_NAME;KIND;SPLIT;SOURCE" "")
  if(NOT ARG_SPEC OR NOT ARG_CLI_NAME OR NOT ARG_KIND OR ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "trajmicro_register_model(${id}): needs SPEC, CLI_NAME and KIND (got ${ARGN})")
  endif()
  file(READ ${ARG_SPEC} spec_json)
  string(JSON model GET "${spec_json}" model)
  trajmicro_spec_weights(weights ${ARG_SPEC})
  get_property(family GLOBAL PROPERTY TRAJMICRO_FAMILY_OF_${model})
  if(NOT family)
    message(FATAL_ERROR "trajmicro_register_model(${id}): no model family reads model '${model}' (${ARG_SPEC})")
  endif()
  if(NOT EXISTS ${weights})
    return()
  endif()
  if(NOT ARG_SOURCE)
    file(RELATIVE_PATH ARG_SOURCE ${PROJECT_SOURCE_DIR} ${ARG_SPEC})
  endif()
  set_property(GLOBAL APPEND PROPERTY TRAJMICRO_MODELS ${id})
  foreach(field SPEC CLI_NAME KIND SPLIT SOURCE)
    set_property(GLOBAL PROPERTY TRAJMICRO_MODEL_${id}_${field} "${ARG_${field}}")
  endforeach()
  set_property(GLOBAL PROPERTY TRAJMICRO_MODEL_${id}_MODEL ${model})
  set_property(GLOBAL PROPERTY TRAJMICRO_MODEL_${id}_FAMILY ${family})
endfunction()

function(trajmicro_model_target_digest id digest)
  set_property(GLOBAL PROPERTY TRAJMICRO_MODEL_${id}_TARGET_DIGEST ${digest})
endfunction()

function(trajmicro_model_field out id field)
  get_property(value GLOBAL PROPERTY TRAJMICRO_MODEL_${id}_${field})
  set(${out} "${value}" PARENT_SCOPE)
endfunction()

# Generates registry model <id> as library <target> (trajmicro_add_model) and appends
# '#include "<target>.hpp"' to the variable named <headers_var>.
function(trajmicro_add_registered_model target id max_agents headers_var)
  trajmicro_model_field(spec ${id} SPEC)
  trajmicro_add_model(${target} SPEC ${spec} MAX_AGENTS ${max_agents})
  set(${headers_var} "${${headers_var}}#include \"${target}.hpp\"\n" PARENT_SCOPE)
endfunction()

function(trajmicro_models out)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "KIND" "")
  get_property(all GLOBAL PROPERTY TRAJMICRO_MODELS)
  set(selected)
  foreach(id ${all})
    trajmicro_model_field(kind ${id} KIND)
    if(NOT ARG_KIND OR kind STREQUAL ARG_KIND)
      list(APPEND selected ${id})
    endif()
  endforeach()
  set(${out} ${selected} PARENT_SCOPE)
endfunction()

# The authors' released checkpoints (read from ../shared/checkpoints at build time, never copied).
trajmicro_register_model(mcsgcn_sdd_official SPEC ${PROJECT_SOURCE_DIR}/codegen/specs/mcsgcn_sdd_official.json
                         CLI_NAME mcsgcn-sdd-official KIND official SPLIT sdd
                         SOURCE "codegen/specs/mcsgcn_sdd_official.json + the authors' SDD checkpoint")
trajmicro_register_model(uniedge_eth_official SPEC ${PROJECT_SOURCE_DIR}/codegen/specs/uniedge_eth_official.json
                         CLI_NAME uniedge-eth-official KIND official SPLIT eth
                         SOURCE "codegen/specs/uniedge_eth_official.json + the UniEdge authors' ETH checkpoint")
foreach(split eth hotel univ zara1 zara2)
  trajmicro_register_model(sgcn_${split}_official SPEC ${PROJECT_SOURCE_DIR}/codegen/specs/sgcn_${split}_official.json
                           CLI_NAME sgcn-official KIND official SPLIT ${split}
                           SOURCE "codegen/specs/sgcn_${split}_official.json + the SGCN authors' ${split} checkpoint")
endforeach()

# The models this project trained (weights/, each with a manifest line in weights/MANIFEST.md).
file(GLOB trajmicro_trained_specs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/weights/*.json)
foreach(spec ${trajmicro_trained_specs})
  get_filename_component(stem ${spec} NAME_WE)
  file(READ ${spec} spec_json)
  string(JSON dataset GET "${spec_json}" dataset)
  get_filename_component(split ${dataset} NAME)
  string(REGEX REPLACE "_${split}$" "" cli_name ${stem})
  if(cli_name STREQUAL stem)
    message(FATAL_ERROR "weights/${stem}.json: the file name must end in _<split> (${split}, from its dataset)")
  endif()
  trajmicro_register_model(${stem} SPEC ${spec} CLI_NAME ${cli_name} KIND trained SPLIT ${split})
endforeach()

# The committed output digests every preset reproduces (MaxAgents 16, a fixed pseudo-random scene
# set through the forward pass and the sampler; tests/target/model_checks.cpp). After a deliberate
# arithmetic change, update the value here together with docs/results.md.
trajmicro_model_target_digest(sgcn_eth 0x4bf8c1a9)
trajmicro_model_target_digest(mcsgcn_sdd_official 0xfb304b59)
trajmicro_model_target_digest(sgcn_eth_official 0xffd2bb36)
trajmicro_model_target_digest(uniedge_eth_official 0xf5817c56)

# trajmicro_model_family(<family> MODELS <spec model>... [CONDITIONED] [RUNTIME <dir>] [HOST_SOURCES <src>...]
#                        [CODEGEN_SOURCES <src>...]
#                        [TESTS <src>...] [MODEL_TESTS <src>...]
#                        [TEST_MODELS <target> <spec> <max agents> [<target> <spec> <max agents> ...]])
#
# Called once by each codegen/models/<family>/CMakeLists.txt; the shared build then takes the family
# with no edit elsewhere (docs/architecture.md):
#   MODELS           the spec "model" values the family reads (the model registry, cmake/models.cmake,
#                    maps each spec to its family by them);
#   CONDITIONED      its forward is goal-conditioned (ModelFacts::conditioned: predict_given and the
#                    published protocol's goals; the tool builds its published predictor);
#   RUNTIME          firmware-safe headers the generated code includes (C++17, no heap): on
#                    trajmicro::core's include path and installed with it;
#   HOST_SOURCES     the family's spec reader and float reference: library trajmicro_<family>_host
#                    (C++20, public headers in <family>/include), linked into trajmicro::models_host;
#   CODEGEN_SOURCES  its graph builder, compiled into trajmicro-codegen, which finds it through the
#                    generated registry (one TRAJMICRO_FAMILY(<family>) line; the function
#                    `const Family& <family>_family()`); a family without it is not offered;
#   TESTS            GoogleTest sources added to trajmicro_tests;
#   TEST_MODELS      models the tests generate (trajmicro_add_model, fast kernels) and link, where the
#                    generator is native and the spec's weights exist; the tests include "<target>.hpp"
#                    under #ifdef TRAJMICRO_HAVE_MODEL_<target>;
#   MODEL_TESTS      GoogleTest sources that use them (added where they are generated).
function(trajmicro_model_family family)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "CONDITIONED" "RUNTIME" "MODELS;HOST_SOURCES;CODEGEN_SOURCES;TESTS;MODEL_TESTS;TEST_MODELS")
  if(NOT ARG_MODELS)
    message(FATAL_ERROR "trajmicro_model_family(${family}): MODELS names the spec models it reads")
  endif()
  foreach(model ${ARG_MODELS})
    set_property(GLOBAL PROPERTY TRAJMICRO_FAMILY_OF_${model} ${family})
  endforeach()
  set_property(GLOBAL PROPERTY TRAJMICRO_FAMILY_${family}_CONDITIONED ${ARG_CONDITIONED})
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "trajmicro_model_family(${family}): unknown arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  if(ARG_RUNTIME)
    target_include_directories(trajmicro_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${ARG_RUNTIME}>)
    install(DIRECTORY ${ARG_RUNTIME}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
  if(TARGET trajmicro_host AND ARG_HOST_SOURCES)
    add_library(trajmicro_${family}_host STATIC ${ARG_HOST_SOURCES})
    target_include_directories(trajmicro_${family}_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(trajmicro_${family}_host PUBLIC trajmicro_host)
    target_compile_features(trajmicro_${family}_host PUBLIC cxx_std_20)
    target_link_libraries(trajmicro_models_host INTERFACE trajmicro_${family}_host)
  endif()
  list(LENGTH ARG_TEST_MODELS count)
  math(EXPR remainder "${count} % 3")
  if(NOT remainder EQUAL 0)
    message(FATAL_ERROR "trajmicro_model_family(${family}): TEST_MODELS takes <target> <spec> <max agents> triples")
  endif()
  set(rest ${ARG_TEST_MODELS})
  while(rest)
    list(POP_FRONT rest model_target model_spec model_agents)
    get_filename_component(model_spec ${model_spec} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
    set_property(GLOBAL APPEND PROPERTY TRAJMICRO_FAMILY_TEST_MODELS "${model_target}|${model_spec}|${model_agents}")
  endwhile()
  foreach(kind CODEGEN TESTS MODEL_TESTS)
    set(absolute)
    foreach(src ${ARG_${kind}_SOURCES} ${ARG_${kind}})
      list(APPEND absolute ${CMAKE_CURRENT_SOURCE_DIR}/${src})
    endforeach()
    set_property(GLOBAL APPEND PROPERTY TRAJMICRO_FAMILY_${kind}_SOURCES ${absolute})
  endforeach()
  # The generator offers a family once it has its op graph (CODEGEN_SOURCES).
  if(ARG_CODEGEN_SOURCES)
    set_property(GLOBAL APPEND PROPERTY TRAJMICRO_FAMILIES ${family})
  endif()
endfunction()

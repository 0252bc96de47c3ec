include(GoogleTest)

# Replaces the global allocation functions of the test binary (see support/alloc_guard.hpp).
add_library(trajmicro_alloc_guard OBJECT support/alloc_guard.cpp)
target_compile_features(trajmicro_alloc_guard PRIVATE cxx_std_20)

add_executable(trajmicro_tests
  core/validate_test.cpp
  core/rng_sampling_test.cpp
  core/metrics_cv_test.cpp
  core/no_allocation_test.cpp
  core/goals_test.cpp
  core/released_sampler_test.cpp
  core/track_buffer_test.cpp
  kernels/det_math_test.cpp
  kernels/fast_kernels_test.cpp
  kernels/hodge_laguerre_test.cpp
  kernels/kernel_sweep_fast_test.cpp
  kernels/kernel_sweep_scalar_blocks_test.cpp
  host/dataset_test.cpp
  host/benchmark_data_test.cpp
  host/evaluate_test.cpp
  host/replay_test.cpp
  host/safetensors_spec_test.cpp
  $<TARGET_OBJECTS:trajmicro_alloc_guard>)
# Each model family's own tests (codegen/models/<family>/tests).
get_property(family_tests GLOBAL PROPERTY TRAJMICRO_FAMILY_TESTS_SOURCES)
target_sources(trajmicro_tests PRIVATE ${family_tests})
target_include_directories(trajmicro_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(trajmicro_tests PRIVATE trajmicro_host trajmicro_models_host trajmicro_kernels_scalar_blocks GTest::gtest
                                              GTest::gtest_main)
if(TARGET trajmicro_kernels_lanes16)  # x86-64 (kernels/CMakeLists.txt)
  target_sources(trajmicro_tests PRIVATE kernels/kernel_sweep_lanes16_test.cpp)
  target_link_libraries(trajmicro_tests PRIVATE trajmicro_kernels_lanes16)
endif()
target_compile_features(trajmicro_tests PRIVATE cxx_std_20)
target_compile_definitions(trajmicro_tests PRIVATE TRAJMICRO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The headers most test files include, parsed once per build rather than once per file.
target_precompile_headers(trajmicro_tests PRIVATE <gtest/gtest.h> <nlohmann/json.hpp> <filesystem> <fstream> <map>
                          <memory> <random> <string> <vector>)
if(TARGET trajmicro-codegen)
  # Generated models for the bit-exactness tests (tests/host/generated_model_test.cpp), native
  # builds only (the generator is a build-machine tool): our SGCN ETH weights always; the authors'
  # Multiclass-SGCN SDD checkpoint when ../shared/checkpoints has it (read there, never copied).
  # The fast (hand-tuned) kernels are what ships; sgcn_eth_16_ref calls the reference kernels
  # and must give the same bits (the committed digest).
  trajmicro_add_model(sgcn_eth_16 SPEC ${PROJECT_SOURCE_DIR}/weights/sgcn_eth.json MAX_AGENTS 16)
  trajmicro_add_model(sgcn_eth_64 SPEC ${PROJECT_SOURCE_DIR}/weights/sgcn_eth.json MAX_AGENTS 64)
  trajmicro_add_model(sgcn_eth_16_ref SPEC ${PROJECT_SOURCE_DIR}/weights/sgcn_eth.json MAX_AGENTS 16 KERNELS ref)
  set(generated_models sgcn_eth_16 sgcn_eth_64 sgcn_eth_16_ref)
  # The families' own test models and the tests that use them (codegen/models/<family>/CMakeLists.txt).
  # A model whose weights are absent (an authors' checkpoint that ../shared lacks) is not generated;
  # the tests see TRAJMICRO_HAVE_MODEL_<target> for each one that is.
  get_property(family_test_models GLOBAL PROPERTY TRAJMICRO_FAMILY_TEST_MODELS)
  foreach(entry ${family_test_models})
    string(REPLACE "|" ";" fields "${entry}")
    list(GET fields 0 model_target)
    list(GET fields 1 model_spec)
    list(GET fields 2 model_agents)
    trajmicro_spec_weights(model_weights ${model_spec})
    if(NOT EXISTS ${model_weights})
      continue()
    endif()
    trajmicro_add_model(${model_target} SPEC ${model_spec} MAX_AGENTS ${model_agents})
    list(APPEND generated_models ${model_target})
    target_compile_definitions(trajmicro_tests PRIVATE TRAJMICRO_HAVE_MODEL_${model_target}=1)
  endforeach()
  get_property(family_model_tests GLOBAL PROPERTY TRAJMICRO_FAMILY_MODEL_TESTS_SOURCES)
  target_sources(trajmicro_tests PRIVATE ${family_model_tests})
  trajmicro_model_field(official_spec mcsgcn_sdd_official SPEC)  # empty when ../shared lacks the checkpoint
  if(official_spec)
    foreach(m 16 64)
      trajmicro_add_model(mcsgcn_official_${m} SPEC ${official_spec} MAX_AGENTS ${m})
      list(APPEND generated_models mcsgcn_official_${m})
    endforeach()
  endif()
  # Every other model this project trained (the registry's trained models, cmake/models.cmake)
  # at MaxAgents 16, bit-exact with its family's float reference on pseudo-random scenes (the
  # tool builds each at 128 for `trajmicro eval`). Optimised g++ builds only: these are
  # compile-heavy and the kernels' bits across flavours are already proven on sgcn_eth and the
  # official models. Per family, trained_<family>_headers.inc includes the models' headers and
  # trained_<family>_models.inc holds one line per model,
  #   TRAJMICRO_TRAINED_MODEL(<id>, <generated namespace>, "weights/<id>.json")
  # which the family's model tests define before including it (sgcn:
  # tests/host/generated_model_test.cpp; the others: their MODEL_TESTS).
  get_property(families GLOBAL PROPERTY TRAJMICRO_FAMILIES)
  foreach(family ${families})
    set(trained_${family}_headers "")
    set(trained_${family}_models "")
  endforeach()
  if(CMAKE_BUILD_TYPE STREQUAL "Release" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
    trajmicro_models(trained_ids KIND trained)
    foreach(stem ${trained_ids})
      if(stem STREQUAL "sgcn_eth")
        continue()
      endif()
      trajmicro_model_field(family ${stem} FAMILY)
      trajmicro_add_registered_model(trained_${stem}_16 ${stem} 16 trained_${family}_headers)
      list(APPEND generated_models trained_${stem}_16)
      string(APPEND trained_${family}_models
             "TRAJMICRO_TRAINED_MODEL(${stem}, trained_${stem}_16, \"weights/${stem}.json\")\n")
    endforeach()
  endif()
  foreach(family ${families})
    foreach(part headers models)
      file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/trained_${family}_${part}.inc
           CONTENT "${trained_${family}_${part}}")
    endforeach()
  endforeach()
  target_include_directories(trajmicro_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
  target_sources(trajmicro_tests PRIVATE host/codegen_test.cpp host/generated_model_test.cpp host/stream_model_test.cpp)
  target_link_libraries(trajmicro_tests PRIVATE trajmicro_codegen_lib ${generated_models})
  if(official_spec)
    target_compile_definitions(trajmicro_tests PRIVATE TRAJMICRO_HAVE_OFFICIAL_MODEL=1)
  endif()
  # The generated C headers and entry points from a C11 translation unit (tests/c/c_api_test.c):
  # the SGCN model's and, when the authors' checkpoint is here, UniEdge's with both samplers.
  enable_language(C)
  add_executable(trajmicro_c_api_test c/c_api_test.c)
  set_target_properties(trajmicro_c_api_test PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(trajmicro_c_api_test PRIVATE -Wall -Wextra -Werror -pedantic -ffp-contract=off)
  target_link_libraries(trajmicro_c_api_test PRIVATE sgcn_eth_16)
  if(TARGET uniedge_official_16)
    target_link_libraries(trajmicro_c_api_test PRIVATE uniedge_official_16)
    target_compile_definitions(trajmicro_c_api_test PRIVATE TRAJMICRO_HAVE_MODEL_uniedge_official_16=1)
  endif()
  add_test(NAME c_api.from_c COMMAND trajmicro_c_api_test)
  set_tests_properties(c_api.from_c PROPERTIES PASS_REGULAR_EXPRESSION "c_api_test: 0 failure\\(s\\)")
  # 1000 random scenes per generated model in optimised builds; the -O0 and sanitizer builds check
  # 100 (the float reference is slow there) and prove their bits equal through the committed digest.
  if(CMAKE_BUILD_TYPE STREQUAL "Debug" OR CMAKE_CXX_FLAGS MATCHES "sanitize")
    target_compile_definitions(trajmicro_tests PRIVATE TRAJMICRO_RANDOM_SCENES=100)
  endif()

  # The generator's command line: byte-identical output for the same inputs, and clear refusals.
  set(codegen_args --spec ${PROJECT_SOURCE_DIR}/weights/sgcn_eth.json --max-agents 8 --name det_check)
  add_test(NAME codegen.deterministic
           COMMAND ${CMAKE_COMMAND} -DCODEGEN=$<TARGET_FILE:trajmicro-codegen> "-DARGS=${codegen_args}"
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/codegen_determinism -P ${CMAKE_CURRENT_SOURCE_DIR}/codegen_determinism.cmake)
  add_test(NAME codegen.refuses_wrong_weights
           COMMAND trajmicro-codegen --spec ${PROJECT_SOURCE_DIR}/weights/sgcn_eth.json
                   --weights ${PROJECT_SOURCE_DIR}/weights/sgcn_hotel.safetensors --max-agents 8 --name x
                   --out-dir ${CMAKE_CURRENT_BINARY_DIR}/codegen_refused)
  add_test(NAME codegen.refuses_zero_capacity
           COMMAND trajmicro-codegen --spec ${PROJECT_SOURCE_DIR}/weights/sgcn_eth.json --max-agents 0 --name x
                   --out-dir ${CMAKE_CURRENT_BINARY_DIR}/codegen_refused)
  add_test(NAME codegen.refuses_non_spec
           COMMAND trajmicro-codegen --spec ${PROJECT_SOURCE_DIR}/tests/golden/index.json --max-agents 8 --name x
                   --out-dir ${CMAKE_CURRENT_BINARY_DIR}/codegen_refused)
  set_tests_properties(codegen.refuses_wrong_weights PROPERTIES PASS_REGULAR_EXPRESSION "not the weights the spec describes")
  set_tests_properties(codegen.refuses_zero_capacity PROPERTIES PASS_REGULAR_EXPRESSION "MaxAgents 0 outside")
  # A model name is a C++ namespace: a keyword or a reserved name would write code that does not
  # compile, so the generator refuses it.
  foreach(bad_name int class __x _X)
    add_test(NAME codegen.refuses_name_${bad_name}
             COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:trajmicro-codegen>;--spec;${PROJECT_SOURCE_DIR}/weights/sgcn_eth.json;--max-agents;8;--name;${bad_name};--out-dir;${CMAKE_CURRENT_BINARY_DIR}/codegen_refused"
                     "-DEXPECT=model name '${bad_name}' is (a C\\+\\+ keyword|reserved in C\\+\\+)"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)
  endforeach()
  set_tests_properties(codegen.refuses_non_spec PROPERTIES PASS_REGULAR_EXPRESSION "needs a string 'format'")
  # Its default kernel set is trajmicro_add_model's (fast), and --help says so.
  add_test(NAME codegen.help_states_default_kernels
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:trajmicro-codegen>;--help" -DEXIT_CODE=0
                   "-DEXPECT=--kernels TEXT:.ref,fast.=fast.*the default, as trajmicro_add_model's"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)
  # `trajmicro eval` through the generated code on the ETH test split (70 windows, under a second):
  # our SGCN ETH weights reproduce PyTorch's mean-trajectory error to the printed digits (the
  # forward is bit-exact; the mean trajectory is seed free) and a best-of-20 ADE near its 0.749 m.
  # UniEdge's deployable protocol through the generated code (goal database, one forward per
  # hypothesis), end to end on the ETH test split: every window evaluated, none refused.
  trajmicro_model_field(uniedge_spec uniedge_eth_official SPEC)
  if(uniedge_spec AND EXISTS ${PROJECT_SOURCE_DIR}/../shared/data/eth-ucy/eth/test)
    add_test(NAME cli.eval_generated_uniedge_deployable
             COMMAND trajmicro eval --model uniedge-eth-official --data ${PROJECT_SOURCE_DIR}/../shared/data/eth-ucy
                     --split eth --goals 5 --json)
    set_tests_properties(cli.eval_generated_uniedge_deployable PROPERTIES
      PASS_REGULAR_EXPRESSION "\"protocol\": \"deployable: goals from the model's goal database[^\n]*\n.*\"windows\": 70,[^}]*\"agents\": 181,[^}]*\"rejected_windows\": 0,")
  endif()
  if(EXISTS ${PROJECT_SOURCE_DIR}/../shared/data/eth-ucy/eth/test)
    add_test(NAME cli.eval_generated_sgcn_eth
             COMMAND trajmicro eval --model sgcn --data ${PROJECT_SOURCE_DIR}/../shared/data/eth-ucy --split eth --json)
    set_tests_properties(cli.eval_generated_sgcn_eth PROPERTIES
      PASS_REGULAR_EXPRESSION "\"best_of_k.ade\": 0\\.7[345][0-9]*,.*\"mean_traj.ade\": 0\\.9158")
    # Replay == eval (issue 18): every ETH/UCY and SDD test file fed to the track buffer frame by
    # frame gives, for every window of the windowed evaluation, its head and samples bit for bit
    # (exit 1 otherwise); at the data's rate and upsampled; SGCN and Multiclass-SGCN on every window,
    # UniEdge (one forward per goal hypothesis) on ETH's.
    # Under the sanitizers the first 50 windows of each file (the SDD check took 200 s under ASan
    # here, 12 s in release): the memory checks need the path, the plain builds check every window.
    set(eth_ucy ${PROJECT_SOURCE_DIR}/../shared/data/eth-ucy)
    set(every_window "")
    if(CMAKE_CXX_FLAGS MATCHES "sanitize")
      set(every_window --windows-per-file 50)
    endif()
    add_test(NAME cli.replay_equals_eval_eth_ucy
             COMMAND trajmicro replay --model sgcn --data ${eth_ucy} --compare-eval ${every_window})
    add_test(NAME cli.replay_equals_eval_eth_ucy_10hz
             COMMAND trajmicro replay --model sgcn --data ${eth_ucy} --rate 10 --compare-eval --windows-per-file 100)
    set(replay_tests cli.replay_equals_eval_eth_ucy cli.replay_equals_eval_eth_ucy_10hz)
    if(EXISTS ${PROJECT_SOURCE_DIR}/../shared/data/sdd/test)
      add_test(NAME cli.replay_equals_eval_sdd
               COMMAND trajmicro replay --model mcsgcn --data ${PROJECT_SOURCE_DIR}/../shared/data/sdd --compare-eval
                       ${every_window})
      add_test(NAME cli.replay_equals_eval_sdd_30hz
               COMMAND trajmicro replay --model mcsgcn --data ${PROJECT_SOURCE_DIR}/../shared/data/sdd --rate 30
                       --compare-eval --windows-per-file 20)
      list(APPEND replay_tests cli.replay_equals_eval_sdd cli.replay_equals_eval_sdd_30hz)
    endif()
    if(uniedge_spec)
      add_test(NAME cli.replay_equals_eval_uniedge
               COMMAND trajmicro replay --model uniedge-eth-official --data ${eth_ucy} --split eth --samples 5
                       --compare-eval)
      list(APPEND replay_tests cli.replay_equals_eval_uniedge)
    endif()
    set_tests_properties(${replay_tests} PROPERTIES PASS_REGULAR_EXPRESSION
                         "replay == eval: every window's head and samples are the windowed path's bits")
    add_test(NAME cli.replay_tracked_scenes COMMAND trajmicro replay --model sgcn --data ${eth_ucy} --split hotel
                                                    --scenes tracked --json)
    set_tests_properties(cli.replay_tracked_scenes PROPERTIES PASS_REGULAR_EXPRESSION
                         "\"scenes\": \"tracked\".*\"hotel\": {[^}]*\"scenes\": [1-9][0-9]*,[^}]*\"update_us.p99\"")
    add_test(NAME cli.replay_refuses_the_published_protocol
             COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:trajmicro>;replay;--model;sgcn;--data;${eth_ucy};--protocol;published"
                     "-DEXPECT=the published protocol reads the true future" -DEXIT_CODE=2
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)
  endif()
  # Install, then find_package(trajmicro) from an out-of-tree project that generates its own model
  # (one build flavour is enough: it tests the package, not the compiler).
  if(CMAKE_BUILD_TYPE STREQUAL "Release" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
    add_test(NAME install.find_package_consumer
             COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer
                     -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DSPEC=${PROJECT_SOURCE_DIR}/weights/sgcn_eth.json
                     -DGENERATOR=${CMAKE_GENERATOR} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
    set_tests_properties(install.find_package_consumer PROPERTIES TIMEOUT 300)
  endif()
  # `trajmicro plot` through cairo: a PNG and an SVG of one ETH window; an out-of-range window fails.
  if(EXISTS ${PROJECT_SOURCE_DIR}/../shared/data/eth-ucy/eth/test AND TARGET PkgConfig::Cairo)
    foreach(ext png svg)
      add_test(NAME cli.plot_${ext}
               COMMAND trajmicro plot --model sgcn --data ${PROJECT_SOURCE_DIR}/../shared/data/eth-ucy --split eth
                       --window 20 --out ${CMAKE_CURRENT_BINARY_DIR}/eth_window_20.${ext})
      set_tests_properties(cli.plot_${ext} PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*eth_window_20\\.${ext}")
    endforeach()
    add_test(NAME cli.plot_rejects_missing_window
             COMMAND trajmicro plot --model sgcn --data ${PROJECT_SOURCE_DIR}/../shared/data/eth-ucy --split eth
                     --window 70 --out ${CMAKE_CURRENT_BINARY_DIR}/none.png)
    set_tests_properties(cli.plot_rejects_missing_window PROPERTIES PASS_REGULAR_EXPRESSION "out of range")
    # A goal-conditioned model's picture draws its goal hypotheses: one per sample (deployable), the
    # one goal of the true future (published).
    if(uniedge_spec)
      add_test(NAME cli.plot_goal_hypotheses
               COMMAND trajmicro plot --model uniedge-eth-official --data ${PROJECT_SOURCE_DIR}/../shared/data/eth-ucy
                       --split eth --window 20 --samples 5 --out ${CMAKE_CURRENT_BINARY_DIR}/uniedge_window_20.svg)
      set_tests_properties(cli.plot_goal_hypotheses PROPERTIES PASS_REGULAR_EXPRESSION
                           "wrote .*uniedge_window_20\\.svg \\(5 goal hypotheses per agent\\)")
      add_test(NAME cli.plot_published_goal
               COMMAND trajmicro plot --model uniedge-eth-official --protocol published
                       --data ${PROJECT_SOURCE_DIR}/../shared/data/eth-ucy --split eth --window 20 --samples 5
                       --out ${CMAKE_CURRENT_BINARY_DIR}/uniedge_window_20_published.png)
      set_tests_properties(cli.plot_published_goal PROPERTIES PASS_REGULAR_EXPRESSION "\\(1 goal hypothesis per agent\\)")
    endif()
  endif()
  foreach(m ${generated_models})
    list(APPEND firmware_libraries $<TARGET_FILE:${m}>)
  endforeach()
endif()
if(TARGET trajmicro_host_digest)
  target_link_libraries(trajmicro_tests PRIVATE trajmicro_host_digest)
  target_compile_definitions(trajmicro_tests PRIVATE TRAJMICRO_HAVE_SHA256=1)
endif()
gtest_discover_tests(trajmicro_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The CLI end to end on the shipped synthetic scenes: it must run, and its JSON must carry the keys.
add_test(NAME cli.eval_synthetic_json
         COMMAND trajmicro eval --model cv-gauss --data ${PROJECT_SOURCE_DIR}/tests/data/synthetic --json)
set_tests_properties(cli.eval_synthetic_json PROPERTIES
  PASS_REGULAR_EXPRESSION "\"best_of_k.ade\".*\"mean_of_k.fde\".*\"mean_traj.ade\"")

# What a user sees when something is wrong: a non-zero exit and a message that says what
# (tests/cli_expect.cmake). cli_<name>: the command line (a ;-list), then the expected and (where
# a wrong message once followed) the forbidden output.
set(synthetic ${PROJECT_SOURCE_DIR}/tests/data/synthetic)
# The tool as a command line, behind the cross presets' emulator (cmake -P runs it directly).
set(trajmicro_cli ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:trajmicro>)
set(cli_unknown_model "${trajmicro_cli};eval;--model;nope;--data;${synthetic}")
set(cli_unknown_model_expect "unknown model 'nope' \\(available: cv, cv-gauss")
set(cli_missing_data "${trajmicro_cli};eval;--model;cv;--data;${synthetic}/absent")
set(cli_missing_data_expect "synthetic/absent: no such file or folder")
set(cli_data_not_a_folder "${trajmicro_cli};eval;--model;cv;--data;${synthetic}/test/crossing.txt")
set(cli_data_not_a_folder_expect "crossing.txt: not a folder")
set(cli_data_without_splits "${trajmicro_cli};eval;--model;cv;--data;${PROJECT_SOURCE_DIR}/docs")
set(cli_data_without_splits_expect "docs: neither a split folder \\(with test/\\) nor a folder of splits")
set(cli_strict_stops "${trajmicro_cli};eval;--model;cv;--data;${PROJECT_SOURCE_DIR}/tests/data/malformed;--strict")
set(cli_strict_stops_expect "malformed/test: stopped at a malformed line \\(--strict\\):.*crossing.txt:5: column 3")
set(cli_strict_stops_forbid "skipped|cannot read")
set(cli_predict_window_range "${trajmicro_cli};predict;--model;cv;--data;${synthetic};--window;99999")
set(cli_predict_window_range_expect "predict: --window 99999 out of range \\([0-9]+ test windows in synthetic\\)")
# --strict on `windows` says why it stops, and prints no half table.
set(cli_windows_strict "${trajmicro_cli};windows;--data;${PROJECT_SOURCE_DIR}/tests/data/malformed;--strict")
set(cli_windows_strict_expect "malformed/test: stopped at a malformed line \\(--strict\\):.*crossing.txt:5: column 3")
set(cli_windows_strict_forbid "split +part +windows")
# Track files that hold nothing are called that, not "no readable file".
set(cli_empty_files "${trajmicro_cli};eval;--model;cv;--data;${PROJECT_SOURCE_DIR}/tests/data/empty_file")
set(cli_empty_files_expect "empty_file/test: 2 .txt track file\\(s\\), all empty or blank: no data line")
set(cli_messages unknown_model missing_data data_not_a_folder data_without_splits strict_stops predict_window_range
    windows_strict empty_files)
if(TARGET trajmicro-codegen)  # the CLI has the generated models (tools/trajmicro)
  # A model without weights for the split lists the splits it has, not the models.
  set(cli_model_without_split "${trajmicro_cli};eval;--model;sgcn;--data;${synthetic}")
  set(cli_model_without_split_expect "model 'sgcn' has no weights for split synthetic \\(it has weights for: eth, hotel")
  set(cli_model_without_split_forbid "cv-gauss")
  list(APPEND cli_messages model_without_split)
endif()
foreach(name ${cli_messages})
  set(forbid "")
  if(DEFINED cli_${name}_forbid)
    set(forbid "-DFORBID=${cli_${name}_forbid}")
  endif()
  add_test(NAME cli.message_${name}
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${cli_${name}}" "-DEXPECT=${cli_${name}_expect}" ${forbid}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)
endforeach()
# A split that yields no window is an error, not a table of zeros; a blank first line does not
# make an ETH/UCY file look like SDD.
set(cli_no_windows "${trajmicro_cli};eval;--model;cv;--data;${PROJECT_SOURCE_DIR}/tests/data/no_windows")
add_test(NAME cli.message_no_windows
         COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${cli_no_windows}" "-DEXPECT=short.txt: yields no window.*no_windows/test has no scene window \\(1 track files\\): nothing to evaluate"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)
add_test(NAME cli.blank_first_line_is_still_eth_ucy
         COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${trajmicro_cli};eval;--model;cv;--data;${PROJECT_SOURCE_DIR}/tests/data/blank_first_line;--json"
                 "-DEXPECT=\"windows\": 21," -DFORBID=malformed -DEXIT_CODE=0 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)
# Names that are not UTF-8 do not abort the JSON output (host builds: the script runs the tool).
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME cli.non_utf8_names
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_non_utf8.sh $<TARGET_FILE:trajmicro> ${synthetic}
                   ${CMAKE_CURRENT_BINARY_DIR}/non_utf8)
  set_tests_properties(cli.non_utf8_names PROPERTIES PASS_REGULAR_EXPRESSION "non-UTF-8 names: ok")
endif()
# The skipping default reports the bad line and goes on.
add_test(NAME cli.malformed_line_skipped
         COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${trajmicro_cli};eval;--model;cv;--data;${PROJECT_SOURCE_DIR}/tests/data/malformed"
                 "-DEXPECT=1 malformed line\\(s\\) skipped.*crossing.txt:5:.*malformed +[1-9][0-9]* " -DEXIT_CODE=0
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)
# `models` lists the shipped models and, with --data, evaluates each (here on the synthetic scenes).
add_test(NAME cli.models_list COMMAND trajmicro models)
set_tests_properties(cli.models_list PROPERTIES PASS_REGULAR_EXPRESSION "model +split +architecture.*cv, cv-gauss")
if(TARGET trajmicro-codegen)
  add_test(NAME cli.models_on_synthetic_scenes COMMAND trajmicro models --data ${synthetic} --no-progress)
  set_tests_properties(cli.models_on_synthetic_scenes PROPERTIES
    PASS_REGULAR_EXPRESSION "sgcn +eth +deployable = published +[0-9]+ +[0-9.]+ +[0-9.]+ +- +m.*sgcn +zara2 +deployable")
endif()
# `plot` draws the synthetic scenes too, and has no --json (`predict --json` prints the numbers).
if(TARGET PkgConfig::Cairo)
  add_test(NAME cli.plot_synthetic
           COMMAND trajmicro plot --model cv-gauss --data ${synthetic} --window 3 --out ${CMAKE_CURRENT_BINARY_DIR}/synthetic_3.png)
  set_tests_properties(cli.plot_synthetic PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*synthetic_3\\.png")
  # `replay --out`: a PNG per scene and the animated GIF, which the tool reads back with giflib.
  add_test(NAME cli.replay_animation
           COMMAND trajmicro replay --model cv-gauss --data ${synthetic} --scenes tracked --samples 5 --frames 4
                   --out ${CMAKE_CURRENT_BINARY_DIR}/replay_animation)
  set_tests_properties(cli.replay_animation PROPERTIES PASS_REGULAR_EXPRESSION
                       "wrote 4 frames of crossing\\.txt and .*replay\\.gif \\(4 frames read back\\)")
endif()
set(cli_plot_has_no_json "${trajmicro_cli};plot;--model;cv;--data;${synthetic};--window;3;--out;x.png;--json")
set(cli_plot_has_no_json_expect "not expected: --json")
add_test(NAME cli.message_plot_has_no_json
         COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${cli_plot_has_no_json}" "-DEXPECT=${cli_plot_has_no_json_expect}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)
# `predict` prints the raw head, the samples and the status of one window as JSON.
add_test(NAME cli.predict_json
         COMMAND trajmicro predict --model cv-gauss --data ${synthetic} --window 3 --samples 4 --json)
set_tests_properties(cli.predict_json PROPERTIES
  PASS_REGULAR_EXPRESSION "\"status\":\"ok\".*\"head_fields\":\\[\"mean_dx\",\"mean_dy\",\"log_sx\",\"log_sy\",\"rho_raw\"\\],\"head\":\\[\\[\\[.*\"samples\":\\[\\[\\[\\[")

# Firmware libraries (and the generated models) must not reference heap, libm transcendentals, iostream, exceptions or RTTI.
# (Sanitizer builds add their own runtime references, so the check runs on plain builds only.)
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_test(NAME firmware.symbols
           COMMAND ${CMAKE_COMMAND} -E env NM=${CMAKE_NM}
                   ${CMAKE_CURRENT_SOURCE_DIR}/check_firmware_symbols.sh $<TARGET_FILE:trajmicro_core>
                   $<TARGET_FILE:trajmicro_kernels> ${firmware_libraries})
endif()

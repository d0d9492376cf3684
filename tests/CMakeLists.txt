# Cross-layer integration tests: the walk engine on the simulated Nao, and the CLI.
naowalk_add_test(loop_scenarios_test SOURCES scenarios_test.cc LIBS naowalk_loop)
# Every shipped YAML file reads back as recorded in golden/shipped_configs.txt, by each loader.
naowalk_add_test(shipped_configs_test SOURCES shipped_configs_test.cc LIBS naowalk_walk_tuning naowalk_common)

if(NAOWALK_BUILD_TESTS)
  # Golden runs: each scenario replayed against its recorded trajectory, bit for bit.
  foreach(scenario forward omni lateral backward turn stop-and-go stand push)
    add_test(NAME golden_${scenario}
             COMMAND $<TARGET_FILE:naowalk> walk --scenario ${scenario} --quiet
                     --check ${CMAKE_CURRENT_SOURCE_DIR}/golden/${scenario}.csv)
  endforeach()
  # The ideal timing (not SimSpark) is the world naowalk had before SimSpark's: its forward walk
  # with the parameters of that time still repeats that world's golden run bit for bit.
  add_test(NAME golden_ideal_forward
           COMMAND $<TARGET_FILE:naowalk> walk --scenario forward --timing ideal --quiet
                   --params ${CMAKE_CURRENT_SOURCE_DIR}/data/simspark/walk_hand_params.yaml
                   --check ${CMAKE_CURRENT_SOURCE_DIR}/golden/ideal_forward.csv)
  add_test(NAME cli_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input_test.sh $<TARGET_FILE:naowalk>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME cli_usage COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_usage_test.sh $<TARGET_FILE:naowalk>)
  add_test(NAME disk_full COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/disk_full_test.sh $<TARGET_FILE:naowalk>
           ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/disk_full)
  set_tests_properties(disk_full PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
  find_program(PYTHON3_FOR_PLOTS NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(PYTHON3_FOR_PLOTS)
    add_test(NAME plot_script_on_samples COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/data/plots/run_plot_test.sh)
  endif()
endif()

# Not under the sanitizers: the installed libraries would then need the sanitizer runtimes too.
if(NAOWALK_BUILD_TESTS AND NOT NAOWALK_SANITIZE)
  add_test(NAME install_and_build_example_controller
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_example_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install_and_build_example_controller PROPERTIES TIMEOUT 600)
endif()

# Fuzz targets (NAOWALK_FUZZ) and the replay of their corpora (tests/fuzz/CMakeLists.txt).
if((NAOWALK_FUZZ OR NAOWALK_BUILD_TESTS) AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
naowalk_add_test(simspark_fidelity_test SOURCES simspark_fidelity_test.cc LIBS naowalk_loop)

# naowalk agent (tools/agent/): the perception reader against the recorded transcripts and
# naowalk's world, and sessions against a loopback server that replays them.
if(NAOWALK_BUILD_TESTS)
  add_library(naowalk_agent_testing STATIC agent_support.cc)
  target_link_libraries(naowalk_agent_testing PUBLIC naowalk_agent naowalk_loop PRIVATE naowalk_warnings)
  target_compile_definitions(naowalk_agent_testing PRIVATE NAOWALK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
naowalk_add_test(agent_perception_test SOURCES agent_perception_test.cc LIBS naowalk_agent_testing)
naowalk_add_test(agent_session_test SOURCES agent_session_test.cc LIBS naowalk_agent_testing)
if(NAOWALK_BUILD_TESTS)
  add_executable(agent_replay_server agent_replay_server_main.cc)
  target_link_libraries(agent_replay_server PRIVATE naowalk_agent_testing naowalk_warnings)
  add_test(NAME agent_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/agent_cli_test.sh $<TARGET_FILE:naowalk>
           $<TARGET_FILE:agent_replay_server> ${CMAKE_CURRENT_BINARY_DIR}/agent_cli)
  set_tests_properties(agent_cli PROPERTIES TIMEOUT 600)
endif()

# naowalk serve (tools/server/): naowalk agent against it, byte-for-byte determinism, bad input.
naowalk_add_test(serve_test SOURCES serve_test.cc LIBS naowalk_server naowalk_agent naowalk_loop)
naowalk_add_test(serve_transcript_test SOURCES serve_transcript_test.cc LIBS naowalk_server naowalk_agent_testing)

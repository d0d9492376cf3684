# Thin executables and their shared helpers.
# CLI11 (header-only, Debian libcli11-dev) parses the command line, inside common/command_line.cc.
find_package(CLI11 2.1 CONFIG QUIET)
if(NOT CLI11_FOUND)
  message(FATAL_ERROR "naowalk needs CLI11 2.1 or later for its command line (CLI/CLI.hpp): on Debian 12 "
                      "run tools/scripts/install_deps.sh or apt-get install libcli11-dev")
endif()
# nlohmann/json (header-only, Debian nlohmann-json3-dev) writes and reads every JSON, inside
# common/summary.cc.
find_package(nlohmann_json 3.10 CONFIG QUIET)
if(NOT nlohmann_json_FOUND)
  message(FATAL_ERROR "naowalk needs nlohmann/json 3.10 or later for its JSON (nlohmann/json.hpp): on Debian 12 "
                      "run tools/scripts/install_deps.sh or apt-get install nlohmann-json3-dev")
endif()
add_library(naowalk_common
  common/atomic_file.cc
  common/command_line.cc
  common/data_dir.cc
  common/progress.cc
  common/summary.cc
)
target_include_directories(naowalk_common PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
# Build-only: header-only, so the installed naowalk_common asks nothing of its users.
target_link_libraries(naowalk_common PRIVATE $<BUILD_INTERFACE:CLI11::CLI11>
                                             $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> naowalk_warnings)
naowalk_add_test(common_atomic_file_test SOURCES common/atomic_file_test.cc LIBS naowalk_common)
naowalk_add_test(common_progress_test SOURCES common/progress_test.cc LIBS naowalk_common)
naowalk_add_test(common_summary_test SOURCES common/summary_test.cc LIBS naowalk_common)
naowalk_add_test(common_data_dir_test SOURCES common/data_dir_test.cc LIBS naowalk_common)
naowalk_add_test(common_command_line_test SOURCES common/command_line_test.cc LIBS naowalk_common)

# The CLI's sources are in cli/: one cmd_<command>.cc per command, what they share
# (command_support.cc, walk_outputs.cc) and main (naowalk.cc).
add_executable(naowalk
  cli/naowalk.cc
  cli/cmd_model_stand.cc
  cli/cmd_render.cc
  cli/cmd_walk.cc
  cli/cmd_push.cc
  cli/cmd_lqg.cc
  cli/cmd_optimize.cc
  cli/cmd_tune.cc
  cli/cmd_agent.cc
  cli/cmd_serve.cc
  cli/command_support.cc
  cli/run_records.cc
  cli/walk_outputs.cc
)
# The CLI finds its data at <exe>/../share/naowalk (tools/common/data_dir.h): installed, that is
# <prefix>/share/naowalk; in the build tree, build/share/naowalk linking to the source tree.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/naowalk)
foreach(dir models configs docs tools)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${dir} ${PROJECT_BINARY_DIR}/share/naowalk/${dir} SYMBOLIC)
endforeach()
target_compile_definitions(naowalk PRIVATE NAOWALK_VERSION="${PROJECT_VERSION}")
target_link_libraries(naowalk PRIVATE naowalk_server naowalk_agent naowalk_loop naowalk_sim naowalk_config naowalk_common naowalk_warnings)
# naowalk_optimize is defined later (tools/optimize); with NAOWALK_WITH_MPI and MPI found it
# carries NAOWALK_HAVE_MPI=1 and MPI::MPI_CXX as PUBLIC usage requirements, so naowalk gets
# both from this link.
target_link_libraries(naowalk PRIVATE naowalk_optimize naowalk_walk_tuning)
if(TARGET naowalk_render)
  target_link_libraries(naowalk PRIVATE naowalk_render)
  target_compile_definitions(naowalk PRIVATE NAOWALK_HAVE_RENDER)
endif()

# naowalk optimize and lqg end to end on the built binary (small runs; see the script).
if(NAOWALK_BUILD_TESTS)
  foreach(case threads errors resume kill10 lqg)
    if(case STREQUAL "lqg")
      set(name naowalk_lqg_cli_test)
    else()
      set(name naowalk_optimize_cli_${case}_test)
    endif()
    add_test(NAME ${name}
      COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/optimize_cli_test.sh $<TARGET_FILE:naowalk>
        ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_test_${case} ${case})
    set_tests_properties(${name} PROPERTIES TIMEOUT 600)
  endforeach()
endif()

# naowalk render from a walk log: video frame count and size, still frame, bad input, and the
# simulation unchanged by --video.
if(NAOWALK_BUILD_TESTS AND TARGET naowalk_render)
  find_program(FFMPEG ffmpeg)
  find_program(FFPROBE ffprobe)
  if(FFMPEG AND FFPROBE)
    add_test(NAME render_cli_from_log
             COMMAND bash ${PROJECT_SOURCE_DIR}/tests/render_cli_test.sh $<TARGET_FILE:naowalk> ${FFPROBE})
    set_tests_properties(render_cli_from_log PROPERTIES TIMEOUT 600)
  endif()
endif()

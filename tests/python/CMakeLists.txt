# The Python module's tests (pytest, Debian python3-pytest), run on the build tree's package:
# PYTHONPATH points at it inside each test command, not in the user's environment.
if(NOT NAOWALK_BUILD_TESTS)
  return()
endif()
# An AddressSanitizer-instrumented extension cannot load into Debian's uninstrumented python
# (the ASan runtime must come first), so the sanitizer build leaves these out; the same C++
# task logic runs under the sanitizers in envs_walk_env_test.
if(NAOWALK_SANITIZE)
  message(STATUS "naowalk Python tests: skipped in the sanitizer build (see tests/python/CMakeLists.txt)")
  return()
endif()
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE _pytest_rc OUTPUT_QUIET ERROR_QUIET)
if(NOT _pytest_rc EQUAL 0)
  message(STATUS "naowalk Python tests: skipped (needs python3-pytest)")
  return()
endif()
foreach(name api agent policy env step_residual vector_env benchmark ppo_example world_state run)
  add_test(NAME python_${name}_test
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${NAOWALK_PYTHON_BUILD_DIR} PYTHONDONTWRITEBYTECODE=1
                   NAOWALK_SOURCE_DIR=${PROJECT_SOURCE_DIR} NAOWALK_CLI=$<TARGET_FILE:naowalk> NAOWALK_REPLAY_SERVER=$<TARGET_FILE:agent_replay_server>
                   ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider -rs ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_${name}_test PROPERTIES TIMEOUT 900)
endforeach()

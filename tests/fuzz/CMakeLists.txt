# Fuzzing of every reader of untrusted input (URDF, world/scenario/walk YAML, ga.yaml, GA
# checkpoints, golden runs, the server perceptions naowalk agent reads).
#
# Normal build (NAOWALK_BUILD_TESTS): fuzz_regression_test replays tests/fuzz/corpus/*/ and
# tests/fuzz/regressions/*/ through the same entry functions the fuzzers use.
#
# NAOWALK_FUZZ=ON (clang only): one libFuzzer binary per target plus a 20 s CTest smoke run
# of each on its seed corpus. The fuzzer binaries get -fsanitize=fuzzer,address,undefined
# here; for coverage feedback and sanitizer checks *inside* the project's libraries, those
# must be compiled instrumented too, which this file cannot do for targets it does not own.
# Configure the whole build for that:
#   CXX=clang++ cmake -S . -B build-fuzz -DNAOWALK_FUZZ=ON -DNAOWALK_WITH_MPI=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
#     -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer"
# (yaml-cpp, urdfdom and ODE are the system's builds and stay uninstrumented either way).

set(NAOWALK_FUZZ_TARGETS fuzz_urdf fuzz_world_config fuzz_scenario_params fuzz_checkpoint fuzz_ga_config
    fuzz_golden_run fuzz_perception fuzz_server_input)
set(NAOWALK_FUZZ_SOURCES_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# The target bodies, without libFuzzer entry points.
add_library(naowalk_fuzz_bodies STATIC
  fuzz_oracle.cc
  fuzz_urdf.cc
  fuzz_world_config.cc
  fuzz_scenario_params.cc
  fuzz_checkpoint.cc
  fuzz_ga_config.cc
  fuzz_golden_run.cc
  fuzz_perception.cc
  fuzz_server_input.cc
)
target_include_directories(naowalk_fuzz_bodies PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(naowalk_fuzz_bodies PUBLIC naowalk_protocol naowalk_agent naowalk_loop naowalk_sim naowalk_walk naowalk_optimize
                      PRIVATE naowalk_warnings)
# fuzz_perception reads the robot models and the joint map from the source tree.
target_compile_definitions(naowalk_fuzz_bodies PRIVATE NAOWALK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(NAOWALK_BUILD_TESTS)
  naowalk_add_test(fuzz_regression_test SOURCES fuzz_regression_test.cc LIBS naowalk_fuzz_bodies)
endif()

if(NAOWALK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "NAOWALK_FUZZ needs clang++ (libFuzzer); configure with CXX=clang++")
  endif()
  if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
    message(WARNING "NAOWALK_FUZZ: the project's libraries are not compiled with "
                    "-fsanitize=fuzzer-no-link,address,undefined, so the fuzzers get no coverage "
                    "feedback from them; see tests/fuzz/CMakeLists.txt")
  endif()
  # Without NAOWALK_BUILD_TESTS the top level does not enable testing; the smoke runs are then
  # run with `ctest --test-dir <build>/tests/fuzz`.
  if(NOT NAOWALK_BUILD_TESTS)
    enable_testing()
  endif()
  set(_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
  foreach(target ${NAOWALK_FUZZ_TARGETS})
    add_executable(${target} ${target}.cc fuzz_oracle.cc)
    target_compile_definitions(${target} PRIVATE NAOWALK_FUZZ)
    target_compile_options(${target} PRIVATE ${_fuzz_flags})
    target_link_options(${target} PRIVATE ${_fuzz_flags})
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
    target_compile_definitions(${target} PRIVATE NAOWALK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_libraries(${target} PRIVATE naowalk_protocol naowalk_agent naowalk_loop naowalk_sim naowalk_walk naowalk_optimize
                          naowalk_warnings)
    # Smoke run: new inputs go to the build tree, never into the source corpus.
    set(_work ${CMAKE_CURRENT_BINARY_DIR}/smoke/${target})
    file(MAKE_DIRECTORY ${_work}/corpus)
    add_test(NAME ${target}_smoke
             COMMAND ${target} -max_total_time=20 -rss_limit_mb=2048 -timeout=10
                     -artifact_prefix=${_work}/ ${_work}/corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}
             WORKING_DIRECTORY ${_work})
    # The known third-party leaks (lsan.supp) are not findings of a smoke run either.
    set_tests_properties(${target}_smoke PROPERTIES TIMEOUT 120 LABELS fuzz ENVIRONMENT
                         "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
  endforeach()
endif()

cmake_minimum_required(VERSION 3.22)
project(naowalk VERSION 0.1.0 LANGUAGES CXX)

# naowalk: a simulated SimSpark Nao in a native ODE world, driven in-process by the
# Kasaei-Lau-Pereira walk engine. Layers, each its own target:
#   walk/            naowalk_walk      pure walk engine (std + Eigen)
#   sim/             naowalk_sim       URDF -> ODE world, servos, sensors
#   sim/render/      naowalk_render    OSMesa renderer of sim scene snapshots (optional)
#   tools/loop/      naowalk_loop      the one layer coupling walk and sim; scenarios
#   tools/optimize/  naowalk_optimize  GA / CMA-ES batch optimiser (threads, optional MPI)
#   tools/python/    naowalk_envs      learning environments; the naowalk Python module (optional)
#   tools/           naowalk           the CLI

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(NAOWALK_WERROR "Treat warnings as errors" OFF)
option(NAOWALK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NAOWALK_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(NAOWALK_WITH_MPI "Build the MPI batch evaluator for naowalk optimize (when MPI is found)" ON)
option(NAOWALK_WITH_RENDER "Build the OSMesa renderer when OSMesa is found" ON)
option(NAOWALK_BUILD_TESTS "Build the GoogleTest suites" ON)
option(NAOWALK_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

add_library(naowalk_warnings INTERFACE)
target_compile_options(naowalk_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${NAOWALK_WERROR}>:-Werror>)
if(NAOWALK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
if(NAOWALK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # House style: every C++ file as the root .clang-format lays it out (skipped, not failed, with
  # a clang-format other than Debian 12's 14).
  add_test(NAME format_check COMMAND bash ${PROJECT_SOURCE_DIR}/tools/scripts/check_format.sh)
  set_tests_properties(format_check PROPERTIES SKIP_RETURN_CODE 77)
  # Layers: yaml-cpp only inside naowalk_config (sim/strict_yaml.*), which links it PRIVATE.
  add_test(NAME layers_check COMMAND bash ${PROJECT_SOURCE_DIR}/tools/scripts/check_layers.sh)
endif()
if(NAOWALK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Helper for unit tests that sit beside the code they test.
function(naowalk_add_test name)
  if(NOT NAOWALK_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main naowalk_warnings)
  target_compile_definitions(${name} PRIVATE
    NAOWALK_SOURCE_DIR="${PROJECT_SOURCE_DIR}" NAOWALK_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

add_subdirectory(walk)
add_subdirectory(sim)
set(NAOWALK_SKIP_DIRS "" CACHE STRING "Developer aid: subdirectories to leave out of the build")
foreach(dir tools tools/protocol tools/loop tools/agent tools/server tools/optimize tools/python tests)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir}/CMakeLists.txt AND NOT dir IN_LIST NAOWALK_SKIP_DIRS)
    add_subdirectory(${dir})
  endif()
endforeach()

# Installable package: libraries, headers, models and configs; find_package(naowalk).
if(NOT DEFINED NAOWALK_OPTIMIZE_HAVE_MPI)
  set(NAOWALK_OPTIMIZE_HAVE_MPI OFF)
endif()
include(GNUInstallDirs)
set(naowalk_installed_scripts tools/scripts/plot.py tools/scripts/validate_walk.sh tools/scripts/pick_robust_genome.py
    tools/scripts/joint_saturation.py tools/scripts/sample_efficiency.py)
list(TRANSFORM naowalk_installed_scripts PREPEND ${PROJECT_SOURCE_DIR}/)
include(CMakePackageConfigHelpers)
set(naowalk_installed_libraries naowalk_config naowalk_geometry naowalk_sensor_model naowalk_sim naowalk_walk
    naowalk_loop naowalk_common naowalk_warnings)
set(naowalk_installed_headers sim walk tools/loop tools/common)
if(TARGET naowalk_walk_tuning)
  # The optimiser (GA, CMA-ES, ask/tell, the run loop) and the walk-tuning problem on it.
  list(APPEND naowalk_installed_libraries naowalk_optimize naowalk_walk_tuning)
  list(APPEND naowalk_installed_headers tools/optimize)
endif()
install(TARGETS ${naowalk_installed_libraries}
        EXPORT naowalkTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(TARGET naowalk)
  install(TARGETS naowalk RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
foreach(dir ${naowalk_installed_headers})
  # *_internal.h headers are private to their library's .cc files (sim/world_internal.h).
  install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${dir} FILES_MATCHING PATTERN "*.h"
          PATTERN "render" EXCLUDE PATTERN "*_internal.h" EXCLUDE)
endforeach()
install(DIRECTORY models configs DESTINATION ${CMAKE_INSTALL_DATADIR}/naowalk)
# The documents the help names (docs/agent.md, ...) and the scripts that work on naowalk's
# outputs, beside the data: <prefix>/share/naowalk/{docs,tools/scripts}.
install(DIRECTORY docs DESTINATION ${CMAKE_INSTALL_DATADIR}/naowalk FILES_MATCHING PATTERN "*.md")
install(PROGRAMS ${naowalk_installed_scripts} DESTINATION ${CMAKE_INSTALL_DATADIR}/naowalk/tools/scripts)
install(EXPORT naowalkTargets NAMESPACE naowalk:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/naowalk)
configure_package_config_file(cmake/naowalkConfig.cmake.in ${PROJECT_BINARY_DIR}/naowalkConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/naowalk)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/naowalkConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/naowalkConfig.cmake ${PROJECT_BINARY_DIR}/naowalkConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/naowalk)

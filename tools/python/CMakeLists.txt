# naowalk's Python module: the C++ environments (naowalk_envs, no Python) and the pybind11
# extension naowalk._core inside the package naowalk (naowalk/*.py). Optional: built when
# pybind11 and numpy are found (Debian pybind11-dev, python3-numpy). The build tree's package
# is build/tools/python/naowalk; cmake --install puts it in NAOWALK_PYTHON_INSTALL_DIR.
add_library(naowalk_envs walk_env.cc vector_env.cc worker_pool.cc)
target_include_directories(naowalk_envs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(naowalk_envs PUBLIC naowalk_loop Threads::Threads PRIVATE naowalk_warnings)
naowalk_add_test(envs_walk_env_test SOURCES walk_env_test.cc LIBS naowalk_envs)

# Debian's python (a pyenv python3 on PATH may lack numpy).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for the naowalk module and its tests")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
set(_numpy_found FALSE)
if(Python3_FOUND)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy" RESULT_VARIABLE _numpy_rc OUTPUT_QUIET ERROR_QUIET)
  if(_numpy_rc EQUAL 0)
    set(_numpy_found TRUE)
  endif()
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND OR NOT _numpy_found)
  message(STATUS "naowalk Python module: skipped (needs python3 with numpy, pybind11-dev: tools/scripts/install_deps.sh)")
  return()
endif()
message(STATUS "naowalk Python module: ${Python3_EXECUTABLE} ${Python3_VERSION}, pybind11 ${pybind11_VERSION}")

set(NAOWALK_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the naowalk package, relative to the prefix (Debian's python3 looks in /usr/local/lib/python3.X/dist-packages)")
set(_package_dir ${CMAKE_CURRENT_BINARY_DIR}/naowalk)

pybind11_add_module(naowalk_python MODULE module.cc)
set_target_properties(naowalk_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${_package_dir})
target_link_libraries(naowalk_python PRIVATE naowalk_envs naowalk_agent naowalk_warnings)
target_compile_definitions(naowalk_python PRIVATE NAOWALK_VERSION="${PROJECT_VERSION}")
# pybind11 links with -flto; =auto runs its LTRANS jobs in parallel (plain -flto warns "using
# serial compilation").
target_link_options(naowalk_python PRIVATE -flto=auto)
if(TARGET naowalk_render)
  target_link_libraries(naowalk_python PRIVATE naowalk_render)
  target_compile_definitions(naowalk_python PRIVATE NAOWALK_HAVE_RENDER)
endif()

# The package's Python files, copied beside _core on every build.
file(GLOB _package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/naowalk/*.py)
set(_package_outputs "")
foreach(source ${_package_sources})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${_package_dir}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${source} ${_package_dir}/${name}
                     DEPENDS ${source} COMMENT "naowalk package: ${name}")
  list(APPEND _package_outputs ${_package_dir}/${name})
endforeach()
add_custom_target(naowalk_python_package ALL DEPENDS ${_package_outputs})
add_dependencies(naowalk_python naowalk_python_package)

# The package, only once its module is built: after building the CLI alone (tools/scripts/build.sh
# --demo), cmake --install installs what was built and no half package or empty folder.
string(JOIN "\" \"" _package_files ${_package_sources})
install(CODE "
  if(EXISTS \"$<TARGET_FILE:naowalk_python>\")
    file(INSTALL DESTINATION \"\${CMAKE_INSTALL_PREFIX}/${NAOWALK_PYTHON_INSTALL_DIR}/naowalk\" TYPE MODULE
         FILES \"$<TARGET_FILE:naowalk_python>\")
    file(INSTALL DESTINATION \"\${CMAKE_INSTALL_PREFIX}/${NAOWALK_PYTHON_INSTALL_DIR}/naowalk\" TYPE FILE
         FILES \"${_package_files}\")
  else()
    message(STATUS \"naowalk Python module: not built, not installed (tools/scripts/build.sh builds it)\")
  endif()")

set(NAOWALK_PYTHON_BUILD_DIR ${CMAKE_CURRENT_BINARY_DIR})
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/python ${PROJECT_BINARY_DIR}/tests/python)

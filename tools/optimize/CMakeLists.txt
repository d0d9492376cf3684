# naowalk_optimize: GA / CMA-ES batch optimiser. Knows nothing of walk/ or sim/: the fitness
# is a callback. Threads always; MPI only with NAOWALK_WITH_MPI.

add_library(naowalk_optimize
  batch_evaluator.cc
  checkpoint.cc
  cma_es_search.cc
  ga_search.cc
  optimizer.cc
  optimizer_config.cc
  rng.cc
  search.cc
)
target_include_directories(naowalk_optimize PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(naowalk_optimize
  PUBLIC Threads::Threads naowalk_common
  PRIVATE naowalk_config Eigen3::Eigen naowalk_warnings)

set(NAOWALK_OPTIMIZE_HAVE_MPI OFF)
set(NAOWALK_OPTIMIZE_HAVE_MPI OFF PARENT_SCOPE)
if(NAOWALK_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(NAOWALK_OPTIMIZE_HAVE_MPI ON)
    target_sources(naowalk_optimize PRIVATE mpi_batch_evaluator.cc)
    target_link_libraries(naowalk_optimize PUBLIC MPI::MPI_CXX)
    target_compile_definitions(naowalk_optimize PUBLIC NAOWALK_HAVE_MPI=1)
    set(NAOWALK_OPTIMIZE_HAVE_MPI ON PARENT_SCOPE)  # naowalkConfig.cmake then finds MPI too
  else()
    message(WARNING "NAOWALK_WITH_MPI is ON but MPI was not found; building without MPI")
  endif()
endif()

if(NAOWALK_BUILD_TESTS)
  # Analytic problem runner for the resume (SIGKILL) and MPI tests.
  add_executable(optimize_test_driver optimize_test_driver.cc)
  target_link_libraries(optimize_test_driver PRIVATE naowalk_optimize naowalk_warnings)

  naowalk_add_test(optimize_config_test SOURCES optimizer_config_test.cc LIBS naowalk_optimize)
  naowalk_add_test(optimize_evaluator_test SOURCES batch_evaluator_test.cc LIBS naowalk_optimize)
  naowalk_add_test(optimize_optimizer_test SOURCES optimizer_test.cc LIBS naowalk_optimize)
  naowalk_add_test(optimize_resume_test SOURCES resume_test.cc LIBS naowalk_optimize)
  target_compile_definitions(optimize_resume_test PRIVATE
    OPTIMIZE_TEST_DRIVER="$<TARGET_FILE:optimize_test_driver>")
  add_dependencies(optimize_resume_test optimize_test_driver)

  if(NAOWALK_OPTIMIZE_HAVE_MPI)
    add_test(NAME optimize_mpi_matches_threads
      COMMAND ${CMAKE_COMMAND}
        -DDRIVER=$<TARGET_FILE:optimize_test_driver>
        -DMPIEXEC=${MPIEXEC_EXECUTABLE}
        -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/mpi_test
        -P ${CMAKE_CURRENT_SOURCE_DIR}/mpi_compare_test.cmake)
    set_tests_properties(optimize_mpi_matches_threads PROPERTIES TIMEOUT 300)
    # The same for the whole CLI on the simulated Nao: mpirun -np 2 and 3 against 2 threads.
    if(TARGET naowalk)
      add_test(NAME naowalk_optimize_cli_mpi_test
        COMMAND ${CMAKE_COMMAND} -E env MPIEXEC=${MPIEXEC_EXECUTABLE}
          /bin/bash ${PROJECT_SOURCE_DIR}/tools/scripts/optimize_cli_test.sh $<TARGET_FILE:naowalk>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_test_mpi mpi)
      set_tests_properties(naowalk_optimize_cli_mpi_test PROPERTIES TIMEOUT 600)
    endif()
  endif()
endif()

# naowalk_walk_tuning: the walk-tuning problem (genome -> walk parameters, the invalid-set
# penalty, the evaluator factory) that joins the optimiser to the closed loop. A target of its
# own, so naowalk_optimize stays free of walk/ and sim/.
add_library(naowalk_walk_tuning walk_tuning.cc walk_tune.cc)
target_link_libraries(naowalk_walk_tuning
  PUBLIC naowalk_optimize naowalk_loop
  PRIVATE naowalk_common naowalk_warnings)
naowalk_add_test(optimize_walk_tuning_test SOURCES walk_tuning_test.cc LIBS naowalk_walk_tuning)

if(NAOWALK_BUILD_BENCHMARKS)
  add_executable(optimize_benchmark optimize_benchmark.cc)
  target_link_libraries(optimize_benchmark PRIVATE naowalk_optimize benchmark::benchmark naowalk_warnings)
endif()

# naowalk tune end to end with a 60-walk run: outputs, thread independence, resume, errors; with
# MPI also mpirun -np 2 and 3 against the threads. Here, where MPI is known.
if(NAOWALK_BUILD_TESTS AND TARGET naowalk)
  set(_tune_mpiexec "")
  if(NAOWALK_OPTIMIZE_HAVE_MPI AND MPIEXEC_EXECUTABLE)
    set(_tune_mpiexec ${MPIEXEC_EXECUTABLE})
  endif()
  add_test(NAME naowalk_tune_cli_test
    COMMAND ${CMAKE_COMMAND} -E env MPIEXEC=${_tune_mpiexec} REPLAY_SERVER=$<TARGET_FILE:agent_replay_server>
      /bin/bash ${PROJECT_SOURCE_DIR}/tools/scripts/tune_cli_test.sh $<TARGET_FILE:naowalk>
      ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_test_tune)
  set_tests_properties(naowalk_tune_cli_test PROPERTIES TIMEOUT 300)
endif()

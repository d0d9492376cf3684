# Runs optimize_test_driver on threads and under mpirun -np 2 and requires byte-identical
# history.csv. Invoked by CTest with -DDRIVER=... -DMPIEXEC=... -DWORK_DIR=...
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
foreach(algorithm ga cma_es)
  execute_process(COMMAND ${DRIVER} ${WORK_DIR}/threads_${algorithm} --threads 2 --generations 8
      --algorithm ${algorithm}
    RESULT_VARIABLE rc_threads)
  if(NOT rc_threads EQUAL 0)
    message(FATAL_ERROR "threaded driver failed: ${rc_threads}")
  endif()
  execute_process(COMMAND ${MPIEXEC} --oversubscribe --allow-run-as-root -np 2
      ${DRIVER} ${WORK_DIR}/mpi_${algorithm} --threads 1 --generations 8 --algorithm ${algorithm} --mpi
    RESULT_VARIABLE rc_mpi ERROR_VARIABLE mpi_err)
  if(NOT rc_mpi EQUAL 0 OR NOT mpi_err MATCHES "MPI with 2 ranks")
    message(FATAL_ERROR "mpirun driver failed (${rc_mpi}): ${mpi_err}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files
      ${WORK_DIR}/threads_${algorithm}/history.csv ${WORK_DIR}/mpi_${algorithm}/history.csv
    RESULT_VARIABLE rc_cmp)
  if(NOT rc_cmp EQUAL 0)
    message(FATAL_ERROR "${algorithm}: MPI history.csv differs from the threaded one")
  endif()
  message(STATUS "${algorithm}: MPI (2 ranks) and threaded history.csv are identical")
endforeach()

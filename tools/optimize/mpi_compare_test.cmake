# Runs optimize_test_driver on threads and under mpirun -np 2 and requires byte-identical
# history.csv. Invoked by CTest with -DDRIVER=... -DMPIEXEC=... -DWORK_DIR=...
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
execute_process(COMMAND ${DRIVER} ${WORK_DIR}/threads --threads 2 --generations 8
  RESULT_VARIABLE rc_threads)
if(NOT rc_threads EQUAL 0)
  message(FATAL_ERROR "threaded driver failed: ${rc_threads}")
endif()
execute_process(COMMAND ${MPIEXEC} --oversubscribe --allow-run-as-root -np 2
    ${DRIVER} ${WORK_DIR}/mpi --threads 1 --generations 8 --mpi
  RESULT_VARIABLE rc_mpi)
if(NOT rc_mpi EQUAL 0)
  message(FATAL_ERROR "mpirun driver failed: ${rc_mpi}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files
    ${WORK_DIR}/threads/history.csv ${WORK_DIR}/mpi/history.csv
  RESULT_VARIABLE rc_cmp)
if(NOT rc_cmp EQUAL 0)
  message(FATAL_ERROR "MPI history.csv differs from the threaded one")
endif()
message(STATUS "MPI and threaded history.csv are identical")

# onion sweep (label `sweep`): the same grid one run at a time, three at a time, and killed
# and resumed gives the same results.csv and bit-identical runs (jobs_and_resume); --plan's
# tasks.txt and Slurm job array run outside the sweep, then collected, bit-identical to a
# local sweep (plan); mpirun -n 3 onion sweep --mpi, and resumed, bit-identical to a local
# sweep (mpi; skipped, exit 77, when the build found no MPI).
if(ONION_PYTHON)
  foreach(test IN ITEMS jobs_and_resume:sweep_test plan:plan_test)
    string(REPLACE ":" ";" parts ${test})
    list(GET parts 0 name)
    list(GET parts 1 script)
    add_test(NAME sweep.${name}
             COMMAND ${ONION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${script}.py --onion $<TARGET_FILE:onion>
                     --out ${CMAKE_CURRENT_BINARY_DIR}/${name})
    set_tests_properties(sweep.${name} PROPERTIES LABELS sweep)
  endforeach()
  if(MPI_C_FOUND)
    set(_onion_mpiexec ${MPIEXEC_EXECUTABLE})
  else()
    set(_onion_mpiexec "")
  endif()
  add_test(NAME sweep.mpi
           COMMAND ${ONION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.py --onion $<TARGET_FILE:onion>
                   --out ${CMAKE_CURRENT_BINARY_DIR}/mpi --mpiexec "${_onion_mpiexec}")
  set_tests_properties(sweep.mpi PROPERTIES LABELS sweep SKIP_RETURN_CODE 77 TIMEOUT 300)
  if(ONION_SANITIZE MATCHES "address")
    # Open MPI's own leaks at exit (openmpi.supp says which) are not onion's; onion's are still
    # reported, with an exit code (23) that is none of those the test expects (0, 1, 2).
    set_tests_properties(sweep.mpi PROPERTIES ENVIRONMENT
      "ASAN_OPTIONS=fast_unwind_on_malloc=0:exitcode=23;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/openmpi.supp:print_suppressions=0")
  endif()
endif()

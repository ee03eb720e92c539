# onion sweep (label `sweep`): the same grid one run at a time, three at a time, and killed
# and resumed gives the same results.csv and bit-identical runs (jobs_and_resume); --plan's
# tasks.txt and Slurm job array run outside the sweep, then collected, bit-identical to a
# local sweep (plan).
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
endif()

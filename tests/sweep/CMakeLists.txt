# onion sweep: the same grid one run at a time, three at a time, and killed and resumed gives
# the same results.csv and bit-identical runs. Label `sweep`.
if(ONION_PYTHON)
  add_test(NAME sweep.jobs_and_resume
           COMMAND ${ONION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.py --onion $<TARGET_FILE:onion>
                   --out ${CMAKE_CURRENT_BINARY_DIR}/jobs_and_resume)
  set_tests_properties(sweep.jobs_and_resume PROPERTIES LABELS sweep)
endif()
# onion sweep --plan: tasks.txt and a Slurm job array run outside the sweep, then collected,
# bit-identical to a local sweep.
if(ONION_PYTHON)
  add_test(NAME sweep.plan
           COMMAND ${ONION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plan_test.py --onion $<TARGET_FILE:onion>
                   --out ${CMAKE_CURRENT_BINARY_DIR}/plan)
  set_tests_properties(sweep.plan PROPERTIES LABELS sweep)
endif()

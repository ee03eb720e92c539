# A run killed at random moments (mostly mid-write) leaves a readable run.h5.
if(ONION_PYTHON)
  add_test(NAME survival.kill_mid_write
           COMMAND ${ONION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/kill_test.py --onion $<TARGET_FILE:onion>
                   --out ${CMAKE_CURRENT_BINARY_DIR}/kills --kills 10)
  set_tests_properties(survival.kill_mid_write PROPERTIES LABELS survival)
endif()
# A run killed at random moments and restarted from its checkpoints ends bit-identical to an
# uninterrupted one (gas-only and mixed runs).
if(ONION_PYTHON)
  add_test(NAME survival.kill_and_restart
           COMMAND ${ONION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/restart_test.py --onion $<TARGET_FILE:onion>
                   --out ${CMAKE_CURRENT_BINARY_DIR}/restarts)
  set_tests_properties(survival.kill_and_restart PROPERTIES LABELS survival)
endif()
# A deliberately broken run fails cleanly: message, last snapshot, exit code, summary.
if(ONION_PYTHON)
  add_test(NAME survival.invariant_crossing
           COMMAND ${ONION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/invariants_test.py --onion $<TARGET_FILE:onion>
                   --out ${CMAKE_CURRENT_BINARY_DIR}/invariants)
  set_tests_properties(survival.invariant_crossing PROPERTIES LABELS survival)
endif()

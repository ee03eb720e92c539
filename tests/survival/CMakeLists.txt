# A run killed at random moments (mostly mid-write) leaves a readable run.h5.
if(ONION_PYTHON)
  add_test(NAME survival.kill_mid_write
           COMMAND ${ONION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/kill_test.py --onion $<TARGET_FILE:onion>
                   --out ${CMAKE_CURRENT_BINARY_DIR}/kills --kills 10)
  set_tests_properties(survival.kill_mid_write PROPERTIES LABELS survival)
endif()

# The same input, run twice, must give bit-identical outputs (design: reproducible runs).
if(ONION_PYTHON)
  add_test(NAME determinism.polytrope
           COMMAND ${ONION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check.py --onion $<TARGET_FILE:onion>
                   --input ${PROJECT_SOURCE_DIR}/examples/polytrope.toml
                   --out ${CMAKE_CURRENT_BINARY_DIR}/polytrope --set run.t_end=5
                   --set polytrope.amplitude=0.15 --set polytrope.mode=2)
  set_tests_properties(determinism.polytrope PROPERTIES LABELS determinism)
endif()

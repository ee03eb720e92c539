# The same input, run twice, must give bit-identical outputs (design: reproducible runs).
if(ONION_PYTHON)
  add_test(NAME determinism.polytrope
           COMMAND ${ONION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check.py --onion $<TARGET_FILE:onion>
                   --input ${PROJECT_SOURCE_DIR}/examples/polytrope.toml
                   --out ${CMAKE_CURRENT_BINARY_DIR}/polytrope --set run.t_end=5
                   --set polytrope.amplitude=0.15 --set polytrope.mode=2)
  set_tests_properties(determinism.polytrope PROPERTIES LABELS determinism)
  # The compatible update with dark shells: the predictor's merge and both dark half drifts.
  add_test(NAME determinism.mixed_compatible
           COMMAND ${ONION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check.py --onion $<TARGET_FILE:onion>
                   --input ${PROJECT_SOURCE_DIR}/tests/regression/mixed_tophat.toml
                   --out ${CMAKE_CURRENT_BINARY_DIR}/mixed_compatible
                   --set scheme.energy_update=compatible)
  set_tests_properties(determinism.mixed_compatible PROPERTIES LABELS determinism)
  # Block timesteps with dark shells: the order of shells and its cascades.
  add_test(NAME determinism.mixed_block
           COMMAND ${ONION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check.py --onion $<TARGET_FILE:onion>
                   --input ${PROJECT_SOURCE_DIR}/tests/regression/mixed_tophat.toml
                   --out ${CMAKE_CURRENT_BINARY_DIR}/mixed_block
                   --set scheme.energy_update=compatible --set scheme.timesteps=block)
  set_tests_properties(determinism.mixed_block PROPERTIES LABELS determinism)
endif()

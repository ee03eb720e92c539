# Regression tests: each <case>.toml here is one small run (under a second) whose key outputs
# check.py compares with references.json; test regression.<case>, label `regression`. Outputs
# stay in build/<preset>/tests/regression/<case>/. Regenerate the references (and say why in
# the commit message) with
#   python3 tests/regression/check.py --onion build/default/onion --update
if(NOT ONION_PYTHON)
  message(STATUS "onion: regression tests skipped (no python3 with numpy, scipy, matplotlib, h5py)")
  return()
endif()

file(GLOB ONION_REGRESSION_CASES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.toml)
foreach(toml IN LISTS ONION_REGRESSION_CASES)
  get_filename_component(name ${toml} NAME_WE)
  add_test(NAME regression.${name}
           COMMAND ${ONION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check.py
                   --onion $<TARGET_FILE:onion> --case ${name}
                   --work-dir ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(regression.${name} PROPERTIES LABELS regression TIMEOUT 90)
endforeach()

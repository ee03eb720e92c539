# python.package: the Python package (python/onion) and the tutorial notebook
# (examples/tutorial.ipynb) by pytest, on runs of this build's onion,
# imported from the build tree (PROJECT_BINARY_DIR/python). Figures of its plotting helpers go
# to figures/ here.
if(NOT ONION_PYTHON)
  return()
endif()
execute_process(COMMAND ${ONION_PYTHON} -c "import pytest, unyt, astropy, pandas"
                RESULT_VARIABLE _onion_python_package_deps OUTPUT_QUIET ERROR_QUIET)
if(NOT _onion_python_package_deps EQUAL 0)
  message(WARNING "onion: ${ONION_PYTHON} lacks pytest, unyt, astropy or pandas "
                  "(tools/install-deps installs them); python.package is not registered")
  return()
endif()
add_test(NAME python.package
         COMMAND ${ONION_PYTHON} -m pytest -q -p no:cacheprovider
                 --basetemp=${CMAKE_CURRENT_BINARY_DIR}/work ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python.package PROPERTIES LABELS python TIMEOUT 600
  ENVIRONMENT "ONION=$<TARGET_FILE:onion>;PYTHONPATH=${PROJECT_BINARY_DIR}/python;ONION_FIGURES=${CMAKE_CURRENT_BINARY_DIR}/figures")

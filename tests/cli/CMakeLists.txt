# The command line's own options (not input keys): bad values refused with one line, exit 2.
if(NOT ONION_PYTHON)
  return()
endif()
add_test(NAME cli.bad_options
         COMMAND ${ONION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bad_options.py --onion $<TARGET_FILE:onion>
                 --out ${CMAKE_CURRENT_BINARY_DIR}/bad_options)
set_tests_properties(cli.bad_options PROPERTIES LABELS cli)
# A run's folder: two runs into one, stop signals, an earlier run's checkpoint (issue 22).
add_test(NAME cli.run_folder
         COMMAND ${ONION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_folder.py --onion $<TARGET_FILE:onion>
                 --out ${CMAKE_CURRENT_BINARY_DIR}/run_folder)
set_tests_properties(cli.run_folder PROPERTIES LABELS cli)
# A run on a full disk (a 300 kB tmpfs, as root; skipped otherwise): one line, exit 1, outputs
# intact, a restart bit-identical once there is space (issue 22).
add_test(NAME cli.full_disk
         COMMAND ${ONION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/full_disk.py --onion $<TARGET_FILE:onion>
                 --out ${CMAKE_CURRENT_BINARY_DIR}/full_disk)
set_tests_properties(cli.full_disk PROPERTIES LABELS cli)
# What a user meets around a run (issue 21): a finished run.h5 read alone, a killed run's
# index failing loudly without its parts, the build and --out recorded, --set before the input
# file, the spacing of cooling-curve's temperatures.
add_test(NAME cli.user_cases
         COMMAND ${ONION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/user_cases.py --onion $<TARGET_FILE:onion>
                 --out ${CMAKE_CURRENT_BINARY_DIR}/user_cases)
set_tests_properties(cli.user_cases PROPERTIES LABELS cli)

# Documentation that must follow the code. Label `docs`.
if(NOT ONION_PYTHON)
  return()
endif()
add_test(NAME docs.key_table
         COMMAND ${ONION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/key_table.py --onion $<TARGET_FILE:onion>
                 --doc ${PROJECT_SOURCE_DIR}/docs/input.md)
set_tests_properties(docs.key_table PROPERTIES LABELS docs)
add_test(NAME docs.code_map
         COMMAND ${ONION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/code_map.py --root ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.code_map PROPERTIES LABELS docs)

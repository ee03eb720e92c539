# One doctest executable per test_*.cpp file, labelled "unit"; regression tests carry their
# own label (see regression/).
file(GLOB ONION_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_library(onion_doctest_main OBJECT doctest_main.cpp)
target_link_libraries(onion_doctest_main PUBLIC doctest::doctest)
foreach(src IN LISTS ONION_UNIT_TESTS)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE onion::core onion_doctest_main onion_warnings
                        doctest::doctest toml11::toml11 hdf5::hdf5)
  target_compile_definitions(${name} PRIVATE ONION_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             ONION_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_test(NAME unit.${name} COMMAND ${name})
  set_tests_properties(unit.${name} PROPERTIES LABELS unit)
endforeach()
add_subdirectory(regression)
add_subdirectory(determinism)
add_subdirectory(survival)
add_subdirectory(sweep)
add_subdirectory(docs)
add_subdirectory(install)
add_subdirectory(cli)
add_subdirectory(python)

# The tree's C++ follows .clang-format (label `format`); clang-format 14 is Debian 12's.
find_program(ONION_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(ONION_CLANG_FORMAT)
  add_test(NAME format.check COMMAND sh ${PROJECT_SOURCE_DIR}/tools/check-format ${ONION_CLANG_FORMAT})
  set_tests_properties(format.check PROPERTIES LABELS format)
else()
  message(STATUS "onion: clang-format not found; the format check is not registered")
endif()

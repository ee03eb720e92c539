cmake_minimum_required(VERSION 3.25)
project(onion VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Spherical collapse of gas and dark matter, shell by shell")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ONION_WERROR "Treat compiler warnings as errors" OFF)
option(ONION_BUILD_TESTS "Build unit, regression and validation tests" ON)
option(ONION_BUILD_BENCH "Build benchmarks" ON)
set(ONION_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. address,undefined")
option(ONION_FUZZ "Build the libFuzzer targets (clang; see fuzz/run.sh)" OFF)
if(ONION_FUZZ)
  # The library is instrumented for coverage and the sanitizers; the targets add libFuzzer.
  set(ONION_SANITIZE "fuzzer-no-link,address,undefined")
endif()

include(GNUInstallDirs)
include(cmake/OnionDependencies.cmake)
include(cmake/OnionWarnings.cmake)

add_subdirectory(src)
add_subdirectory(src/app)
add_subdirectory(python)
include(cmake/OnionInstall.cmake)

if(ONION_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(validation)
endif()
if(ONION_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ONION_FUZZ)
  add_subdirectory(fuzz)
elseif(ONION_BUILD_TESTS)
  # The fuzz test builds its own clang tree under this build and runs each target for 30000
  # inputs (under a minute in all); the build is most of its time (731 s of the 900 it was
  # allowed in a suite run on 2 cores), hence the margin.
  find_program(ONION_CLANGXX clang++-14)
  if(ONION_CLANGXX)
    add_test(NAME fuzz.input_loaders
             COMMAND sh ${PROJECT_SOURCE_DIR}/fuzz/run.sh ${PROJECT_BINARY_DIR}/fuzz-build 30000)
    set_tests_properties(fuzz.input_loaders PROPERTIES LABELS fuzz TIMEOUT 1800)
  else()
    message(STATUS "onion: clang++-14 not found; the fuzz test is not registered")
  endif()
endif()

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

include(cmake/OnionDependencies.cmake)
include(cmake/OnionWarnings.cmake)

add_subdirectory(src)
add_subdirectory(src/app)

if(ONION_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(validation)
endif()
if(ONION_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# Benchmarks measure and print JSON; they do not pass or fail, so none is a CTest test (run
# them by hand from the build directory, e.g. `bench/bench_gas_step`). Build them in Release:
# the figures are only meaningful with the optimisation flags the run used, which each
# benchmark prints beside its figures.
string(TOUPPER "${CMAKE_BUILD_TYPE}" ONION_BENCH_CONFIG)
set(ONION_BENCH_CXX_FLAGS_CONFIG "${CMAKE_CXX_FLAGS_${ONION_BENCH_CONFIG}}")
configure_file(bench_config.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/onion_bench_config.hpp @ONLY)

foreach(name bench_gas_step bench_cooling bench_dark_step bench_output bench_zone_solve)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/include)
  target_link_libraries(${name} PRIVATE onion::core onion_warnings)
endforeach()

# Drives CVODE itself, one internal step at a time, to see where the steps of the stiff solve go.
add_executable(bench_zone_steps bench_zone_steps.cpp)
target_include_directories(bench_zone_steps PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(bench_zone_steps PRIVATE onion::core onion_warnings SUNDIALS::cvode
                                               SUNDIALS::nvecserial)

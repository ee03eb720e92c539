# Benchmarks measure and print JSON; they do not pass or fail, so none is a CTest test (run
# them by hand from the build directory, e.g. `bench/bench_gas_step`). Build them in Release:
# the figures are only meaningful with the optimisation flags the run used, which each
# benchmark prints beside its figures.
string(TOUPPER "${CMAKE_BUILD_TYPE}" ONION_BENCH_CONFIG)
set(ONION_BENCH_CXX_FLAGS_CONFIG "${CMAKE_CXX_FLAGS_${ONION_BENCH_CONFIG}}")
configure_file(bench_config.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/onion_bench_config.hpp @ONLY)

add_executable(bench_gas_step bench_gas_step.cpp)
target_include_directories(bench_gas_step PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(bench_gas_step PRIVATE onion::core onion_warnings)

add_executable(bench_cooling bench_cooling.cpp)
target_include_directories(bench_cooling PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(bench_cooling PRIVATE onion::core onion_warnings)

add_executable(bench_dark_step bench_dark_step.cpp)
target_include_directories(bench_dark_step PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(bench_dark_step PRIVATE onion::core onion_warnings)

add_executable(bench_output bench_output.cpp)
target_include_directories(bench_output PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(bench_output PRIVATE onion::core onion_warnings)

add_executable(bench_zone_solve bench_zone_solve.cpp)
target_include_directories(bench_zone_solve PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(bench_zone_solve PRIVATE onion::core onion_warnings)

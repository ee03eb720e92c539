# A project that uses an installed onion as a downstream code would: find_package, link
# onion::core, include the public headers. tests/install/run.cmake configures, builds and runs it
# against a scratch install (CMAKE_PREFIX_PATH).
cmake_minimum_required(VERSION 3.25)
project(onion_consumer LANGUAGES CXX)

find_package(onion 0.1 CONFIG REQUIRED)
message(STATUS "onion_consumer: onion ${onion_VERSION} from ${onion_DIR}")

add_executable(onion_consumer main.cpp)
# No CMAKE_CXX_STANDARD here: onion::core brings C++20, the sanitizer flags of an instrumented
# build, the include directory and every library of the static onion_core's link line.
target_link_libraries(onion_consumer PRIVATE onion::core)
target_compile_options(onion_consumer PRIVATE -Wall -Wextra -Werror)

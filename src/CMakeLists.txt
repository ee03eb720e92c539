# The core library: everything but the command-line front end.
file(GLOB_RECURSE ONION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER ONION_SOURCES EXCLUDE REGEX "/src/app/")

add_library(onion_core ${ONION_SOURCES})
add_library(onion::core ALIAS onion_core)
target_include_directories(onion_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_definitions(onion_core PUBLIC ONION_VERSION="${PROJECT_VERSION}")
target_link_libraries(onion_core
  PUBLIC fmt::fmt Eigen3::Eigen nlohmann_json::nlohmann_json onion_sanitizers
  PRIVATE onion_warnings toml11::toml11 hdf5::hdf5
          SUNDIALS::arkode SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixsparse
          SUNDIALS::sunlinsolklu onion_klu)

# The batch lookups of the cooling table with a UV background vectorise only where gcc may
# compute both sides of a select (a clamp, the edge cases of the stencil) and keep one, which
# -ftrapping-math (its default: floating-point exceptions as observable behaviour) forbids.
# Nothing in onion reads the exception flags or traps on them; rounding is unchanged.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(cooling/cooling_table.cpp PROPERTIES COMPILE_OPTIONS
                              -fno-trapping-math)
endif()

# The core library: everything but the command-line front end.
file(GLOB_RECURSE ONION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER ONION_SOURCES EXCLUDE REGEX "/src/app/")
# onion sweep --mpi is the command-line program's (src/app): the library does not need MPI.
list(FILTER ONION_SOURCES EXCLUDE REGEX "/src/sweep/mpi_sweep.cpp$")

add_library(onion_core ${ONION_SOURCES})
add_library(onion::core ALIAS onion_core)
# Installed and exported as onion::core (cmake/OnionInstall.cmake).
set_target_properties(onion_core PROPERTIES EXPORT_NAME core)
target_include_directories(onion_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(onion_core PUBLIC ONION_VERSION="${PROJECT_VERSION}")
# What `onion --version` and every output say about the build (core/build_info.hpp): the git
# commit, found at every build, and the configuration, fixed at configure time.
set(ONION_GIT_COMMIT_CPP ${CMAKE_CURRENT_BINARY_DIR}/git_commit.cpp)
add_custom_target(onion_git_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${ONION_GIT_COMMIT_CPP}
          -P ${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${ONION_GIT_COMMIT_CPP} VERBATIM)
target_sources(onion_core PRIVATE ${ONION_GIT_COMMIT_CPP})
add_dependencies(onion_core onion_git_commit)
if(ONION_SANITIZE)
  set(_onion_sanitizers "${ONION_SANITIZE}")
else()
  set(_onion_sanitizers "none")
endif()
set_source_files_properties(core/build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "ONION_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";ONION_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\";ONION_SANITIZERS=\"${_onion_sanitizers}\"")
# The public headers are C++20 (std::span and the like): a consumer compiles them as such.
target_compile_features(onion_core PUBLIC cxx_std_20)
# onion_core is static, so its private dependencies are link-only parts of its exported
# interface (onionConfig.cmake finds them again); the warning flags are for this build alone.
target_link_libraries(onion_core
  PUBLIC fmt::fmt Eigen3::Eigen nlohmann_json::nlohmann_json onion_sanitizers
  PRIVATE $<BUILD_INTERFACE:onion_warnings> toml11::toml11 hdf5::hdf5 ZLIB::ZLIB
          SUNDIALS::arkode SUNDIALS::cvode SUNDIALS::nvecserial)

# The batch lookups of the cooling table with a UV background vectorise only where gcc may
# compute both sides of a select (a clamp, the edge cases of the stencil) and keep one, which
# -ftrapping-math (its default: floating-point exceptions as observable behaviour) forbids.
# Nothing in onion reads the exception flags or traps on them; rounding is unchanged.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(cooling/cooling_table.cpp PROPERTIES COMPILE_OPTIONS
                              -fno-trapping-math)
endif()

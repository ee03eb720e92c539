# Install and export rules: `cmake --install <build> --prefix P` puts
#   P/bin/onion                               the command-line front end
#   P/lib/libonion_core.a                     the core library
#   P/include/onion/...                       the public headers
#   P/lib/cmake/onion/onionConfig.cmake       the CMake package: find_package(onion CONFIG)
#                    onionConfigVersion.cmake   gives the imported target onion::core
#                    onionTargets[-<config>].cmake
# (lib is CMAKE_INSTALL_LIBDIR from GNUInstallDirs: lib/<multiarch> when the prefix is /usr.)
# tests/install/ installs the build into a scratch prefix and builds a consumer against it.
include(CMakePackageConfigHelpers)

set(ONION_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/onion
    CACHE STRING "Where to install onion's CMake package, relative to the prefix")
mark_as_advanced(ONION_INSTALL_CMAKEDIR)

# onion_sanitizers is part of onion::core's public interface: a consumer of an instrumented
# onion_core (ONION_SANITIZE) must compile and link with the same -fsanitize flags.
set_target_properties(onion_sanitizers PROPERTIES EXPORT_NAME sanitizers)

install(TARGETS onion
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT onion_Runtime)
install(TARGETS onion_core onion_sanitizers EXPORT onionTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT onion_Development
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT onion_Runtime
                NAMELINK_COMPONENT onion_Development
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT onion_Runtime
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/onion
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT onion_Development
        FILES_MATCHING PATTERN "*.hpp")
install(EXPORT onionTargets
        FILE onionTargets.cmake
        NAMESPACE onion::
        DESTINATION ${ONION_INSTALL_CMAKEDIR} COMPONENT onion_Development)

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/onionConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/cmake/onionConfig.cmake
                              INSTALL_DESTINATION ${ONION_INSTALL_CMAKEDIR})
# 0.x: a minor version may break the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/onionConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/onionConfig.cmake
              ${PROJECT_BINARY_DIR}/cmake/onionConfigVersion.cmake
        DESTINATION ${ONION_INSTALL_CMAKEDIR} COMPONENT onion_Development)

# install.find_package (label `install`): `cmake --install` of this build into a scratch prefix
# under it, then a consumer project (consumer/) configured, built and run against that prefix
# with find_package(onion CONFIG REQUIRED). See run.cmake. Under ONION_SANITIZE the consumer
# is instrumented too: onion::core carries the -fsanitize flags (onion::sanitizers).
get_property(_onion_multi_config GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
if(_onion_multi_config)
  set(_onion_build_type $<CONFIG>)
else()
  set(_onion_build_type "${CMAKE_BUILD_TYPE}")
endif()
add_test(NAME install.find_package
         COMMAND ${CMAKE_COMMAND}
                 -DONION_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DONION_BINARY_DIR=${PROJECT_BINARY_DIR}
                 -DONION_VERSION=${PROJECT_VERSION}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
                 -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DBUILD_TYPE=${_onion_build_type}
                 -DBINDIR=${CMAKE_INSTALL_BINDIR}
                 -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
                 -DINCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR}
                 -DCMAKEDIR=${ONION_INSTALL_CMAKEDIR}
                 -DPYTHON=${ONION_PYTHON}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run.cmake)
set_tests_properties(install.find_package PROPERTIES LABELS install TIMEOUT 300)

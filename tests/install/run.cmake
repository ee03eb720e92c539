# install.find_package: installs the onion build tree into a scratch prefix, checks what landed
# there, then configures, builds and runs tests/install/consumer/ against it with
# find_package(onion CONFIG REQUIRED).
#
#   cmake -DONION_SOURCE_DIR=<src> -DONION_BINARY_DIR=<build> -DONION_VERSION=<x.y.z>
#         -DWORK_DIR=<scratch> -DCONSUMER_SOURCE_DIR=<tests/install/consumer> -DGENERATOR=<gen>
#         [-DMAKE_PROGRAM=<ninja>] -DCXX_COMPILER=<c++> [-DBUILD_TYPE=<type>]
#         -DBINDIR=<bin> -DLIBDIR=<lib> -DINCLUDEDIR=<include> -DCMAKEDIR=<lib/cmake/onion>
#         -P run.cmake
foreach(var ONION_SOURCE_DIR ONION_BINARY_DIR ONION_VERSION WORK_DIR CONSUMER_SOURCE_DIR
            GENERATOR CXX_COMPILER BINDIR LIBDIR INCLUDEDIR CMAKEDIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "install test: ${var} not set")
  endif()
endforeach()

set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/consumer-build)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install test: ${what} failed (${rc}):\n${ARGN}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

# 1. Install.
run("cmake --install" ${CMAKE_COMMAND} --install ${ONION_BINARY_DIR} --prefix ${prefix})
foreach(file ${BINDIR}/onion
             ${LIBDIR}/libonion_core.a
             ${INCLUDEDIR}/onion/core/units.hpp
             ${INCLUDEDIR}/onion/energy/parcel.hpp
             ${CMAKEDIR}/onionConfig.cmake
             ${CMAKEDIR}/onionConfigVersion.cmake
             ${CMAKEDIR}/onionTargets.cmake
             lib/python3/dist-packages/onion/__init__.py
             lib/python3/dist-packages/onion/run.py)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "install test: ${prefix}/${file} was not installed")
  endif()
endforeach()
# The package must not point back into the source or build tree.
file(GLOB targets_files ${prefix}/${CMAKEDIR}/onionTargets*.cmake)
foreach(file IN LISTS targets_files)
  file(READ ${file} text)
  foreach(tree ${ONION_SOURCE_DIR} ${ONION_BINARY_DIR})
    get_filename_component(tree ${tree} REALPATH)
    string(FIND "${text}" "${tree}/" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "install test: ${file} refers to ${tree}")
    endif()
  endforeach()
endforeach()
# The Python package imports from there (where the interpreter has its dependencies).
if(PYTHON)
  run("import of the installed Python package" ${CMAKE_COMMAND} -E env
      PYTHONPATH=${prefix}/lib/python3/dist-packages ${PYTHON} -c "print(__import__('onion').__file__)")
  get_filename_component(real_prefix ${prefix} REALPATH)
  if(NOT run_output MATCHES "^${real_prefix}/lib/python3/dist-packages/onion/__init__.py")
    message(FATAL_ERROR "install test: import onion found '${run_output}'")
  endif()
endif()
run("installed onion --version" ${prefix}/${BINDIR}/onion --version)
if(NOT run_output MATCHES "onion ${ONION_VERSION}")
  message(FATAL_ERROR "install test: installed onion --version printed '${run_output}'")
endif()

# 2. Configure and build the consumer against the prefix only (no package registry).
set(configure_args -S ${CONSUMER_SOURCE_DIR} -B ${consumer_build} -G ${GENERATOR}
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
if(MAKE_PROGRAM)
  list(APPEND configure_args -DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM})
endif()
if(BUILD_TYPE)
  list(APPEND configure_args -DCMAKE_BUILD_TYPE=${BUILD_TYPE})
endif()
run("consumer configure" ${CMAKE_COMMAND} ${configure_args})
string(REGEX MATCH "onion_consumer: onion [^\n]*" found "${run_output}")
message(STATUS "${found}")
if(NOT found MATCHES "onion ${ONION_VERSION} from ${prefix}/${CMAKEDIR}$")
  message(FATAL_ERROR "install test: the consumer did not find onion in ${prefix}:\n${run_output}")
endif()
set(build_args --build ${consumer_build})
if(BUILD_TYPE)
  list(APPEND build_args --config ${BUILD_TYPE})
endif()
run("consumer build" ${CMAKE_COMMAND} ${build_args})

# 3. Run it.
set(exe ${consumer_build}/onion_consumer)
if(BUILD_TYPE AND NOT EXISTS ${exe} AND EXISTS ${consumer_build}/${BUILD_TYPE}/onion_consumer)
  set(exe ${consumer_build}/${BUILD_TYPE}/onion_consumer)  # multi-config generators
endif()
run("consumer run" ${exe})
message(STATUS "consumer output:\n${run_output}")
if(NOT run_output MATCHES "onion_consumer: ok")
  message(FATAL_ERROR "install test: the consumer did not print 'onion_consumer: ok'")
endif()

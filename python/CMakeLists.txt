# The Python package onion (python/onion): copied into the build tree, so that
# PYTHONPATH=<build>/python imports it, and installed by `cmake --install` where Debian's
# python3 looks for packages under the prefix (P/lib/python3/dist-packages/onion; /usr/local
# is on its path).
set(ONION_PYTHON_INSTALL_DIR lib/python3/dist-packages
    CACHE STRING "Where to install the Python package, relative to the prefix")
mark_as_advanced(ONION_PYTHON_INSTALL_DIR)
file(GLOB ONION_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/onion/*.py)
foreach(file IN LISTS ONION_PYTHON_FILES)
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${PROJECT_BINARY_DIR}/python/onion/${name} COPYONLY)
endforeach()
install(FILES ${ONION_PYTHON_FILES} DESTINATION ${ONION_PYTHON_INSTALL_DIR}/onion
        COMPONENT onion_Runtime)

# The extension module onion._onion (bindings.cpp), in the package's folder of the build tree
# and installed beside it; not in instrumented builds (python3 would need the sanitizers'
# runtime preloaded). It links the static onion_core, which is then compiled position-
# independent, with -fno-semantic-interposition so that its calls are optimised as they are
# without (inlining across the library's own global functions).
option(ONION_PYTHON_MODULE "Build the Python extension module onion._onion" ON)
if(NOT ONION_PYTHON_MODULE OR ONION_SANITIZE OR NOT ONION_PYTHON)
  return()
endif()
set(Python3_EXECUTABLE ${ONION_PYTHON})
find_package(Python3 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(WARNING "onion: no pybind11 or Python headers (Debian pybind11-dev, python3-dev); "
                  "the Python package is built without onion._onion")
  return()
endif()
set_target_properties(onion_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(onion_core PRIVATE -fno-semantic-interposition)
pybind11_add_module(onion_python MODULE NO_EXTRAS bindings.cpp)
# Python.h is not written for our warnings.
target_include_directories(onion_python SYSTEM PRIVATE ${Python3_INCLUDE_DIRS})
set_target_properties(onion_python PROPERTIES OUTPUT_NAME _onion
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/onion)
target_link_libraries(onion_python PRIVATE onion::core onion_warnings)
install(TARGETS onion_python LIBRARY DESTINATION ${ONION_PYTHON_INSTALL_DIR}/onion
        COMPONENT onion_Runtime)

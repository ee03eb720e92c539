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

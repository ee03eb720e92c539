# FindKLU: the KLU sparse solver of SuiteSparse, which SUNLinSol_KLU needs (klu.h and libklu).
# SuiteSparse 5 (Debian 12) ships no CMake package, so look for the header and the library.
# Defines KLU_FOUND, KLU_INCLUDE_DIR, KLU_LIBRARY and the imported target KLU::KLU.
# onion's build uses this module, and the installed onion package ships it beside
# onionConfig.cmake so that a consumer finds KLU the same way.
find_path(KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse)
find_library(KLU_LIBRARY klu)
mark_as_advanced(KLU_INCLUDE_DIR KLU_LIBRARY)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(KLU REQUIRED_VARS KLU_LIBRARY KLU_INCLUDE_DIR)

if(KLU_FOUND AND NOT TARGET KLU::KLU)
  add_library(KLU::KLU UNKNOWN IMPORTED)
  set_target_properties(KLU::KLU PROPERTIES
    IMPORTED_LOCATION "${KLU_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${KLU_INCLUDE_DIR}")
endif()

# Every dependency comes from a Debian 12 package through find_package; nothing is downloaded.
# cmake/onionConfig.cmake.in finds those that onion_core links again for a consumer of the
# installed package: keep the versions and components there in step with these.
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS arkode cvode nvecserial)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(toml11 3.7 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(fmt 9 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(ZLIB REQUIRED)
# Optional: without it, onion sweep --mpi says so (exit 2) and its test is skipped.
find_package(MPI COMPONENTS C)
if(MPI_C_FOUND)
  message(STATUS "onion: onion sweep --mpi uses MPI ${MPI_C_VERSION} (${MPIEXEC_EXECUTABLE})")
else()
  message(STATUS "onion: no MPI (Debian: libopenmpi-dev openmpi-bin); onion sweep --mpi is unavailable")
endif()
if(ONION_BUILD_TESTS)
  find_package(doctest 2.4 REQUIRED)
endif()


# The figure scripts need numpy, scipy, matplotlib and h5py. Debian installs them into the
# system interpreter, and an earlier python3 on PATH (pyenv, conda) may lack them, so pick
# the first interpreter that imports all four.
function(onion_find_python out)
  set(candidates /usr/bin/python3)
  find_program(_path_python python3)
  if(_path_python)
    list(APPEND candidates ${_path_python})
  endif()
  foreach(py IN LISTS candidates)
    execute_process(COMMAND ${py} -c "import numpy, scipy, matplotlib, h5py"
                    RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
    if(rc EQUAL 0)
      set(${out} ${py} PARENT_SCOPE)
      return()
    endif()
  endforeach()
  set(${out} "" PARENT_SCOPE)
endfunction()
onion_find_python(ONION_PYTHON)
if(ONION_PYTHON)
  message(STATUS "onion: figure scripts use ${ONION_PYTHON}")
else()
  message(WARNING "onion: no python3 with numpy, scipy, matplotlib and h5py; validations are skipped")
endif()

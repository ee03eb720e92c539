add_executable(onion main.cpp)
target_link_libraries(onion PRIVATE onion::core onion_warnings CLI11::CLI11)
set_target_properties(onion PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# onion sweep --mpi, in the program alone, so that the library and the Python module do not
# depend on MPI. Open MPI's and MPICH's C++ bindings are not used (nor linked).
if(MPI_C_FOUND)
  target_sources(onion PRIVATE ${PROJECT_SOURCE_DIR}/src/sweep/mpi_sweep.cpp)
  target_include_directories(onion PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(onion PRIVATE ONION_MPI=1 OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  target_link_libraries(onion PRIVATE MPI::MPI_C)
else()
  target_compile_definitions(onion PRIVATE ONION_MPI=0)
endif()

add_executable(onion main.cpp)
target_link_libraries(onion PRIVATE onion::core onion_warnings CLI11::CLI11)
set_target_properties(onion PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

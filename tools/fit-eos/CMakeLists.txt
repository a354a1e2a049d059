add_executable(fit-eos main.cpp)
target_link_libraries(fit-eos PRIVATE pack_fits Boost::program_options)
set_target_properties(fit-eos PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

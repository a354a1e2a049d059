add_executable(voro-analyze main.cpp)
target_link_libraries(voro-analyze PRIVATE pack_analysis Boost::program_options CGAL::CGAL)
target_include_directories(voro-analyze PRIVATE ${HDF5_INCLUDE_DIRS})
set_target_properties(voro-analyze PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

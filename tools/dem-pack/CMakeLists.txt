# dem-pack: options -> pack_dem -> report; snapshots through pack_io (H5MD, LAMMPS dump).
add_executable(dem-pack main.cpp)
target_link_libraries(dem-pack PRIVATE pack_dem pack_io Boost::program_options)
set_target_properties(dem-pack PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

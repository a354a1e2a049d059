# pack_dem: the reference adhesive DEM (contact parts, engine, deposition protocol,
# checkpoints, LAMMPS input emitter, equilibrium diagram). Needs pack_core (Eigen) only;
# OpenMP for the threaded pair loop when available (results identical for any count).
add_library(pack_dem STATIC
  contact_model.cpp engine.cpp)
target_link_libraries(pack_dem PUBLIC pack_core)
find_package(OpenMP QUIET)
if(OpenMP_CXX_FOUND)
  target_link_libraries(pack_dem PUBLIC OpenMP::OpenMP_CXX)
endif()

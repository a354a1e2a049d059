# pack_dem: the reference adhesive DEM (contact parts, engine, deposition protocol,
# checkpoints, LAMMPS input emitter, equilibrium diagram). Needs pack_core (Eigen) and
# pack_csv; OpenMP for the threaded pair loop when available (results identical for any
# thread count).
add_library(pack_dem STATIC
  contact_model.cpp engine.cpp config.cpp deposition.cpp lammps_emit.cpp equilibrium.cpp)
target_link_libraries(pack_dem PUBLIC pack_core pack_csv)
find_package(OpenMP QUIET)
if(OpenMP_CXX_FOUND)
  target_link_libraries(pack_dem PUBLIC OpenMP::OpenMP_CXX)
endif()

# pack_dem: the reference adhesive DEM (contact parts, engine, deposition protocol,
# checkpoints, two-body impacts, LAMMPS input emitter, equilibrium diagram). Needs
# pack_core (Eigen), pack_csv and OpenMP (the threaded loops; results are identical for
# any thread count, and the test that says so must not pass on one thread by default).
add_library(pack_dem STATIC
  contact_model.cpp engine.cpp config.cpp deposition.cpp impact.cpp lammps_emit.cpp equilibrium.cpp)
target_link_libraries(pack_dem PUBLIC pack_core pack_csv)
find_package(OpenMP REQUIRED)
target_link_libraries(pack_dem PUBLIC OpenMP::OpenMP_CXX)
# std::sqrt is exact (IEEE 754) either way; without errno it is one instruction instead of
# a test and a branch to libm for negative arguments, which never occur here.
set_source_files_properties(engine.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)

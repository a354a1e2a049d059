# pack_io: LAMMPS dumps, H5MD snapshots, CSV tables. Adds HDF5 and zlib.
# csv.cpp has no HDF5 dependency and lives in pack_csv so fits need not link HDF5.
add_library(pack_csv STATIC csv.cpp)
target_link_libraries(pack_csv PUBLIC pack_core)

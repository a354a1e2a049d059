# Benchmarks: built, not run by ctest (they print tables; tests/bench/README.md has the figures).
add_executable(bench_io bench_io.cpp)
target_link_libraries(bench_io PRIVATE pack_io ZLIB::ZLIB Boost::program_options)
target_compile_definitions(bench_io PRIVATE PACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PACK_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
# Structure benchmark: omega_s exact vs sampled, Z-only vs full.
add_executable(bench_structure bench_structure.cpp)
target_link_libraries(bench_structure PRIVATE pack_freevolume pack_voronoi pack_contacts Boost::program_options)
# Tessellation benchmark: ours vs the voro++ library, time and peak RSS.
# cgal_insert_floor.cpp: CGAL's insertion of the bare points, the floor of any CGAL method.
add_executable(bench_tessellation bench_tessellation.cpp cgal_insert_floor.cpp)
target_link_libraries(bench_tessellation PRIVATE pack_voronoi pack_voropp_reference CGAL::CGAL Boost::program_options)
# Fit benchmark (fits engineer): whole fit set on 1e2..1e4 rows; Ceres vs Eigen LM.
add_executable(bench_fits bench_fits.cpp)
target_link_libraries(bench_fits PRIVATE pack_fits Boost::program_options)
# DEM benchmark (dem engineer): JKR inversion cost, LAMMPS JKR force curve, throughput vs lmp.
add_executable(bench_dem bench_dem.cpp)
target_link_libraries(bench_dem PRIVATE pack_dem pack_analysis pack_io Boost::program_options Threads::Threads)
# dem-pack against LAMMPS on the same emitted scenes (Hertz pass/fail, JKR difference and
# the early-release emulation), phi and Z by the voro-analyze pipeline on both.
add_executable(bench_dem_lammps bench_dem_lammps.cpp)
target_link_libraries(bench_dem_lammps PRIVATE pack_dem pack_analysis Boost::program_options)
# Full-analysis benchmark: voro-analyze --compute all at 1e5..1e7, tiled vs whole box.
add_executable(bench_analysis bench_analysis.cpp)
target_link_libraries(bench_analysis PRIVATE pack_io)
target_include_directories(bench_analysis PRIVATE ${PROJECT_SOURCE_DIR}/tests/voronoi)
target_compile_definitions(bench_analysis PRIVATE PACK_BINARY_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(bench_analysis voro-analyze)

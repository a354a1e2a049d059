# Benchmarks: built, not run by ctest (they print tables; see DOCS-*.md for figures).
add_executable(bench_io bench_io.cpp)
target_link_libraries(bench_io PRIVATE pack_io ZLIB::ZLIB)
# Structure benchmark (structure engineer): omega_s exact vs sampled, Z-only vs full.
add_executable(bench_structure bench_structure.cpp)
target_link_libraries(bench_structure PRIVATE pack_freevolume pack_voronoi pack_contacts)
# Tessellation benchmark (voronoi engineer): ours vs the voro++ library, time and peak RSS.
add_executable(bench_tessellation bench_tessellation.cpp)
target_link_libraries(bench_tessellation PRIVATE pack_voronoi pack_voropp_reference)

# pack_analysis: the voro-analyze pipeline (region, quantities, summaries, outputs).
add_library(pack_analysis STATIC voro_analysis.cpp ../voronoi/cell_statistics.cpp)
target_link_libraries(pack_analysis PUBLIC pack_structure pack_voronoi pack_io pack_csv pack_core)

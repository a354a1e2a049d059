# pack_structure: composes the contact network (pack_contacts) and the free volume
# (pack_freevolume) into per-particle columns, the P_> table and the results rows for
# fit-eos. No CGAL: it works on a Tessellation.
add_library(pack_structure STATIC structure_report.cpp)
target_link_libraries(pack_structure PUBLIC pack_freevolume pack_contacts pack_csv pack_core)
# pack_analysis: the voro-analyze pipeline (region, quantities, summaries, outputs).
add_library(pack_analysis STATIC voro_analysis.cpp height_profile.cpp)
target_link_libraries(pack_analysis PUBLIC pack_structure pack_voronoi pack_io pack_csv pack_core)

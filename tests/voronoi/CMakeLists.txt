# Tessellation tests. voro++ (Debian voro++-dev) is the independent reference.
find_path(VOROPP_INCLUDE_DIR voro++.hh PATH_SUFFIXES voro++ REQUIRED)
find_library(VOROPP_LIBRARY NAMES voro++ REQUIRED)
add_library(pack_voropp_reference STATIC voropp_reference.cpp)
target_include_directories(pack_voropp_reference PRIVATE ${VOROPP_INCLUDE_DIR}
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pack_voropp_reference PUBLIC pack_core ${VOROPP_LIBRARY})

pack_add_test(test_tessellation_lattices SOURCES test_tessellation_lattices.cpp
  LIBS pack_voronoi pack_voropp_reference)

# Free volume: omega_s kernels on hand-built cells; no CGAL needed.
pack_add_test(test_free_volume SOURCES test_free_volume.cpp LIBS pack_freevolume)
pack_add_test(test_tessellation_random SOURCES test_tessellation_random.cpp
  LIBS pack_voronoi pack_voropp_reference)
pack_add_test(test_free_volume_tessellation SOURCES test_free_volume_tessellation.cpp
  LIBS pack_freevolume pack_voronoi)
pack_add_test(test_free_volume_report SOURCES test_free_volume_report.cpp
  LIBS pack_structure pack_voronoi)

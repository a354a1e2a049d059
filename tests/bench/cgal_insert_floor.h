// See cgal_insert_floor.cpp. CGAL stays out of this header.
#pragma once
#include <cstddef>

#include "core/snapshot.h"

namespace pack::bench {
/// Inserts the particles (no images) into CGAL's Regular_triangulation_3; returns the
/// number of finite tetrahedra.
std::size_t cgal_insert_only(const Snapshot& s);
}  // namespace pack::bench

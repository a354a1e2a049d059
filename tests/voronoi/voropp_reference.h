// The voro++ library (0.4.6) as a reference: radical cells in a fully periodic
// orthorhombic box. Only the tests and the benchmark include this (and link voro++).
#pragma once
#include <cmath>
#include <vector>

#include "core/snapshot.h"

namespace pack::voronoi::testutil {

struct VoroppCells {
  std::vector<double> volume;  // 0 where voro++ computed no cell (hidden point)
  std::vector<std::vector<int>> neighbours;
  std::vector<std::vector<double>> face_areas;
  std::vector<char> computed;
};

/// Radical (poly = true) or plain Voronoi cells of a fully periodic snapshot by voro++.
/// want_faces=false computes volumes only (what the benchmark times).
VoroppCells voropp_periodic(const Snapshot& s, bool poly = true, bool want_faces = true);

}  // namespace pack::voronoi::testutil

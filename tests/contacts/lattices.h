// Test fixtures: perfect lattices of spheres of radius 0.5 (nearest neighbours at
// distance d = 1, i.e. in contact), in fully periodic boxes of whole unit cells.
// Shared by tests/contacts and tests/voronoi (free-volume tests).
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "core/snapshot.h"

namespace pack::testing {

enum class Lattice { SC, BCC, FCC, HCP };

inline const char* lattice_name(Lattice l) {
  switch (l) {
    case Lattice::SC: return "SC";
    case Lattice::BCC: return "BCC";
    case Lattice::FCC: return "FCC";
    case Lattice::HCP: return "HCP";
  }
  return "?";
}

/// n x n x n conventional cells; `spacing` scales the lattice (1 = spheres in contact).
inline Snapshot make_lattice(Lattice l, int n, double spacing = 1.0, double radius = 0.5) {
  std::vector<Vec3> basis;  // fractional coordinates in the conventional cell
  Vec3 cell = Vec3::Ones();  // conventional cell edges for nearest-neighbour distance 1
  switch (l) {
    case Lattice::SC:
      cell = Vec3(1, 1, 1);
      basis = {Vec3(0, 0, 0)};
      break;
    case Lattice::BCC: {
      const double a = 2 / std::sqrt(3.0);  // a sqrt(3)/2 = 1
      cell = Vec3(a, a, a);
      basis = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0.5)};
      break;
    }
    case Lattice::FCC: {
      const double a = std::sqrt(2.0);  // a / sqrt(2) = 1
      cell = Vec3(a, a, a);
      basis = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
      break;
    }
    case Lattice::HCP:
      // Orthorhombic cell a x sqrt(3) a x c, c = sqrt(8/3) a, layers A (z=0), B (z=c/2).
      cell = Vec3(1, std::sqrt(3.0), std::sqrt(8.0 / 3.0));
      basis = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0, 1.0 / 3, 0.5), Vec3(0.5, 5.0 / 6, 0.5)};
      break;
  }
  cell *= spacing;
  Snapshot s;
  s.source = std::string(lattice_name(l)) + " lattice";
  for (int a = 0; a < 3; ++a) {
    s.box.lo[a] = 0;
    s.box.hi[a] = n * cell[a];
    s.box.periodic[a] = true;
  }
  std::int64_t id = 1;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (const Vec3& b : basis) {
          s.position.push_back(Vec3((i + b[0]) * cell[0], (j + b[1]) * cell[1], (k + b[2]) * cell[2]));
          s.radius.push_back(radius);
          s.id.push_back(id++);
        }
  s.validate_and_wrap();
  return s;
}

}  // namespace pack::testing

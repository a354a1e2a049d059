// The floor of any CGAL-based power tessellation: inserting the N particles themselves
// (no ghost images, no cell extraction) into a plain Regular_triangulation_3 with the
// same kernel as ours. bench_tessellation prints it beside voro++ so that a speed
// target can be read against what CGAL's insertion alone costs on this machine.
#include "cgal_insert_floor.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>

#include <vector>

namespace pack::bench {

std::size_t cgal_insert_only(const Snapshot& s) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<K::Weighted_point_3> pts;
  pts.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i)
    pts.emplace_back(K::Point_3(s.position[i][0], s.position[i][1], s.position[i][2]),
                     s.radius[i] * s.radius[i]);
  CGAL::Regular_triangulation_3<K> t;
  t.insert(pts.begin(), pts.end());  // spatial sort + insertion, as ours
  return t.number_of_finite_cells();
}

}  // namespace pack::bench

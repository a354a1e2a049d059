// Region statistics of the radical Voronoi cells: packing fraction two ways, mean and
// spread of the cell volume W, mean face count (the voro-analyze summary; src/CONVENTIONS.md "Free volume: omega and omega_s").
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "core/region.h"
#include "core/snapshot.h"
#include "voronoi/tessellation.h"

namespace pack::voronoi {

struct CellStatistics {
  std::size_t n_region = 0;        // particles whose centre is in the region
  std::size_t n_cells = 0;         // of those, cells used in the cell averages (finite volume)
  std::size_t n_empty = 0;         // hidden points in the region (volume 0, kept in averages)
  std::size_t n_clipped = 0;       // clipped at an open wall (kept, flagged, warned)
  std::size_t n_unbounded = 0;     // left unbounded (excluded from averages)
  std::size_t n_centre_outside = 0;
  double region_volume = 0;
  /// phi = sum of particle volumes of the region's particles / region volume.
  double phi_region = 0;
  /// phi = sum V_i / sum W_i over the cells used (= V_g / mean W for equal spheres).
  double phi_cells = 0;
  double mean_volume = 0;   // mean W (length^3)
  double std_volume = 0;    // standard deviation of W (sample, n-1)
  double mean_faces = 0;    // mean number of faces of the cells used
  /// omega = (W_mean - V_g)/V_g = 1/phi_cells - 1 (src/CONVENTIONS.md; for polydisperse packings
  /// per-particle volumes are used: omega = sum W / sum V - 1).
  double omega = 0;
  std::vector<std::string> warnings;
};

/// Statistics of the cells of the region's particles (per-particle records of a whole or
/// streamed tessellation; sums run in particle order, so any tiling gives the same digits).
CellStatistics cell_statistics(const Snapshot& s, const CellRecords& t, const Region& r);
/// The same from a whole tessellation.
CellStatistics cell_statistics(const Snapshot& s, const Tessellation& t, const Region& r);
/// cell_statistics over several groups of particles at once (the slabs of a height
/// profile), in one pass: out[g] is what cell_statistics gives over the particles with
/// group == g, with region volume volumes[g]. `group` has one entry per particle, in
/// [0, volumes.size()) or -1 (in no group).
std::vector<CellStatistics> cell_statistics_by_group(const Snapshot& s, const CellRecords& t,
                                                     const std::vector<int>& group,
                                                     const std::vector<double>& volumes);

}  // namespace pack::voronoi

// Height profiles of a deposit: the summary's statistics (phi, phi_cells, omega, Z, q6,
// the crystalline fraction) over horizontal slabs of centre height instead of over the
// analysis region, to see whether the region is homogeneous and where the floor and the
// free surface stop mattering (tools/voro-analyze/README.md, "Height profiles").
#pragma once
#include <string>
#include <vector>

#include "analysis/voro_analysis.h"

namespace pack::analysis {

/// One slab: the particles whose centre has z_lo <= z < z_hi.
struct ProfileSlab {
  double z_lo = 0, z_hi = 0;  // length units of the snapshot
  double z_mid_radii = 0;     // the slab's middle above the box's lower bound, in mean radii
  std::size_t n = 0;          // centres in the slab
  std::size_t n_region = 0;   // of which in the analysis region (--bulk, --region)
  /// phi = particle volume of the slab's centres / slab volume (L_x L_y (z_hi - z_lo)),
  /// always; phi_cells, omega and the cell counts when volumes were computed.
  double phi = 0;
  bool has_cells = false;
  voronoi::CellStatistics cells;
  bool has_contacts = false;
  contacts::CoordinationStats z;
  bool has_order = false;
  contacts::OrderMeans order;
};

/// Slabs of `slab_radii` mean radii from the lower z bound of the box up to the highest
/// centre, each with the statistics of the quantities `r` holds (the same definitions and
/// options as the summary: contact criterion, rattler rule, wall contacts, order
/// thresholds). Throws InputError if slab_radii is not a positive number or makes more
/// than kMaxProfileSlabs slabs.
std::vector<ProfileSlab> height_profile(const Snapshot& s, const FrameResult& r, const AnalysisOptions& opt,
                                        double slab_radii);
inline constexpr std::size_t kMaxProfileSlabs = 1000000;

/// The profile as CSV (one row per slab; a quantity not computed is an empty field):
/// z_lo, z_hi [length], z_mid_radii (slab middle above the box's lower bound, mean radii),
/// n, n_region, phi, then with volumes phi_cells, omega, n_cells, n_unbounded, n_clipped,
/// with contacts Z, Z_err, n_Z, with order q6_mean, crystalline_fraction.
void write_profile(const std::string& path, const std::vector<ProfileSlab>& slabs,
                   const std::vector<std::string>& header_comments, bool overwrite);

}  // namespace pack::analysis

// Local bond-orientational order (Steinhardt, Nelson & Ronchetti 1983) and the crystalline
// spheres it identifies (ten Wolde, Ruiz-Montero & Frenkel 1996): what tells a packing that
// has crystallised from an amorphous one of the same phi (src/contacts/README.md, "Bond
// order"). Needs pack_core only.
#pragma once
#include <complex>
#include <cstdint>
#include <vector>

#include "core/snapshot.h"

namespace pack::contacts {

struct BondOrderOptions {
  /// Neighbours: centres closer than cutoff x (R_i + R_j). 1.2 keeps the first shell of a
  /// dense packing (12 in FCC and HCP, 6 in SC, 8 + 6 in BCC) and no second shell of the
  /// close-packed lattices (at 1.41 diameters).
  double cutoff = 1.2;
  /// A bond i-j is solid when the normalised q6(i) . q6(j)* exceeds this ...
  double solid_bond = 0.7;
  /// ... and a sphere is crystalline with at least this many solid bonds.
  int solid_bonds = 8;
};

struct BondOrder {
  BondOrderOptions options;         // what it was computed with
  std::vector<double> q6;           // per particle; 0 for a particle without neighbours
  std::vector<int> neighbours;      // per particle
  std::vector<int> solid_bonds;     // per particle
  std::vector<char> crystalline;    // per particle: solid_bonds >= options.solid_bonds
  // Over the region's particles:
  double q6_mean = 0;
  double crystalline_fraction = 0;
  std::int64_t n_used = 0;
};

/// q_6m(i) = (1/N_b) sum_j Y_6m(r_ij) over the neighbours j of i (periodic images
/// included), q6(i) = sqrt(4 pi / 13 sum_m |q_6m(i)|^2). `region` is a per-particle mask
/// (empty = all): neighbours outside it still count, the means are over the particles in
/// it. Throws InputError for options out of range (cutoff > 0, solid_bond in (-1, 1),
/// solid_bonds >= 1).
BondOrder bond_order(const Snapshot& s, const std::vector<char>& region, const BondOrderOptions& opt = {});

/// The region means of BondOrder over one group of particles.
struct OrderMeans {
  double q6_mean = 0;
  double crystalline_fraction = 0;
  std::int64_t n_used = 0;
};
/// BondOrder's means over several groups at once (the slabs of a height profile), in one
/// pass: m[g] is what bond_order gives over the mask (group == g). `group` has one entry per
/// particle, in [0, n_groups) or -1 (in no group).
std::vector<OrderMeans> order_means_by_group(const BondOrder& b, const std::vector<int>& group, std::size_t n_groups);

/// Y_lm(theta, phi) for l = 6, m = -6..6 of a unit vector (Condon-Shortley phase), the
/// spherical harmonics bond_order uses; `out` has 13 entries, out[m + 6].
void spherical_harmonics_6(const Vec3& unit, std::complex<double>* out);

}  // namespace pack::contacts

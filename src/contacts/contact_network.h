// Contact network of a snapshot and its coordination statistics (src/CONVENTIONS.md,
// "Contacts, coordination, force-balance counts"): which pairs touch, by the
// snapshot's own contact list or by a geometric criterion, then Z, P(Z) and the
// particles with 0, 1, 2 contacts over a region, with optional rattler removal.
// Needs no tessellation.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/snapshot.h"
#include "core/tolerances.h"

namespace pack::contacts {

/// Where the contacts came from (reported as Z_criterion in the results rows).
enum class ContactCriterion {
  SnapshotList,  // the snapshot's own list (the DEM's, JKR contacts at negative overlap kept)
  Geometric,     // r_ij <= R_i + R_j + tol * min(R_i, R_j)
};

/// "snapshot" or "geometric(tol=<t> radii)".
std::string criterion_name(ContactCriterion c, double tol_radii);

/// How to choose the criterion.
enum class ContactSource {
  Auto,       // the snapshot's list when Snapshot::has_contacts, else geometric
  Snapshot,   // the snapshot's list; InputError if it has none
  Geometric,  // geometric even when the snapshot has a list
};

struct ContactOptions {
  ContactSource source = ContactSource::Auto;
  /// Geometric tolerance in units of the smaller radius of the pair (dimensionless, >= 0).
  double tol_radii = tol::kDefaultContactTolRadii;
};

/// One edge of the network. j == kWallIndex for a contact with the floor/wall
/// (only from a snapshot list). For geometric contacts `snapshot_index` is -1.
struct ContactEdge {
  std::int64_t i = 0;
  std::int64_t j = 0;
  std::int64_t snapshot_index = -1;  // index into Snapshot::contacts, or -1
  double gap = 0;  // r_ij - R_i - R_j (length unit of the snapshot); snapshot list: -overlap
};

/// The contact network of one snapshot.
struct ContactNetwork {
  ContactCriterion criterion = ContactCriterion::Geometric;
  double tol_radii = 0;                 // geometric tolerance used (radii); 0 for the list
  std::vector<ContactEdge> edges;
  std::size_t n_particles = 0;
  std::size_t n_wall_contacts = 0;      // edges with j == kWallIndex
  std::size_t n_self_image = 0;         // geometric contacts of a particle with its own image
  std::string criterion_text() const { return criterion_name(criterion, tol_radii); }
};

/// Builds the network. Geometric contacts use a cell list (NeighbourGrid), periodic
/// along periodic axes only. Throws InputError for a negative/non-finite tolerance,
/// or when ContactSource::Snapshot is asked of a snapshot without a contact list.
/// Precondition: `s` passed Snapshot::validate_and_wrap().
ContactNetwork build_contacts(const Snapshot& s, const ContactOptions& opt = {});

/// Rattler removal, applied only when asked (src/CONVENTIONS.md: adhesive packings keep
/// particles with one or two contacts stable).
/// Rule: repeatedly remove every particle with fewer than `min_contacts` contacts
/// (wall contacts count, the wall is never removed), deleting its contacts from its
/// neighbours, until no particle changes. Default 4 = d + 1, the minimum for a
/// frictionless sphere to be held by repulsive forces in 3D; 2 is the frictional
/// choice; 1 strips only the isolated particles.
struct RattlerRule {
  bool remove = false;
  int min_contacts = 4;
};

struct CoordinationOptions {
  /// Region mask (one entry per particle, nonzero = in the region); empty = all.
  std::vector<char> region;
  RattlerRule rattlers;
  /// Whether contacts with the floor/wall count toward Z (snapshot lists only).
  bool count_wall_contacts = true;
};

/// Z statistics of a region. Each contact is counted from both of its particles; a
/// contact with a particle outside the region still counts for the one inside.
struct CoordinationStats {
  std::size_t n_region = 0;     // particles in the region (before rattler removal)
  std::size_t n_counted = 0;    // particles the statistics are over (region minus rattlers)
  double Z = 0;                 // mean contacts per counted particle (0 when n_counted = 0)
  double Z_err = 0;             // standard error of that mean, sd / sqrt(n_counted)
  std::vector<std::size_t> histogram;  // histogram[k] = counted particles with k contacts
  std::vector<double> P;               // P(Z = k) = histogram[k] / n_counted
  std::size_t n0 = 0, n1 = 0, n2 = 0;  // counted particles with 0, 1, 2 contacts
  // Rattler removal (zeros when not asked).
  bool rattlers_removed = false;
  int rattler_min_contacts = 0;
  std::size_t n_rattlers = 0;          // removed particles in the whole snapshot
  std::size_t n_rattlers_region = 0;   // of which in the region
  int rattler_iterations = 0;          // passes until nothing changed
  /// Per particle (whole snapshot): contacts after removal (-1 for a removed rattler).
  std::vector<int> contacts_per_particle;
};

/// Computes Z, P(Z), n0/n1/n2 (and removes rattlers if asked). Throws InputError if
/// the region mask has the wrong size.
CoordinationStats coordination(const ContactNetwork& net, const CoordinationOptions& opt = {});

/// coordination() over several groups of particles at once (the slabs of a height profile):
/// stats[g] are what coordination() gives with the region mask (group == g), from one
/// rattler removal and one pass. `group` has one entry per particle, in [0, n_groups) or -1
/// (in no group); opt.region is ignored and contacts_per_particle is left empty.
std::vector<CoordinationStats> coordination_by_group(const ContactNetwork& net, const CoordinationOptions& opt,
                                                     const std::vector<int>& group, std::size_t n_groups);

/// Contacts per particle (both ends; wall contacts included when asked), no removal.
std::vector<int> contact_counts(const ContactNetwork& net, bool count_wall_contacts = true);

}  // namespace pack::contacts

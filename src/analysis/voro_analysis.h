// The voro-analyze pipeline as library calls: resolve the region, compute only the
// quantities asked for, and turn results into summary rows and per-particle columns.
// tools/voro-analyze/main.cpp only parses options and writes what this returns.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "contacts/bond_order.h"
#include "core/json.h"
#include "core/region.h"
#include "core/snapshot.h"
#include "io/snapshot_io.h"
#include "voronoi/cell_statistics.h"
#include "analysis/structure_report.h"
#include "voronoi/tessellation.h"

namespace pack::analysis {

/// Quantities voro-analyze can compute; each is computed only when asked.
struct Quantities {
  bool volumes = true;     // radical Voronoi cells: W, faces, phi_cells, omega
  bool neighbours = false; // per-face table (needs volumes)
  bool contacts = true;    // contact network, Z, P(Z): no tessellation needed
  bool forces = true;      // force-balance counts (when the snapshot has contact forces)
  /// forces was asked for by name: then a snapshot without a contact list is warned about;
  /// by default the counts are simply skipped for such snapshots.
  bool forces_explicit = false;
  bool omega_s = false;    // P_>(omega_s) (needs the tessellation)
  bool order = false;      // bond-orientational order q6, crystalline spheres (no tessellation)
};

/// Parses "volumes,neighbours,contacts,forces,omega_s,order" (comma separated; "z" is an alias
/// of contacts, "all" selects everything). Throws InputError naming --compute.
Quantities parse_quantities(const std::string& list);

struct AnalysisOptions {
  RegionSpec region;
  Quantities what;
  voronoi::OpenBoundary open = voronoi::OpenBoundary::Clip;
  int threads = 1;
  /// Along an open z axis, tessellate in a box whose upper wall sits this many mean radii
  /// above the highest particle top (if that is below the snapshot's wall); negative = keep
  /// the snapshot's box. Cells that do not reach the wall are identical either way (a cell
  /// inside the lower box is not clipped by it); the ones that do are flagged clipped or
  /// unbounded either way. A deposit under a tall empty box otherwise costs ~100x more:
  /// the cells of its surface reach the far wall and need periodic images far along x, y.
  double top_wall_radii = 4;
  /// Hold the whole tessellation (every face and polygon) at once instead of streaming it
  /// tile by tile (tools/voro-analyze/README.md, "Memory"). The results are the same to the last
  /// digit; only memory and time differ. For comparisons; streaming is the default.
  bool whole_box = false;
  /// Keep that whole tessellation in FrameResult::tessellation (implies whole_box), for
  /// callers that want the faces afterwards (the Python module).
  bool keep_tessellation = false;
  /// Particles per tessellation block (TessellationOptions::block_points; 0 = automatic).
  /// A library knob for tests of the tiling at small N: cells depend on it in the last
  /// bits, identically for the streamed and the whole-box run.
  std::size_t block_points = 0;
  /// Keep the per-face table for write_neighbours() (spooled to a temporary file in
  /// $TMPDIR, 48 bytes per face, and read back in particle order).
  bool neighbours_table = false;
  /// Neighbours and thresholds of the bond order (Quantities::order).
  contacts::BondOrderOptions order;
  /// Contacts, force balance and omega_s settings; its on/off switches are set from `what`.
  structure::StructureOptions structure;
};

/// Frames up to this size (one tessellation block: the smallest automatic block) are small
/// enough for voro-analyze to analyse several at once, one per thread; larger ones are
/// analysed one at a time with every thread inside (bounded memory with many frames).
inline constexpr std::size_t kSmallFrameParticles = 60000;

/// Per-face records of a streamed tessellation, spooled to an unlinked temporary file
/// (voro_analysis.cpp).
class FaceSpool;

/// Everything computed for one frame.
struct FrameResult {
  std::string file;   // input path
  long frame = 0;     // frame index in the file
  Region region;
  double phi_region = 0;  // sum of particle volumes in the region / region volume
  bool has_cells = false;
  voronoi::CellRecords cells;   // volume, flags, face count per particle; whole-box checks
  std::shared_ptr<voronoi::Tessellation> tessellation;  // with keep_tessellation only
  std::shared_ptr<const FaceSpool> faces;  // per-face table, when neighbours_table
  voronoi::CellStatistics cell_stats;
  double tessellation_seconds = 0;  // tessellation only (not the per-tile statistics)
  double tessellation_z_hi = 0;  // upper z bound of the box that was tessellated
  bool has_structure = false;
  structure::StructureResult structure;
  bool has_order = false;
  contacts::BondOrder order;     // with Quantities::order
  double order_seconds = 0;
  std::vector<std::string> warnings;
};

/// Runs the analysis of one snapshot.
FrameResult analyze(const Snapshot& s, const AnalysisOptions& opt);

/// One named value of the machine-readable summary; `text` is exact (17 digits) for numbers.
struct SummaryField {
  std::string name;
  std::string text;
  bool is_number = true;
  std::string unit;  // "" for dimensionless
};

/// The one-row summary of a frame (column names documented in tools/voro-analyze/README.md, "Summary").
std::vector<SummaryField> summary_fields(const Snapshot& s, const FrameResult& r);

/// Human-readable summary for the terminal.
std::string summary_text(const Snapshot& s, const FrameResult& r);

/// Per-particle columns (besides id, type, x, y, z, radius): cell volume, local phi,
/// omega_i, faces, in_region, cell flags. Undefined values (unbounded cells) are written
/// as +inf only where the flag column says so.
std::vector<io::ExtraColumn> per_particle_columns(const Snapshot& s, const FrameResult& r);

/// Writes the per-particle table: format from `format` ("csv", "h5", "dump") or, if empty,
/// from the extension of `path` (.csv, .h5/.h5md, .dump/.lammpstrj).
void write_per_particle(const std::string& path, std::string format, const Snapshot& s,
                        const FrameResult& r, const std::vector<std::string>& header_comments,
                        bool overwrite);

/// The results row that fit-eos reads (structure::results_columns() order).
std::vector<std::string> results_row(const Snapshot& s, const FrameResult& r);

/// Writes the per-face table (id_i, id_j, area, h_ij, normal) as CSV, in particle order.
/// Needs AnalysisOptions::neighbours_table (else InternalError).
void write_neighbours(const std::string& path, const Snapshot& s, const FrameResult& r,
                      const std::vector<std::string>& header_comments, bool overwrite);

/// Writes summary rows (one per frame) as CSV, atomically; frames that lack a field leave
/// its cell empty.
void write_summaries(const std::string& path, const std::vector<std::vector<SummaryField>>& rows,
                     const std::vector<std::string>& header_comments, bool overwrite);

/// The summary as JSON: one object for one row, an array of objects for several; numbers
/// stay numbers, absent and non-finite numbers are null (core/json.h).
Json summary_json(const std::vector<std::vector<SummaryField>>& rows);

}  // namespace pack::analysis

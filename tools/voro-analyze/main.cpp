// voro-analyze: radical Voronoi analysis of packing snapshots (tools/voro-analyze/README.md).
// Options -> pack::analysis calls -> report. All behaviour lives in src/; the option names
// follow tools/README.md.
#include <CGAL/version.h>
#include <H5public.h>

#include <boost/program_options.hpp>
#include <boost/version.hpp>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "analysis/height_profile.h"
#include "analysis/voro_analysis.h"
#include "core/atomic_file.h"
#include "core/command_line.h"
#include "core/errors.h"
#include "core/format.h"
#include "core/json.h"
#include "core/progress.h"
#include "core/tolerances.h"
#include "core/tool_options.h"
#include "core/version.h"
#include "io/csv.h"
#include "io/snapshot_io.h"

namespace po = boost::program_options;
using namespace pack;

namespace {

constexpr const char* kUsage =
    "Usage: voro-analyze SNAPSHOT [SNAPSHOT...] [options]\n\n"
    "Radical (power) Voronoi analysis of packings. SNAPSHOT is a LAMMPS text dump\n"
    "(plain, gzip or zstd) or an H5MD file written by this toolkit; the format is detected\n"
    "from the file's first bytes. Lengths are in the snapshot's own unit (SI metres for\n"
    "dem-pack output). The summary goes to stdout, warnings and progress to stderr.\n\n"
    "Options";

constexpr const char* kEpilog =
    "\nExit codes: 0 ok, 2 usage (unknown option, malformed value), 3 bad input data,\n"
    "4 missing input, 5 cannot write, 6 numerical failure, 70 internal error.\n\n"
    "Examples:\n"
    "  voro-analyze packing.h5 --bulk 4 --compute all --per-particle cells.csv --json summary.json\n"
    "      the bulk (4 mean radii off the floor and the surface): summary on stdout, every\n"
    "      quantity, a per-particle table and the summary as JSON\n"
    "  voro-analyze packing.h5 --bulk 4 --compute volumes,contacts,order --profile profile.csv\n"
    "      Z, phi_cells, q6 and the crystalline fraction per 2 mean radii of height, to see\n"
    "      whether the bulk is homogeneous\n"
    "  voro-analyze runs/*.h5 --bulk 4 --threads 2 --results results.csv\n"
    "      one results row per snapshot appended for fit-eos (runs may share the file)\n"
    "  voro-analyze atoms.dump.zst --radius-by-type 1=5e-6 --contact-file contacts.dump \\\n"
    "      --contact-columns id1=c_pp[1],id2=c_pp[2],fnx=c_pl[1],fny=c_pl[2],fnz=c_pl[3] \\\n"
    "      --thresholds recompute --mu-f 0.5 --w 0.03 --json -\n"
    "      a LAMMPS run: zstd dump without radii, contacts of compute property/local +\n"
    "      pair/local, force-balance counts with recomputed sliding limits, JSON on stdout\n";

/// Every option value as given on the command line.
struct Cli {
  std::vector<std::string> inputs;
  long frame = -1, timestep = 0;
  std::string region, compute, open = "clip", top_wall = "4";
  double bulk = -1;
  std::string contact_criterion = "auto", contact_file, thresholds = "auto";
  std::string contact_columns, radius_by_type;
  double contact_tol = tol::kDefaultContactTolRadii, threshold_tol = 1e-3, mu_f = -1, w = -1;
  double radius = 0, youngs_modulus = 0, poisson = 0, xi_crit = 0, theta_crit = 0;
  int rattlers = 0, threads = 1;
  std::string omega_s_method = "exact", omega_s_grid, omega_s_directions = "fibonacci";
  std::size_t omega_s_samples = 1000;
  unsigned long seed = 1;
  std::string per_particle, per_particle_format, neighbours, summary, results, json, omega_s_table, profile;
  double profile_slab = 2;
  bool all_frames = false, include_clipped = false, moments = false, force = false,
       quiet = false, whole_box = false;
};

po::options_description make_options(Cli& c) {
  po::options_description opts(kUsage);
  // clang-format off
  opts.add_options()
    ("help,h", "print this help and exit")
    ("version", "print the version (and library versions) and exit")
    ("input", po::value(&c.inputs), "snapshot file(s) (positional)")
    ("frame", po::value(&c.frame), "frame index in multi-frame files: 0-based, negative counts "
                                   "from the end (default -1 = last)")
    ("timestep", po::value(&c.timestep), "select the frame with this timestep instead of --frame")
    ("all-frames", po::bool_switch(&c.all_frames),
        "analyse every frame of each file (one summary row per frame)")
    ("region", po::value(&c.region), "analysis region ZMIN:ZMAX of particle centres, in length "
                                     "units (either side may be empty = box bound)")
    ("bulk", po::value(&c.bulk), "bulk rule for deposits (open z): keep the centres more than this "
                                 "many mean radii above the floor (the plane moved into the nearest "
                                 "gap between particle layers) and inside the free surface (the "
                                 "height map a probe sphere of the mean radius meets, eroded by a "
                                 "ball of this radius); a pile too thin for any bulk is refused, a "
                                 "thin one warned about; periodic z: the slab this far inside the "
                                 "particles; ignored with --region [mean radii]")
    ("compute", po::value(&c.compute)->default_value("volumes,contacts,forces"),
        "comma-separated quantities to compute, and only these: volumes (radical Voronoi "
        "cells: W, faces, phi_cells, omega), neighbours (per-face table; implies volumes), "
        "contacts (contact network, Z, P(Z); needs no tessellation), forces (force-balance "
        "counts from the snapshot's contact forces; with the default list only for snapshots "
        "that carry a contact list), omega_s (P_>(omega_s); implies volumes), order "
        "(bond-orientational order q6 and crystalline spheres: neighbours within 1.2 (R_i + "
        "R_j), crystalline with >= 8 solid bonds q6(i).q6(j)* > 0.7; no tessellation), all")
    ("contact-criterion", po::value(&c.contact_criterion)->default_value("auto"),
        "which contacts count: auto (the snapshot's own contact list when it has one, else "
        "geometric), snapshot (insist on the list), geometric (r_ij <= R_i + R_j + tol)")
    ("contact-file", po::value(&c.contact_file),
        "contact list with forces and torques for a LAMMPS dump, joined by particle ids and "
        "timestep: a dump local / pair-local style file with columns id1 id2 [fnx fny fnz ftx "
        "fty ftz mrx mry mrz mtx mty mtz overlap contact_radius flags age] (dem-pack writes it "
        "beside its dump; forces N, torques N m, age s)")
    ("contact-columns", po::value(&c.contact_columns),
        "which column of --contact-file holds which quantity, for files LAMMPS writes (columns "
        "named c_ID[k] by compute property/local and pair/local): comma-separated "
        "QUANTITY=COLUMN, quantities id1 id2 fnx fny fnz ftx fty ftz mrx mry mrz mtx mty mtz "
        "overlap contact_radius flags age, or frx fry frz (pair granular's rolling force, values "
        "5-7) and mt (its signed twisting torque, value 9) instead of mr*, mt*; e.g. "
        "id1=c_pp[1],id2=c_pp[2],fnx=c_pl[1],fny=c_pl[2],fnz=c_pl[3]")
    ("radius", po::value(&c.radius),
        "radius of every particle, for dumps without a radius or diameter column (dump atom); "
        "refused for files that have radii [length unit of the dump, m for SI]")
    ("radius-by-type", po::value(&c.radius_by_type),
        "radius per atom type for dumps without a radius column: T=R pairs, comma separated, "
        "e.g. 1=5e-6,2=7.5e-6 (needs the dump's type column; exclusive with --radius) [length]")
    ("mu-f", po::value(&c.mu_f), "sliding friction coefficient mu_f of the recomputed sliding and "
                                 "twisting limits; default the snapshot's metadata 'mu_f' "
                                 "(dimensionless)")
    ("w", po::value(&c.w), "work of adhesion w of the recomputed limits (F_C = 3/2 pi w R); "
                           "default the metadata 'w_sim' (the simulated contact of a "
                           "reduced-stiffness dem-pack run), else 'w'; recompute refuses to run "
                           "without it [J/m^2]")
    ("youngs-modulus", po::value(&c.youngs_modulus),
        "Young's modulus E of particles and floor, for the recomputed rolling limit (a0), the "
        "elastic normal force in the caps and the JKR contact radius of contacts without one; "
        "default the metadata 'E_sim', else 'E' [Pa]")
    ("poisson", po::value(&c.poisson), "Poisson ratio nu (with --youngs-modulus: E* = E / (2 (1 - "
                                       "nu^2))); default the metadata 'nu' (dimensionless)")
    ("xi-crit", po::value(&c.xi_crit),
        "critical rolling displacement xi_crit of the recomputed rolling limit 4 F_C (a/a0)^(3/2) "
        "xi_crit; exclusive with --theta-crit; default the metadata 'xi_crit' [m]")
    ("theta-crit", po::value(&c.theta_crit),
        "critical rolling angle theta_crit = xi_crit / R (R the reduced radius of each contact); "
        "exclusive with --xi-crit; default the metadata 'theta_crit' [rad]")
    ("contact-tol", po::value(&c.contact_tol)->default_value(c.contact_tol, "1e-6"),
        "geometric contact tolerance tol, in units of the smaller radius of the pair")
    ("rattlers", po::value(&c.rattlers)->default_value(0),
        "remove rattlers iteratively: particles with fewer than this many contacts (e.g. 4 = "
        "d+1 frictionless, 2 frictional); 0 = keep all (adhesive packings hold 1-2 contacts)")
    ("thresholds", po::value(&c.thresholds)->default_value("auto"),
        "which contacts are at the sliding/rolling/twisting limit: flags (stored by the DEM), "
        "recompute (from the forces and torques with the DEM's limits: mu_f and w always, E, nu "
        "and xi_crit or theta_crit for rolling torques; refused when one is missing), auto "
        "(flags when present, else recompute what can be, the rest reported unknown)")
    ("threshold-tol", po::value(&c.threshold_tol)->default_value(c.threshold_tol, "1e-3"),
        "relative tolerance of the threshold test |load| >= (1 - tol) limit (dimensionless)")
    ("omega-s-method", po::value(&c.omega_s_method)->default_value("exact"),
        "how P_>(omega_s) is computed: exact (closed-form face solid angles, no sampling "
        "error) or sampled")
    ("omega-s-grid", po::value(&c.omega_s_grid),
        "omega_s grid for P_> and the density: log:LO:HI:N or lin:LO:HI:N (dimensionless; "
        "default log:1e-3:10:81)")
    ("omega-s-samples", po::value(&c.omega_s_samples)->default_value(1000),
        "sampled omega_s: directions per particle")
    ("omega-s-directions", po::value(&c.omega_s_directions)->default_value("fibonacci"),
        "sampled omega_s: fibonacci (randomly rotated spherical Fibonacci set) or random")
    ("seed", po::value(&c.seed)->default_value(1), "random seed of the sampled omega_s")
    ("include-clipped", po::bool_switch(&c.include_clipped),
        "omega_s: include cells clipped at an open wall (the wall acts as a face)")
    ("omega-s-table", po::value(&c.omega_s_table),
        "write P_>(omega_s) and the density on the grid as CSV (one frame; fit-eos "
        "--omega-s-table reads it)")
    ("open", po::value(&c.open)->default_value("clip"),
        "cells unbounded along an open axis: clip (clip to the box, flagged 'clipped') or mark "
        "(volume +inf, flagged 'unbounded', left out of averages)")
    ("top-wall", po::value(&c.top_wall)->default_value("4"),
        "along an open z axis, tessellate with the upper wall this many mean radii above the "
        "highest particle top (when below the snapshot's wall), or 'box' to keep the "
        "snapshot's wall; only cells that reach the wall (flagged clipped/unbounded) differ, "
        "and a deposit under a tall empty box runs ~100x faster [mean radii]")
    ("threads", po::value(&c.threads)->default_value(1),
        "worker threads: small frames (up to 60000 particles, one tessellation block, per "
        "thread) are analysed in parallel, a larger frame alone with every thread inside its "
        "tessellation and omega_s (results identical for any count)")
    ("whole-box", po::bool_switch(&c.whole_box),
        "hold the whole tessellation (every face and polygon, ~7 kB per particle) in memory at "
        "once instead of streaming it tile by tile (one tessellation block per thread, a "
        "bounded amount at any N); the results are the same to the last digit: for comparisons")
    ("per-particle", po::value(&c.per_particle),
        "per-particle table (id, type, x, y, z, radius, in_region, cell_volume [length^3], "
        "local_phi, omega, faces, cell_flags, Z, n_sliding, n_rolling, n_twisting, omega_s "
        "moments); format from the extension or --per-particle-format (one frame)")
    ("per-particle-format", po::value(&c.per_particle_format),
        "per-particle format: csv (pandas: comment='#'), h5 (H5MD, extra arrays beside the "
        "positions) or dump (LAMMPS text dump with extra columns, for OVITO)")
    ("per-particle-moments", po::bool_switch(&c.moments),
        "per-particle mean and variance of omega_s in --per-particle")
    ("profile", po::value(&c.profile),
        "height profile CSV: per slab of centre height from the box's lower bound (the floor) "
        "to the highest centre, n, n_region, phi, and of the quantities computed phi_cells, "
        "omega, Z, Z_err, q6_mean, crystalline_fraction, by the summary's definitions (one frame)")
    ("profile-slab", po::value(&c.profile_slab)->default_value(2, "2"),
        "slab thickness of --profile [mean radii]")
    ("neighbours", po::value(&c.neighbours), "per-face CSV: id_i, id_j (or wall_*), area "
                                             "[length^2], h_ij [length], outward normal (one "
                                             "frame)")
    ("summary", po::value(&c.summary), "summary as CSV, one row per frame")
    ("json", po::value(&c.json), "summary as JSON to this file ('-' = stdout instead of the "
                                 "text summary): an object, or an array for several frames; "
                                 "non-finite and missing values are null")
    ("results", po::value(&c.results),
        "append one row per frame to this results CSV for fit-eos (file, frame, step, Ad, "
        "mu_f, w, r_p, rho_p, U0, N, phi, phi_cells, omega, Z, Z_err, Z_criterion, "
        "f_sliding, f_rolling, f_twisting); created if absent; several runs may append to one "
        "file at once (the file is locked for each append, so no row is lost)")
    ("force", po::bool_switch(&c.force), "overwrite existing output files")
    ("quiet,q", po::bool_switch(&c.quiet),
        "no warnings or progress on stderr (warnings still count in the summary's n_warnings)");
  // clang-format on
  return opts;
}

/// One keyword option: the value must be one of `words`, else UsageError.
template <class T>
T keyword(const std::string& option, const std::string& value,
          const std::vector<std::pair<const char*, T>>& words) {
  std::string list;
  for (const auto& [w, v] : words) {
    if (value == w) return v;
    list += (list.empty() ? "" : ", ") + std::string(w);
  }
  throw UsageError(option + ": expected one of " + list + ", found '" + value + "'");
}

/// The library's options from the command line; checks every value.
analysis::AnalysisOptions analysis_options(const Cli& c, const po::variables_map& vm) {
  analysis::AnalysisOptions ao;
  // The default list computes the force balance only for snapshots with a contact list.
  if (!vm["compute"].defaulted()) ao.what = analysis::parse_quantities(c.compute);
  if (c.threads < 1) throw InputError("--threads: expected a positive integer, found " + std::to_string(c.threads));
  ao.threads = c.threads;
  ao.whole_box = c.whole_box;
  ao.neighbours_table = !c.neighbours.empty();
  ao.open = keyword<voronoi::OpenBoundary>("--open", c.open, {{"clip", voronoi::OpenBoundary::Clip},
                                                               {"mark", voronoi::OpenBoundary::Mark}});
  if (!c.region.empty()) parse_z_range(c.region, "--region", ao.region);
  if (vm.count("bulk")) ao.region.bulk_radii = c.bulk;
  if (c.top_wall == "box") {
    ao.top_wall_radii = -1;
  } else {
    std::size_t used = 0;
    try {
      ao.top_wall_radii = std::stod(c.top_wall, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != c.top_wall.size())
      throw UsageError("--top-wall: expected a number of mean radii or 'box', found '" + c.top_wall + "'");
    if (!(ao.top_wall_radii >= 0) || !std::isfinite(ao.top_wall_radii))
      throw InputError("--top-wall: expected a non-negative number of mean radii, found '" + c.top_wall + "'");
  }
  auto& so = ao.structure;
  so.contact.source = keyword<contacts::ContactSource>(
      "--contact-criterion", c.contact_criterion,
      {{"auto", contacts::ContactSource::Auto},
       {"snapshot", contacts::ContactSource::Snapshot},
       {"geometric", contacts::ContactSource::Geometric}});
  so.contact.tol_radii = c.contact_tol;
  if (c.rattlers < 0) throw InputError("--rattlers: expected 0 (keep all) or a positive contact count");
  so.rattlers.remove = c.rattlers > 0;
  so.rattlers.min_contacts = c.rattlers;
  so.balance.thresholds = keyword<contacts::ThresholdSource>(
      "--thresholds", c.thresholds,
      {{"auto", contacts::ThresholdSource::Auto},
       {"flags", contacts::ThresholdSource::Flags},
       {"recompute", contacts::ThresholdSource::Recompute}});
  if (!(c.threshold_tol >= 0 && c.threshold_tol < 1))
    throw InputError("--threshold-tol: expected a number in [0, 1), found " + std::to_string(c.threshold_tol));
  so.balance.threshold_tol = c.threshold_tol;
  if (vm.count("mu-f")) {
    if (!(c.mu_f >= 0) || !std::isfinite(c.mu_f)) throw InputError("--mu-f: expected a finite number >= 0");
    so.balance.mu_f = c.mu_f;
  }
  if (vm.count("w")) {
    if (!(c.w >= 0) || !std::isfinite(c.w)) throw InputError("--w: expected a finite number >= 0 (J/m^2)");
    so.balance.work_of_adhesion = c.w;
  }
  if (vm.count("youngs-modulus")) {
    if (!(c.youngs_modulus > 0) || !std::isfinite(c.youngs_modulus))
      throw InputError("--youngs-modulus: expected a finite number > 0 (Pa)");
    so.balance.youngs_modulus = c.youngs_modulus;
  }
  if (vm.count("poisson")) {
    if (!(c.poisson > -1 && c.poisson < 0.5)) throw InputError("--poisson: expected a number in (-1, 0.5)");
    so.balance.poisson = c.poisson;
  }
  if (vm.count("xi-crit") && vm.count("theta-crit"))
    throw InputError("--xi-crit and --theta-crit both given: xi_crit = theta_crit R fixes one from the other");
  if (vm.count("xi-crit")) {
    if (!(c.xi_crit > 0) || !std::isfinite(c.xi_crit)) throw InputError("--xi-crit: expected a finite number > 0 (m)");
    so.balance.xi_crit = c.xi_crit;
  }
  if (vm.count("theta-crit")) {
    if (!(c.theta_crit > 0) || !std::isfinite(c.theta_crit))
      throw InputError("--theta-crit: expected a finite number > 0 (rad)");
    so.balance.theta_crit = c.theta_crit;
  }
  so.omega.method = keyword<voronoi::OmegaSMethod>(
      "--omega-s-method", c.omega_s_method,
      {{"exact", voronoi::OmegaSMethod::Exact}, {"sampled", voronoi::OmegaSMethod::Sampled}});
  if (!c.omega_s_grid.empty()) so.omega.grid = voronoi::parse_grid(c.omega_s_grid, "--omega-s-grid");
  if (c.omega_s_samples < 1) throw InputError("--omega-s-samples: expected a positive number of directions");
  so.omega.samples = c.omega_s_samples;
  so.omega.directions = keyword<voronoi::DirectionSet>(
      "--omega-s-directions", c.omega_s_directions,
      {{"fibonacci", voronoi::DirectionSet::Fibonacci}, {"random", voronoi::DirectionSet::Random}});
  so.omega.seed = c.seed;
  so.omega.include_clipped = c.include_clipped;
  so.omega.particle_moments = c.moments;
  if (!c.omega_s_table.empty() && !ao.what.omega_s)
    throw InputError("--omega-s-table needs omega_s: add it to --compute");
  if (!c.neighbours.empty() && !ao.what.volumes)
    throw InputError("--neighbours needs the tessellation: add volumes to --compute");
  return ao;
}

/// How the inputs are read: radii for dumps without them, the contact file's column map.
struct ReadSetup {
  io::ReadOptions read;
  io::ContactColumns contact_columns;
};

ReadSetup read_setup(const Cli& c, const po::variables_map& vm) {
  ReadSetup r;
  if (vm.count("radius")) {
    if (!(c.radius > 0) || !std::isfinite(c.radius))
      throw InputError("--radius: expected a finite number > 0 (length unit of the dump)");
    r.read.radius.all = c.radius;
  }
  if (vm.count("radius-by-type")) {
    if (r.read.radius.all) throw InputError("--radius and --radius-by-type both given: choose one");
    r.read.radius.by_type = io::parse_radius_by_type(c.radius_by_type, "--radius-by-type");
  }
  if (vm.count("contact-columns")) {
    if (c.contact_file.empty()) throw InputError("--contact-columns needs --contact-file");
    r.contact_columns = io::parse_contact_columns(c.contact_columns, "--contact-columns");
  }
  return r;
}

io::FrameSelection frame_selection(const Cli& c, const po::variables_map& vm) {
  io::FrameSelection sel;
  if (c.all_frames) sel.all = true;
  else if (vm.count("timestep")) sel.timestep = c.timestep;
  else sel.index = c.frame;
  return sel;
}

/// Checks every output before the long work, so a bad path fails in a second, not after it.
void check_outputs(const Cli& c) {
  const std::string& m = c.summary;
  if (m.size() >= 5 && m.compare(m.size() - 5, 5, ".json") == 0)
    throw UsageError("--summary writes CSV; use --json " + m + " for the JSON summary");
  for (const auto* p : {&c.per_particle, &c.neighbours, &c.summary, &c.omega_s_table, &c.profile})
    if (!p->empty()) check_writable(*p, c.force);
  if (!c.json.empty() && c.json != "-") check_writable(c.json, c.force);
  if (!c.results.empty()) check_writable(c.results, /*overwrite=*/true);  // appended: only its directory
}

/// One analysed frame, reduced to what is reported: the frame itself is dropped at once.
struct Report {
  std::string source, text;
  std::vector<analysis::SummaryField> fields;
  std::vector<std::string> results_row, warnings;
  std::exception_ptr error;
};

/// The one frame of a single-frame run, kept for its per-particle, per-face and omega_s
/// tables.
struct Kept {
  Snapshot snapshot;
  analysis::FrameResult result;
};

/// Reads the frames one at a time (SnapshotStream) and analyses them; several frames are
/// never all in memory. Small frames (at most analysis::kSmallFrameParticles) run
/// concurrently on one thread each, at most `threads` of them; a larger frame waits for them
/// and runs alone with every thread inside it (tessellation blocks, omega_s). Reports come
/// back in input order and do not depend on the thread count.
std::vector<Report> analyze_frames(const Cli& c, const io::FrameSelection& sel, const ReadSetup& rs,
                                   const analysis::AnalysisOptions& ao, bool single, Kept& kept) {
  const std::size_t small_frame = analysis::kSmallFrameParticles;
  const int threads = ao.threads;
  std::vector<Report> reports;
  std::mutex mutex;
  std::condition_variable changed;
  std::size_t running = 0, running_particles = 0;
  bool running_large = false, stop = false;
  std::vector<std::thread> pool;
  auto analyse = [&](std::size_t k, const std::string& path, Snapshot snap, int inner_threads) {
    Report rep;
    try {
      analysis::AnalysisOptions o = ao;
      o.threads = inner_threads;
      analysis::FrameResult r = analysis::analyze(snap, o);
      r.file = path;
      r.frame = static_cast<long>(snap.frame_index);
      rep.source = snap.source;
      rep.text = analysis::summary_text(snap, r);
      rep.fields = analysis::summary_fields(snap, r);
      if (!c.results.empty()) rep.results_row = analysis::results_row(snap, r);
      rep.warnings = r.warnings;
      if (single) kept = Kept{std::move(snap), std::move(r)};
    } catch (...) {
      rep.error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex);
    if (rep.error) stop = true;
    reports[k] = std::move(rep);
  };
  Progress progress("voro-analyze", static_cast<double>(c.inputs.size()), !c.quiet && !single);
  try {
    for (std::size_t p = 0; p < c.inputs.size() && !stop; ++p) {
      io::SnapshotStream stream(c.inputs[p], sel, rs.read);
      for (Snapshot f; !stop && stream.next(f);) {
        if (!c.contact_file.empty()) io::read_lammps_contacts(c.contact_file, f, rs.contact_columns);
        const std::size_t n = f.size();
        const bool large = single || n > small_frame || threads == 1;
        std::unique_lock<std::mutex> lock(mutex);
        changed.wait(lock, [&] {
          return stop || running == 0 ||
                 (!large && !running_large && running < std::size_t(threads) &&
                  running_particles + n <= small_frame * std::size_t(threads));
        });
        if (stop) break;
        const std::size_t k = reports.size();
        reports.emplace_back();
        ++running;
        running_particles += n;
        running_large = large;
        lock.unlock();
        auto job = [&, k, n, large, path = c.inputs[p]](Snapshot snap) {
          analyse(k, path, std::move(snap), large ? threads : 1);
          std::lock_guard<std::mutex> guard(mutex);
          --running;
          running_particles -= n;
          if (large) running_large = false;
          changed.notify_all();
        };
        if (large) job(std::move(f));  // alone: every thread works inside this frame
        else pool.emplace_back(job, std::move(f));
        f = Snapshot();
      }
      progress.update(static_cast<double>(p + 1), std::to_string(reports.size()) + " frames");
    }
  } catch (...) {
    for (auto& t : pool) t.join();
    throw;
  }
  for (auto& t : pool) t.join();
  progress.finish();
  for (const Report& rep : reports)
    if (rep.error) std::rethrow_exception(rep.error);
  return reports;
}

/// Prints the summaries and warnings and writes every requested output.
void report(const Cli& c, const analysis::AnalysisOptions& ao, const std::vector<Report>& reports, bool single,
            const Kept& kept, const std::vector<std::string>& header) {
  const bool json_to_stdout = c.json == "-";
  std::vector<std::vector<analysis::SummaryField>> rows;
  std::vector<std::vector<std::string>> result_rows;
  std::size_t n_warnings = 0;
  for (const Report& rep : reports) {
    n_warnings += rep.warnings.size();
    if (!c.quiet)
      for (const auto& w : rep.warnings)
        std::fprintf(stderr, "voro-analyze: warning: %s: %s\n", rep.source.c_str(), w.c_str());
    if (!json_to_stdout) std::cout << rep.text << (single ? "" : "\n");
    rows.push_back(rep.fields);
    if (!c.results.empty()) result_rows.push_back(rep.results_row);
  }
  if (single) {
    const Snapshot& s = kept.snapshot;
    if (!c.per_particle.empty())
      analysis::write_per_particle(c.per_particle, c.per_particle_format, s, kept.result, header, c.force);
    if (!c.neighbours.empty()) analysis::write_neighbours(c.neighbours, s, kept.result, header, c.force);
    if (!c.omega_s_table.empty())
      structure::write_omega_s_table(c.omega_s_table, kept.result.structure.omega_s, header, c.force);
    if (!c.profile.empty())
      analysis::write_profile(c.profile, analysis::height_profile(s, kept.result, ao, c.profile_slab), header,
                              c.force);
  }
  if (!c.json.empty()) write_json_file(c.json, analysis::summary_json(rows), c.force);
  if (!c.summary.empty()) analysis::write_summaries(c.summary, rows, header, c.force);
  if (!c.results.empty())  // locked in-place append: concurrent runs may share the file
    io::append_csv(c.results, structure::results_columns(), result_rows, header);
  if (!c.quiet && n_warnings)
    std::fprintf(stderr, "voro-analyze: %zu warning(s) over %zu frame(s)\n", n_warnings, reports.size());
}

void print_version() {
  std::printf("voro-analyze %s (CGAL %s, HDF5 %d.%d.%d, Boost %d.%d, Eigen %d.%d.%d)\n", PACK_VERSION,
              CGAL_VERSION_STR, H5_VERS_MAJOR, H5_VERS_MINOR, H5_VERS_RELEASE, BOOST_VERSION / 100000,
              BOOST_VERSION / 100 % 1000, EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION);
}

}  // namespace

int main(int argc, char** argv) {
  Cli c;
  po::options_description opts = make_options(c);
  po::positional_options_description pos;
  pos.add("input", -1);
  po::variables_map vm;
  if (!parse_tool_options("voro-analyze", argc, argv, opts, pos, vm)) return kExitUsage;
  if (vm.count("help")) {
    std::cout << opts << kEpilog;
    return kExitOk;
  }
  if (vm.count("version")) {
    print_version();
    return kExitOk;
  }
  if (c.inputs.empty()) {
    std::fprintf(stderr, "voro-analyze: no SNAPSHOT given (see --help)\n");
    return kExitUsage;
  }
  try {
    const analysis::AnalysisOptions ao = analysis_options(c, vm);
    const ReadSetup rs = read_setup(c, vm);
    const io::FrameSelection sel = frame_selection(c, vm);
    check_outputs(c);
    if (!vm["profile-slab"].defaulted() && c.profile.empty()) throw UsageError("--profile-slab needs --profile");
    if (!c.profile.empty() && !(c.profile_slab > 0 && std::isfinite(c.profile_slab)))
      throw UsageError("--profile-slab must be a positive number of mean radii, got " + format_cell(c.profile_slab));
    // One frame of one file, or --all-frames on a file of one frame.
    const bool one_frame_outputs =
        !c.per_particle.empty() || !c.neighbours.empty() || !c.omega_s_table.empty() || !c.profile.empty();
    bool single = c.inputs.size() == 1 && !sel.all;
    if (one_frame_outputs && c.inputs.size() == 1 && sel.all) single = io::list_timesteps(c.inputs[0]).size() == 1;
    if (one_frame_outputs && !single)
      throw InputError("--per-particle, --neighbours, --omega-s-table and --profile write one frame: select a "
                       "single frame of a single file");
    const std::vector<std::string> header = {
        "voro-analyze " + std::string(PACK_VERSION), "command: " + command_line(argc, argv),
        "lengths in the snapshot's unit (SI metres for dem-pack output)"};
    Kept kept;
    const std::vector<Report> reports = analyze_frames(c, sel, rs, ao, single, kept);
    report(c, ao, reports, single, kept, header);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "voro-analyze: error: %s\n", e.what());
    return exit_code(e);
  }
  return kExitOk;
}

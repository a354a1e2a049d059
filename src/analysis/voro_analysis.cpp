#include "analysis/voro_analysis.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>
#include <sstream>

#include "core/atomic_file.h"
#include "core/json.h"
#include "core/errors.h"
#include "io/csv.h"

namespace pack::analysis {

Quantities parse_quantities(const std::string& list) {
  Quantities q;
  q.volumes = q.contacts = q.forces = false;
  std::stringstream ss(list);
  std::string item;
  bool any = false;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    any = true;
    if (item == "volumes") {
      q.volumes = true;
    } else if (item == "neighbours" || item == "neighbors") {
      q.volumes = q.neighbours = true;
    } else if (item == "contacts" || item == "z" || item == "Z") {
      q.contacts = true;
    } else if (item == "forces") {
      q.forces = q.forces_explicit = true;
    } else if (item == "omega_s") {
      q.volumes = q.omega_s = true;
    } else if (item == "order") {
      q.order = true;
    } else if (item == "all") {
      q.volumes = q.neighbours = q.contacts = q.forces = q.forces_explicit = q.omega_s = q.order = true;
    } else {
      throw UsageError("--compute: unknown quantity '" + item +
                       "' (expected a comma-separated list of: volumes, neighbours, contacts, "
                       "forces, omega_s, order, all)");
    }
  }
  if (!any) throw InputError("--compute: empty list (expected e.g. volumes,neighbours)");
  return q;
}

/// Per-face records spooled tile by tile to an unlinked temporary file, read back in
/// particle order: each tile's faces are written in ascending particle order, so the
/// faces of particle i are the next n_faces[i] records of its tile.
class FaceSpool {
 public:
  explicit FaceSpool(std::size_t n_particles) : tile_of_(n_particles, 0) {
    dir_ = std::filesystem::temp_directory_path().string();
    std::string name = dir_ + "/voro-analyze-faces-XXXXXX";
    fd_ = ::mkstemp(name.data());
    if (fd_ < 0)
      throw OutputError("cannot create a temporary file in " + dir_ + " for the per-face table: " +
                        std::strerror(errno) + " (set TMPDIR)");
    ::unlink(name.c_str());  // anonymous: gone when closed, whatever happens
  }
  ~FaceSpool() {
    if (fd_ >= 0) ::close(fd_);
  }
  FaceSpool(const FaceSpool&) = delete;
  FaceSpool& operator=(const FaceSpool&) = delete;

  /// Thread-safe: tiles may arrive from several threads at once, in any order.
  void append(const voronoi::TessellationTile& t) {
    const voronoi::Tessellation& c = t.cells;
    std::vector<std::uint32_t> order(t.particle.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = std::uint32_t(k);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return t.particle[a] < t.particle[b]; });
    std::vector<voronoi::Face> f;
    f.reserve(c.faces.size());
    for (std::uint32_t k : order) f.insert(f.end(), c.faces.begin() + c.face_offset[k], c.faces.begin() + c.face_offset[k + 1]);
    std::uint64_t at = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (tiles_.size() <= t.index) tiles_.resize(t.index + 1);
      tiles_[t.index] = {records_, f.size()};
      at = records_;
      records_ += f.size();
    }
    for (std::uint32_t i : t.particle) tile_of_[i] = std::uint32_t(t.index);
    write_all(f.data(), f.size() * sizeof(voronoi::Face), at * sizeof(voronoi::Face));
  }

  /// Calls visit(i, face) for every face in particle order.
  template <class F>
  void for_each(const std::vector<std::uint32_t>& n_faces, F visit) const {
    // Up to ~64 MB of read buffers in all, at least 64 records per tile.
    const std::size_t per = std::max<std::size_t>(
        64, (std::size_t(64) << 20) / sizeof(voronoi::Face) / std::max<std::size_t>(tiles_.size(), 1));
    struct Cursor {
      std::uint64_t next = 0, end = 0;  // records of the tile still to read
      std::vector<voronoi::Face> buf;
      std::size_t pos = 0;
    };
    std::vector<Cursor> cur(tiles_.size());
    for (std::size_t t = 0; t < tiles_.size(); ++t) {
      cur[t].next = tiles_[t].first;
      cur[t].end = tiles_[t].first + tiles_[t].second;
    }
    for (std::size_t i = 0; i < n_faces.size(); ++i) {
      for (std::uint32_t q = 0; q < n_faces[i]; ++q) {
        Cursor& c = cur.at(tile_of_[i]);
        if (c.pos == c.buf.size()) {
          const std::size_t m = std::size_t(std::min<std::uint64_t>(per, c.end - c.next));
          if (m == 0) throw InternalError("per-face table: the spool ended early (particle index " + std::to_string(i) + ")");
          c.buf.resize(m);
          read_all(c.buf.data(), m * sizeof(voronoi::Face), c.next * sizeof(voronoi::Face));
          c.next += m;
          c.pos = 0;
        }
        visit(i, c.buf[c.pos++]);
      }
    }
  }

 private:
  void write_all(const void* p, std::size_t bytes, std::uint64_t offset) {
    const char* q = static_cast<const char*>(p);
    while (bytes) {
      const ssize_t w = ::pwrite(fd_, q, bytes, off_t(offset));
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0)
        throw OutputError("cannot write the per-face spool in " + dir_ + ": " + std::strerror(errno) +
                          " (disk full? set TMPDIR)");
      q += w;
      bytes -= std::size_t(w);
      offset += std::uint64_t(w);
    }
  }
  void read_all(void* p, std::size_t bytes, std::uint64_t offset) const {
    char* q = static_cast<char*>(p);
    while (bytes) {
      const ssize_t r = ::pread(fd_, q, bytes, off_t(offset));
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) throw InternalError("cannot read back the per-face spool: " + std::string(std::strerror(errno)));
      q += r;
      bytes -= std::size_t(r);
      offset += std::uint64_t(r);
    }
  }
  int fd_ = -1;
  std::string dir_;
  std::mutex mutex_;
  std::vector<std::uint32_t> tile_of_;                            // tile of each particle
  std::vector<std::pair<std::uint64_t, std::uint64_t>> tiles_;    // (first record, records) per tile
  std::uint64_t records_ = 0;
};

namespace {
/// The per-particle records of a whole tessellation.
voronoi::CellRecords records_of(const voronoi::Tessellation& t) {
  voronoi::CellRecords r;
  r.volume = t.volume;
  r.status = t.status;
  r.n_faces.resize(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) r.n_faces[i] = t.n_faces(i);
  static_cast<voronoi::TessellationCounts&>(r) = t;
  r.n_tiles = 1;
  return r;
}
}  // namespace

FrameResult analyze(const Snapshot& s, const AnalysisOptions& opt) {
  FrameResult r;
  r.region = resolve_region(s, opt.region);
  r.warnings = r.region.warnings;
  double vp = 0;
  for (std::size_t k = 0; k < s.size(); ++k)
    if (r.region.inside[k]) vp += s.radius[k] * s.radius[k] * s.radius[k];
  r.phi_region = 4.0 / 3.0 * std::numbers::pi * vp / r.region.volume;
  std::optional<voronoi::OmegaSAccumulator> omega;
  std::atomic<double> omega_seconds{0};
  if (opt.what.volumes) {
    voronoi::TessellationOptions to;
    to.open = opt.open;
    to.threads = opt.threads;
    to.faces = true;
    to.block_points = opt.block_points;
    // Face polygons cost about as much again as the cells: only for the exact omega_s.
    to.polygons = opt.what.omega_s && opt.structure.omega.method == voronoi::OmegaSMethod::Exact;
    r.tessellation_z_hi = s.box.hi[2];
    double top = -INFINITY, rsum = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
      top = std::max(top, s.position[k][2] + s.radius[k]);
      rsum += s.radius[k];
    }
    const double lowered =
        s.size() ? top + opt.top_wall_radii * rsum / static_cast<double>(s.size()) : INFINITY;
    if (!s.box.periodic[2] && opt.top_wall_radii >= 0 && lowered < s.box.hi[2]) {
      // Same particles, lower open wall (see AnalysisOptions::top_wall_radii).
      to.box = s.box;
      to.box->hi[2] = lowered;
      r.tessellation_z_hi = lowered;
    }
    // Streamed, tiles come from every tessellation worker at once and each computes its own
    // omega_s; whole, the one tile uses every thread.
    voronoi::OmegaSOptions oo = opt.structure.omega;
    oo.threads = opt.whole_box || opt.keep_tessellation ? opt.threads : 1;
    if (opt.what.omega_s) omega.emplace(s.size(), oo);
    std::shared_ptr<FaceSpool> spool;
    if (opt.neighbours_table) spool = std::make_shared<FaceSpool>(s.size());
    auto consume = [&](voronoi::TessellationTile& tile) {
      const auto t1 = std::chrono::steady_clock::now();
      if (omega) omega->add(s, tile.cells, tile.particle, r.region.inside);
      const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
      omega_seconds.fetch_add(dt);
      if (spool) spool->append(tile);
    };
    const auto t0 = std::chrono::steady_clock::now();
    if (opt.whole_box || opt.keep_tessellation) {
      voronoi::TessellationTile whole;
      whole.cells = voronoi::tessellate(s, to);
      r.tessellation_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      r.cells = records_of(whole.cells);
      whole.particle.resize(s.size());
      for (std::size_t i = 0; i < s.size(); ++i) whole.particle[i] = std::uint32_t(i);
      consume(whole);
      if (opt.keep_tessellation) r.tessellation = std::make_shared<voronoi::Tessellation>(std::move(whole.cells));
    } else {
      r.cells = voronoi::tessellate_tiles(s, to, consume);
      // Wall time of the stream less the omega_s work done inside it (CPU seconds of the
      // workers when they ran in parallel: an estimate).
      r.tessellation_seconds = std::max(
          0.0, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() -
                   omega_seconds.load() / std::max(1, opt.threads));
    }
    r.faces = std::move(spool);
    r.has_cells = true;
    r.cell_stats = voronoi::cell_statistics(s, r.cells, r.region);
    r.warnings.insert(r.warnings.end(), r.cell_stats.warnings.begin(), r.cell_stats.warnings.end());
  }
  const bool forces = opt.what.forces && (s.has_contacts || opt.what.forces_explicit);
  if (opt.what.contacts || forces || opt.what.omega_s) {
    structure::StructureOptions so = opt.structure;
    so.contacts = opt.what.contacts;
    so.force_balance = forces;
    so.omega_s = false;  // accumulated over the tiles above
    so.omega.threads = opt.threads;
    r.structure = structure::analyze_structure(s, r.region.inside, nullptr, so);
    if (omega) {
      const auto t1 = std::chrono::steady_clock::now();
      voronoi::OmegaSDistribution d = omega->finish();
      const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
      structure::set_omega_s(r.structure, std::move(d), omega_seconds.load() + dt);
    }
    r.has_structure = true;
    r.warnings.insert(r.warnings.end(), r.structure.warnings.begin(), r.structure.warnings.end());
  }
  if (opt.what.order) {
    const auto t0 = std::chrono::steady_clock::now();
    r.order = contacts::bond_order(s, r.region.inside, opt.order);
    r.order_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.has_order = true;
  }
  return r;
}

std::vector<std::string> results_row(const Snapshot& s, const FrameResult& r) {
  structure::ResultsRowInput in;
  in.file = r.file;
  in.frame = r.frame;
  in.n_region = r.region.count;
  in.phi = r.phi_region;
  if (r.has_cells && r.cell_stats.n_cells > 0) {
    in.phi_cells = r.cell_stats.phi_cells;
    in.omega = r.cell_stats.omega;
  }
  return structure::results_row(s, in, r.structure);
}

namespace {
std::string num(double v) { return format_exact(v); }  // "inf" for unbounded cells
/// Where the radii came from: the dump reader says so in the metadata; otherwise they are
/// the snapshot's own (an H5MD radius array, a DEM snapshot in memory).
std::string radius_source(const Snapshot& s) {
  auto it = s.metadata.find("radius_source");
  return it != s.metadata.end() ? it->second : std::string("the snapshot's radius array");
}
std::string num(std::size_t v) { return std::to_string(v); }
std::string short_num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
std::string cell_flags_text(std::uint8_t f) {
  std::string s;
  auto add = [&](const char* w) { s += s.empty() ? w : std::string("|") + w; };
  if (f & voronoi::kCellEmpty) add("empty");
  if (f & voronoi::kCellClipped) add("clipped");
  if (f & voronoi::kCellUnbounded) add("unbounded");
  if (f & voronoi::kCellCentreOutside) add("centre_outside");
  return s.empty() ? "ok" : s;
}
}  // namespace

std::vector<SummaryField> summary_fields(const Snapshot& s, const FrameResult& r) {
  std::vector<SummaryField> f;
  auto text = [&](const std::string& n, const std::string& v) { f.push_back({n, v, false, ""}); };
  auto number = [&](const std::string& n, const std::string& v, const std::string& unit = "") {
    f.push_back({n, v, true, unit});
  };
  text("file", r.file);
  number("frame", std::to_string(r.frame));
  number("step", std::to_string(s.step));
  number("time", num(s.time), "s");
  for (const char* key : {"Ad", "mu_f", "w", "r_p", "rho_p", "U0", "seed"}) {
    auto it = s.metadata.find(key);
    // Absent keys are empty cells in CSV and null in JSON; seed and numbers stay numbers.
    bool numeric = true;
    if (it != s.metadata.end()) {
      try {
        s.meta_double(key);
      } catch (const InputError&) {
        numeric = false;
      }
    }
    f.push_back({key, it == s.metadata.end() ? "" : it->second, numeric, ""});
  }
  text("radius_source", radius_source(s));
  number("N_total", num(s.size()));
  number("N", num(r.region.count));
  number("z_lo", num(r.region.z_lo), "length");
  number("z_hi", num(r.region.z_hi), "length");
  number("z_top_min", num(r.region.top_min), "length");
  number("z_top_mean", num(r.region.top_mean), "length");
  number("region_volume", num(r.region.volume), "length^3");
  const auto& c = r.cell_stats;
  number("phi", num(r.phi_region));
  if (r.has_cells) {
    number("phi_cells", num(c.phi_cells));
    number("omega", num(c.omega));
    number("mean_W", num(c.mean_volume), "length^3");
    number("std_W", num(c.std_volume), "length^3");
    number("mean_faces", num(c.mean_faces));
    number("n_cells", num(c.n_cells));
    number("n_empty", num(c.n_empty));
    number("n_clipped", num(c.n_clipped));
    number("n_unbounded", num(c.n_unbounded));
    number("n_centre_outside", num(c.n_centre_outside));
    number("tessellation_z_hi", num(r.tessellation_z_hi), "length");
    number("volume_sum_error", num(r.cells.volume_sum_error));
    number("tessellation_seconds", num(r.tessellation_seconds), "s");
    number("n_tiles", num(r.cells.n_tiles));
  }
  if (r.has_structure && r.structure.has_contacts) {
    const auto& z = r.structure.z;
    number("Z", num(z.Z));
    number("Z_err", num(z.Z_err));
    text("Z_criterion", r.structure.network.criterion_text());
    number("n_Z0", num(z.n0));
    number("n_Z1", num(z.n1));
    number("n_Z2", num(z.n2));
    number("n_rattlers", num(z.n_rattlers_region));
  }
  if (r.has_structure && r.structure.has_force_balance && r.structure.balance.has_forces) {
    const auto& b = r.structure.balance;
    number("N_n", num(b.N_n));
    number("N_t", num(b.N_t));
    number("N_T", num(b.N_T));
    number("E_f", num(b.E_f));
    number("E_t", num(b.E_t));
    number("isostaticity", num(b.isostaticity));
    if (b.sliding_known) number("f_sliding", num(b.frac_sliding));
    if (b.rolling_known) number("f_rolling", num(b.frac_rolling));
    if (b.twisting_known) number("f_twisting", num(b.frac_twisting));
    number("f1", num(b.f1));
    number("f2", num(b.f2));
    number("g", num(b.g));
    number("Z_predicted", num(b.Z_predicted));
    text("threshold_source", b.threshold_source);
    text("threshold_limits", b.limits);
  }
  if (r.has_structure && r.structure.has_omega_s) {
    const auto& d = r.structure.omega_s;
    text("omega_s_method", d.method);
    number("omega_s_mean", num(d.mean));
    number("omega_s_mean_err", num(d.mean_err));
    number("omega_s_cells", num(d.mean_cell_omega));
    number("omega_s_particles", num(d.n_used));
    number("omega_s_seconds", num(r.structure.omega_s_seconds), "s");
  }
  if (r.has_order) {
    number("q6_mean", num(r.order.q6_mean));
    number("crystalline_fraction", num(r.order.crystalline_fraction));
    number("order_particles", num(static_cast<std::size_t>(r.order.n_used)));
    number("order_seconds", num(r.order_seconds), "s");
  }
  number("n_warnings", num(r.warnings.size()));
  return f;
}

std::string summary_text(const Snapshot& s, const FrameResult& r) {
  std::ostringstream o;
  o << "snapshot   " << r.file << " frame " << r.frame << " (step " << s.step << ")\n";
  o << "box        [" << short_num(s.box.lo[0]) << ", " << short_num(s.box.hi[0]) << ") x ["
    << short_num(s.box.lo[1]) << ", " << short_num(s.box.hi[1]) << ") x [" << short_num(s.box.lo[2])
    << ", " << short_num(s.box.hi[2]) << "), boundaries " << s.box.boundary_string() << "\n";
  o << "region     " << r.region.description << ", volume " << short_num(r.region.volume) << "\n";
  o << "N          " << r.region.count << " in region of " << s.size() << "\n";
  o << "radii      from " << radius_source(s) << "\n";
  o << "phi        " << short_num(r.phi_region) << "   (N V_g / region volume)\n";
  if (r.has_cells) {
    const auto& c = r.cell_stats;
    o << "phi_cells  " << short_num(c.phi_cells) << "   (V_g / mean W over " << c.n_cells << " cells)\n";
    o << "omega      " << short_num(c.omega) << "   ((W_mean - V_g)/V_g)\n";
    o << "W          mean " << short_num(c.mean_volume) << ", std " << short_num(c.std_volume) << "\n";
    o << "faces      mean " << short_num(c.mean_faces) << "\n";
    o << "cells      " << c.n_empty << " empty, " << c.n_clipped << " clipped, " << c.n_unbounded
      << " unbounded, " << c.n_centre_outside << " centre outside (in region)\n";
    if (r.tessellation_z_hi != s.box.hi[2])
      o << "cells box  upper z wall lowered to " << short_num(r.tessellation_z_hi) << " (snapshot: "
        << short_num(s.box.hi[2]) << "; --top-wall): only cells flagged clipped/unbounded change\n";
    if (r.cells.volume_sum_error >= 0)
      o << "check      |sum W - box volume| / box volume = " << short_num(r.cells.volume_sum_error) << "\n";
    o << "time       tessellation " << short_num(r.tessellation_seconds) << " s ("
      << r.cells.n_tiles << (r.cells.n_tiles == 1 ? " tile" : " tiles") << ")\n";
  }
  if (r.has_structure) o << structure::structure_summary_text(r.structure);
  if (r.has_order)
    o << "order      q6 mean " << short_num(r.order.q6_mean) << ", crystalline "
      << short_num(r.order.crystalline_fraction) << " of " << r.order.n_used
      << " particles (neighbours within " << short_num(r.order.options.cutoff)
      << " (R_i + R_j); crystalline: >= " << r.order.options.solid_bonds
      << " bonds with q6(i).q6(j)* > " << short_num(r.order.options.solid_bond) << ")\n";
  for (const auto& w : r.warnings) o << "warning    " << w << "\n";
  return o.str();
}

std::vector<io::ExtraColumn> per_particle_columns(const Snapshot& s, const FrameResult& r) {
  const std::size_t n = s.size();
  std::vector<io::ExtraColumn> cols;
  io::ExtraColumn in_region{"in_region", std::vector<double>(n)};
  for (std::size_t k = 0; k < n; ++k) in_region.values[k] = r.region.inside[k] ? 1 : 0;
  cols.push_back(std::move(in_region));
  if (r.has_cells) {
    io::ExtraColumn vol{"cell_volume", std::vector<double>(n)}, phi{"local_phi", std::vector<double>(n)},
        om{"omega", std::vector<double>(n)}, faces{"faces", std::vector<double>(n)},
        flags{"cell_flags", std::vector<double>(n)};
    for (std::size_t k = 0; k < n; ++k) {
      const double vp = 4.0 / 3.0 * std::numbers::pi * std::pow(s.radius[k], 3);
      const double w = r.cells.volume[k];
      vol.values[k] = w;
      // Empty cells: local phi undefined -> 0 by convention with flag "empty"; unbounded -> 0 too.
      phi.values[k] = (w > 0 && std::isfinite(w)) ? vp / w : 0;
      om.values[k] = std::isfinite(w) ? w / vp - 1 : std::numeric_limits<double>::infinity();
      faces.values[k] = r.cells.n_faces[k];
      flags.values[k] = r.cells.status[k];
    }
    for (auto* c : {&vol, &phi, &om, &faces, &flags}) cols.push_back(std::move(*c));
  }
  if (r.has_structure) {
    auto more = structure::structure_columns(s, r.structure);
    for (auto& c : more) cols.push_back(std::move(c));
  }
  if (r.has_order) {
    io::ExtraColumn q6{"q6", r.order.q6}, xt{"crystalline", std::vector<double>(n)};
    for (std::size_t k = 0; k < n; ++k) xt.values[k] = r.order.crystalline[k];
    cols.push_back(std::move(q6));
    cols.push_back(std::move(xt));
  }
  return cols;
}

void write_per_particle(const std::string& path, std::string format, const Snapshot& s,
                        const FrameResult& r, const std::vector<std::string>& header_comments,
                        bool overwrite) {
  if (format.empty()) {
    auto ends = [&](const char* suf) {
      const std::string x(suf);
      return path.size() >= x.size() && path.compare(path.size() - x.size(), x.size(), x) == 0;
    };
    if (ends(".csv")) format = "csv";
    else if (ends(".h5") || ends(".h5md") || ends(".hdf5")) format = "h5";
    else if (ends(".dump") || ends(".lammpstrj")) format = "dump";
    else
      throw InputError("--output " + path +
                       ": cannot tell the format from the extension (.csv, .h5, .h5md, .dump, "
                       ".lammpstrj); pass --format csv|h5|dump");
  }
  auto cols = per_particle_columns(s, r);
  if (format == "h5") {
    io::write_h5md(path, s, cols, overwrite);
  } else if (format == "dump") {
    io::write_lammps_dump(path, s, cols, overwrite);
  } else if (format == "csv") {
    std::vector<std::string> names = {"id", "type", "x", "y", "z", "radius"};
    for (const auto& c : cols) names.push_back(c.name);
    // Row by row: a table of strings of 1e7 particles would not fit in memory.
    io::CsvWriter out(path, names, header_comments, overwrite);
    std::vector<std::string> row;
    for (std::size_t k = 0; k < s.size(); ++k) {
      row.clear();
      row.push_back(std::to_string(s.id[k]));
      row.push_back(s.type.empty() ? "1" : std::to_string(s.type[k]));
      for (int a = 0; a < 3; ++a) row.push_back(num(s.position[k][a]));
      row.push_back(num(s.radius[k]));
      for (const auto& c : cols) {
        if (c.name == "cell_flags") row.push_back(cell_flags_text(static_cast<std::uint8_t>(c.values[k])));
        else row.push_back(num(c.values[k]));
      }
      out.row(row);
    }
    out.commit();
  } else {
    throw InputError("--format: unknown format '" + format + "' (expected csv, h5 or dump)");
  }
}

void write_neighbours(const std::string& path, const Snapshot& s, const FrameResult& r,
                      const std::vector<std::string>& header_comments, bool overwrite) {
  if (!r.has_cells || !r.faces)
    throw InternalError("write_neighbours without a per-face table (AnalysisOptions::neighbours_table)");
  io::CsvWriter out(path, {"id_i", "id_j", "area", "h_ij", "nx", "ny", "nz"}, header_comments, overwrite);
  std::vector<std::string> row;
  r.faces->for_each(r.cells.n_faces, [&](std::size_t k, const voronoi::Face& face) {
    std::string other;
    if (face.neighbour >= 0) {
      other = std::to_string(s.id[face.neighbour]);
    } else {
      // Wall code kWallFace - (2 axis + side): name it for the reader.
      const long code = static_cast<long>(voronoi::kWallFace - face.neighbour);
      static const char* kWall[6] = {"wall_xlo", "wall_xhi", "wall_ylo", "wall_yhi", "wall_zlo", "wall_zhi"};
      other = (code >= 0 && code < 6) ? kWall[code] : "wall";
    }
    row = {std::to_string(s.id[k]), other, num(face.area), num(face.distance),
           num(face.normal[0]), num(face.normal[1]), num(face.normal[2])};
    out.row(row);
  });
  out.commit();
}

namespace {
/// A summary value as JSON: numbers as numbers (integers stay integers), an absent or
/// non-finite number as null (tools/README.md, rule 5), text as a string.
Json json_value(const SummaryField& f) {
  if (!f.is_number) return f.text;
  if (f.text.empty()) return nullptr;
  const char* b = f.text.data();
  const char* e = b + f.text.size();
  long long i = 0;
  if (auto r = std::from_chars(b, e, i); r.ec == std::errc() && r.ptr == e) return i;
  double v = 0;
  if (auto r = std::from_chars(b, e, v); r.ec == std::errc() && r.ptr == e) return json_number(v);
  return nullptr;  // "inf", "nan": JSON has no such numbers
}
}  // namespace

Json summary_json(const std::vector<std::vector<SummaryField>>& rows) {
  auto obj = [](const std::vector<SummaryField>& row) {
    Json o = Json::object();
    for (const auto& f : row) o[f.name] = json_value(f);
    return o;
  };
  if (rows.size() == 1) return obj(rows[0]);
  Json a = Json::array();
  for (const auto& row : rows) a.push_back(obj(row));
  return a;
}

void write_summaries(const std::string& path, const std::vector<std::vector<SummaryField>>& rows,
                     const std::vector<std::string>& header_comments, bool overwrite) {
  if (rows.empty()) throw InternalError("write_summaries with no rows");
  // Frames may differ in what they have (forces in one, not in another): the columns
  // are the union in order of first appearance, missing values left empty.
  std::vector<std::string> names;
  for (const auto& row : rows)
    for (const auto& fld : row)
      if (std::find(names.begin(), names.end(), fld.name) == names.end()) names.push_back(fld.name);
  std::vector<std::vector<std::string>> table;
  for (const auto& row : rows) {
    std::vector<std::string> t(names.size());
    for (const auto& fld : row)
      t[std::find(names.begin(), names.end(), fld.name) - names.begin()] = fld.text;
    table.push_back(std::move(t));
  }
  io::write_csv(path, names, table, header_comments, overwrite);
}

}  // namespace pack::analysis

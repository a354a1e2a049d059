#include "analysis/height_profile.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/errors.h"
#include "core/format.h"
#include "io/csv.h"

namespace pack::analysis {

std::vector<ProfileSlab> height_profile(const Snapshot& s, const FrameResult& r, const AnalysisOptions& opt,
                                        double slab_radii) {
  if (!(slab_radii > 0) || !std::isfinite(slab_radii))
    throw InputError("--profile-slab must be a positive number of mean radii, got " + format_cell(slab_radii));
  const std::size_t n = s.size();
  if (n == 0) throw InputError("height profile of a snapshot without particles");
  double r_sum = 0, z_max = -INFINITY;
  for (std::size_t k = 0; k < n; ++k) {
    r_sum += s.radius[k];
    z_max = std::max(z_max, s.position[k][2]);
  }
  const double width = slab_radii * r_sum / static_cast<double>(n);
  const double z0 = s.box.lo[2];
  const double span = std::floor((z_max - z0) / width) + 1;  // the highest centre's slab included
  if (!(span <= static_cast<double>(kMaxProfileSlabs)))
    throw InputError("--profile-slab " + format_cell(slab_radii) + " mean radii cuts the " +
                     format_cell((z_max - z0) / (r_sum / n)) + " mean radii below the highest centre into " +
                     format_cell(span) + " slabs, more than " + std::to_string(kMaxProfileSlabs) +
                     "; give a wider slab");
  std::size_t ns = static_cast<std::size_t>(span);
  if (z_max >= z0 + static_cast<double>(ns) * width) ++ns;  // round-off: the highest centre gets a slab
  const double area = (s.box.hi[0] - s.box.lo[0]) * (s.box.hi[1] - s.box.lo[1]);

  std::vector<ProfileSlab> slabs(ns);
  for (std::size_t g = 0; g < ns; ++g) {
    slabs[g].z_lo = z0 + static_cast<double>(g) * width;
    slabs[g].z_hi = z0 + static_cast<double>(g + 1) * width;
    slabs[g].z_mid_radii = (static_cast<double>(g) + 0.5) * slab_radii;
  }
  std::vector<int> group(n);
  std::vector<double> vp(ns, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const double z = s.position[k][2];
    const double at = std::max(0.0, (z - z0) / width);  // >= 0: centres are in the box
    std::size_t g = std::min(ns - 1, static_cast<std::size_t>(at));
    // The stated bounds decide, not the division's round-off: z_lo <= z < z_hi.
    while (g + 1 < ns && z >= slabs[g + 1].z_lo) ++g;
    while (g > 0 && z < slabs[g].z_lo) --g;
    group[k] = static_cast<int>(g);
    ++slabs[g].n;
    if (r.region.inside[k]) ++slabs[g].n_region;
    vp[g] += s.radius[k] * s.radius[k] * s.radius[k];  // phi as analyze() sums it
  }
  std::vector<double> volumes(ns);
  for (std::size_t g = 0; g < ns; ++g) volumes[g] = area * (slabs[g].z_hi - slabs[g].z_lo);
  for (std::size_t g = 0; g < ns; ++g) slabs[g].phi = 4.0 / 3.0 * std::numbers::pi * vp[g] / volumes[g];
  if (r.has_cells) {
    auto cells = voronoi::cell_statistics_by_group(s, r.cells, group, volumes);
    for (std::size_t g = 0; g < ns; ++g) {
      slabs[g].has_cells = true;
      slabs[g].cells = std::move(cells[g]);
    }
  }
  if (r.has_structure && r.structure.has_contacts) {
    contacts::CoordinationOptions co;
    co.rattlers = opt.structure.rattlers;
    co.count_wall_contacts = opt.structure.count_wall_contacts;
    auto z = contacts::coordination_by_group(r.structure.network, co, group, ns);
    for (std::size_t g = 0; g < ns; ++g) {
      slabs[g].has_contacts = true;
      slabs[g].z = std::move(z[g]);
    }
  }
  if (r.has_order) {
    const auto m = contacts::order_means_by_group(r.order, group, ns);
    for (std::size_t g = 0; g < ns; ++g) {
      slabs[g].has_order = true;
      slabs[g].order = m[g];
    }
  }
  return slabs;
}

void write_profile(const std::string& path, const std::vector<ProfileSlab>& slabs,
                   const std::vector<std::string>& header_comments, bool overwrite) {
  const auto num = [](double v) { return format_cell(v); };
  const auto count = [](std::size_t v) { return std::to_string(v); };
  std::vector<std::string> header = header_comments;
  header.push_back("slabs of centre height z_lo <= z < z_hi; empty field = not computed or no particle");
  io::CsvWriter out(path,
                    {"z_lo", "z_hi", "z_mid_radii", "n", "n_region", "phi", "phi_cells", "omega", "n_cells",
                     "n_unbounded", "n_clipped", "Z", "Z_err", "n_Z", "q6_mean", "crystalline_fraction"},
                    header, overwrite);
  for (const ProfileSlab& p : slabs) {
    std::vector<std::string> row = {num(p.z_lo), num(p.z_hi), num(p.z_mid_radii),
                                    count(p.n), count(p.n_region), num(p.phi)};
    const bool cells = p.has_cells && p.cells.n_cells > 0;
    row.push_back(cells ? num(p.cells.phi_cells) : "");
    row.push_back(cells ? num(p.cells.omega) : "");
    row.push_back(p.has_cells ? count(p.cells.n_cells) : "");
    row.push_back(p.has_cells ? count(p.cells.n_unbounded) : "");
    row.push_back(p.has_cells ? count(p.cells.n_clipped) : "");
    const bool z = p.has_contacts && p.z.n_counted > 0;
    row.push_back(z ? num(p.z.Z) : "");
    row.push_back(z ? num(p.z.Z_err) : "");
    row.push_back(p.has_contacts ? count(p.z.n_counted) : "");
    const bool o = p.has_order && p.order.n_used > 0;
    row.push_back(o ? num(p.order.q6_mean) : "");
    row.push_back(o ? num(p.order.crystalline_fraction) : "");
    out.row(row);
  }
  out.commit();
}

}  // namespace pack::analysis

#include "voronoi/cell_statistics.h"

#include <cmath>
#include <numbers>

#include "core/errors.h"

namespace pack::voronoi {

namespace {

/// One pass for both kinds of input: `cells` gives volume(k), status(k), faces(k);
/// group(k) is the group of particle k in [0, volumes.size()) or -1, volumes[g] the volume
/// of group g's region (for phi_region).
template <class Cells, class Group>
std::vector<CellStatistics> statistics(const Snapshot& s, const Cells& t, Group group,
                                       const std::vector<double>& volumes) {
  const std::size_t ng = volumes.size();
  std::vector<CellStatistics> out(ng);
  std::vector<double> vp_region(ng, 0), vp_cells(ng, 0), w_sum(ng, 0), faces(ng, 0);
  for (std::size_t k = 0; k < s.size(); ++k) {
    const int g = group(k);
    if (g < 0) continue;
    CellStatistics& st = out[g];
    ++st.n_region;
    const double vp = 4.0 / 3.0 * std::numbers::pi * std::pow(s.radius[k], 3);
    vp_region[g] += vp;
    const std::uint8_t f = t.status(k);
    if (f & kCellCentreOutside) ++st.n_centre_outside;
    if (f & kCellUnbounded) {
      ++st.n_unbounded;
      continue;
    }
    if (f & kCellEmpty) ++st.n_empty;
    if (f & kCellClipped) ++st.n_clipped;
    ++st.n_cells;
    vp_cells[g] += vp;
    w_sum[g] += t.volume(k);
    faces[g] += t.faces(k);
  }
  for (std::size_t g = 0; g < ng; ++g) {
    CellStatistics& st = out[g];
    st.region_volume = volumes[g];
    st.phi_region = vp_region[g] / volumes[g];
    if (st.n_cells > 0) {
      st.mean_volume = w_sum[g] / static_cast<double>(st.n_cells);
      st.mean_faces = faces[g] / static_cast<double>(st.n_cells);
      st.phi_cells = vp_cells[g] / w_sum[g];
      st.omega = w_sum[g] / vp_cells[g] - 1;
    }
  }
  // Two passes: sum(W^2) - n mean^2 cancels catastrophically for near-equal cells
  // (a lattice would show a spread of 1e-8 instead of 1e-16).
  std::vector<double> sq(ng, 0);
  for (std::size_t k = 0; k < s.size(); ++k) {
    const int g = group(k);
    if (g < 0 || (t.status(k) & kCellUnbounded)) continue;
    const double d = t.volume(k) - out[g].mean_volume;
    sq[g] += d * d;
  }
  for (std::size_t g = 0; g < ng; ++g) {
    CellStatistics& st = out[g];
    st.std_volume = st.n_cells > 1 ? std::sqrt(sq[g] / (static_cast<double>(st.n_cells) - 1)) : 0;
    auto warn = [&](std::size_t n, const char* what) {
      if (n) st.warnings.push_back(std::to_string(n) + what);
    };
    warn(st.n_unbounded, " cells in the region are unbounded along an open axis and were left out "
                         "of the cell averages (use --bulk or --region to exclude the surface)");
    warn(st.n_clipped, " cells in the region were clipped at an open box wall; their volumes "
                       "depend on the box (use --bulk or --region to exclude them)");
    warn(st.n_empty, " particles in the region have an empty power cell (hidden by larger "
                     "neighbours); counted with volume 0");
    warn(st.n_centre_outside, " particles in the region lie outside their own power cell");
  }
  return out;
}

template <class Cells>
CellStatistics region_statistics(const Snapshot& s, const Cells& t, const Region& r) {
  return std::move(statistics(s, t, [&](std::size_t k) { return r.inside[k] ? 0 : -1; },
                              std::vector<double>{r.volume})[0]);
}

struct RecordsView {
  const CellRecords& c;
  double volume(std::size_t k) const { return c.volume[k]; }
  std::uint8_t status(std::size_t k) const { return c.status[k]; }
  std::uint32_t faces(std::size_t k) const { return c.n_faces[k]; }
};
struct TessellationView {
  const Tessellation& c;
  double volume(std::size_t k) const { return c.volume[k]; }
  std::uint8_t status(std::size_t k) const { return c.status[k]; }
  std::uint32_t faces(std::size_t k) const { return c.n_faces(k); }
};

}  // namespace

CellStatistics cell_statistics(const Snapshot& s, const CellRecords& t, const Region& r) {
  return region_statistics(s, RecordsView{t}, r);
}

CellStatistics cell_statistics(const Snapshot& s, const Tessellation& t, const Region& r) {
  return region_statistics(s, TessellationView{t}, r);
}

std::vector<CellStatistics> cell_statistics_by_group(const Snapshot& s, const CellRecords& t,
                                                     const std::vector<int>& group,
                                                     const std::vector<double>& volumes) {
  if (group.size() != s.size())
    throw InputError("group labels have " + std::to_string(group.size()) +
                     " entries, expected one per particle (" + std::to_string(s.size()) + ")");
  const int ng = static_cast<int>(volumes.size());
  return statistics(s, RecordsView{t}, [&](std::size_t k) { return group[k] < ng ? group[k] : -1; }, volumes);
}

}  // namespace pack::voronoi

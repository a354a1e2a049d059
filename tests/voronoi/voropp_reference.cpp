#include "voropp_reference.h"

#include <voro++.hh>

namespace pack::voronoi::testutil {

namespace {
template <class Container, class Cell>
void collect(Container& con, VoroppCells& out, bool want_faces) {
  voro::c_loop_all_periodic vl(con);
  Cell c;
  if (vl.start()) do {
      if (con.compute_cell(c, vl)) {
        const int id = vl.pid();
        out.volume[id] = c.volume();
        out.computed[id] = 1;
        if (want_faces) {
          c.neighbors(out.neighbours[id]);
          c.face_areas(out.face_areas[id]);
        }
      }
    } while (vl.inc());
}
}  // namespace

VoroppCells voropp_periodic(const Snapshot& s, bool poly, bool want_faces) {
  const std::size_t n = s.size();
  const double bx = s.box.length(0), by = s.box.length(1), bz = s.box.length(2);
  // voro++ advises ~5 particles per computational block.
  const double per = std::cbrt(s.box.volume() / (double(n) / 5.0));
  auto blocks = [&](double L) { return std::max(1, int(L / per)); };
  VoroppCells out;
  out.volume.assign(n, 0.0);
  out.computed.assign(n, 0);
  if (want_faces) {
    out.neighbours.resize(n);
    out.face_areas.resize(n);
  }
  auto rel = [&](std::size_t i, int a) {
    double x = s.position[i][a] - s.box.lo[a];
    const double L = s.box.length(a);
    x -= L * std::floor(x / L);
    return x >= L ? 0.0 : x;
  };
  if (poly) {
    voro::container_periodic_poly con(bx, 0, by, 0, 0, bz, blocks(bx), blocks(by), blocks(bz), 8);
    for (std::size_t i = 0; i < n; ++i) con.put(int(i), rel(i, 0), rel(i, 1), rel(i, 2), s.radius[i]);
    if (want_faces)
      collect<voro::container_periodic_poly, voro::voronoicell_neighbor>(con, out, true);
    else
      collect<voro::container_periodic_poly, voro::voronoicell>(con, out, false);
  } else {
    voro::container_periodic con(bx, 0, by, 0, 0, bz, blocks(bx), blocks(by), blocks(bz), 8);
    for (std::size_t i = 0; i < n; ++i) con.put(int(i), rel(i, 0), rel(i, 1), rel(i, 2));
    if (want_faces)
      collect<voro::container_periodic, voro::voronoicell_neighbor>(con, out, true);
    else
      collect<voro::container_periodic, voro::voronoicell>(con, out, false);
  }
  return out;
}

}  // namespace pack::voronoi::testutil

// Test inputs for the tessellation tests and benchmark: lattices, random packings, and
// the voro++ library as an independent reference (radical cells, container_periodic_poly).
#pragma once
#include <algorithm>
#include <cmath>
#include <functional>
#include <cstdint>
#include <random>
#include <vector>

#include "core/snapshot.h"

namespace pack::voronoi::testutil {

inline Snapshot make_snapshot(const std::vector<Vec3>& pos, const std::vector<double>& rad,
                              const Box& box) {
  Snapshot s;
  s.position = pos;
  s.radius = rad;
  s.box = box;
  s.id.resize(pos.size());
  for (std::size_t i = 0; i < pos.size(); ++i) s.id[i] = std::int64_t(i + 1);
  s.source = "test";
  return s;
}

/// Lattice with a basis in an orthorhombic unit cell (a, b, c), n copies per axis,
/// radius 0.5 (spheres in contact for the unit cells below).
inline Snapshot lattice(const std::vector<Vec3>& basis, const Vec3& cell, int nx, int ny, int nz) {
  std::vector<Vec3> pos;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const Vec3& b : basis)
          pos.push_back(Vec3((i + b[0]) * cell[0], (j + b[1]) * cell[1], (k + b[2]) * cell[2]));
  Box box;
  box.lo = {0, 0, 0};
  box.hi = {nx * cell[0], ny * cell[1], nz * cell[2]};
  return make_snapshot(pos, std::vector<double>(pos.size(), 0.5), box);
}

inline Snapshot sc(int n) { return lattice({{0, 0, 0}}, Vec3(1, 1, 1), n, n, n); }
inline Snapshot bcc(int n) {
  const double a = 2 / std::sqrt(3.0);  // body diagonal a sqrt(3) = 2 diameters... contact: a sqrt(3)/2 = 1
  return lattice({{0, 0, 0}, {0.5, 0.5, 0.5}}, Vec3(a, a, a), n, n, n);
}
inline Snapshot fcc(int n) {
  const double a = std::sqrt(2.0);  // face diagonal a sqrt(2) = 2: nearest distance 1
  return lattice({{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}}, Vec3(a, a, a), n, n, n);
}
/// HCP in its orthorhombic cell a x a sqrt(3) x c, c = a sqrt(8/3), 4 atoms, a = 1.
inline Snapshot hcp(int nx, int ny, int nz) {
  const double a = 1, b = std::sqrt(3.0), c = std::sqrt(8.0 / 3.0);
  return lattice({{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 1.0 / 6, 0.5}, {0, 2.0 / 3, 0.5}}, Vec3(a, b, c),
                 nx, ny, nz);
}

/// Random sequential addition of non-overlapping spheres, radii uniform in [rmin, rmax],
/// in a periodic cube sized for packing fraction phi (reached if RSA allows: phi <~ 0.35).
inline Snapshot rsa(std::size_t n, double rmin, double rmax, double phi, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<double> rad(n);
  double vol = 0;
  for (auto& r : rad) {
    r = rmin + (rmax - rmin) * U(rng);
    vol += 4.0 / 3.0 * M_PI * r * r * r;
  }
  // Largest first: placing big spheres late makes RSA jam below phi (measured: 1e5 spheres
  // took 25x longer than 1e4 in random order); the output order is shuffled afterwards.
  std::sort(rad.begin(), rad.end(), std::greater<double>());
  const double L = std::cbrt(vol / phi);
  const int nc = std::max(1, int(L / (2 * rmax)));
  const double w = L / nc;
  std::vector<std::vector<std::uint32_t>> grid(std::size_t(nc) * nc * nc);
  std::vector<Vec3> pos;
  pos.reserve(n);
  auto cell = [&](int i, int j, int k) -> std::vector<std::uint32_t>& {
    i = ((i % nc) + nc) % nc, j = ((j % nc) + nc) % nc, k = ((k % nc) + nc) % nc;
    return grid[(std::size_t(k) * nc + j) * nc + i];
  };
  for (std::size_t p = 0; p < n;) {
    Vec3 x(L * U(rng), L * U(rng), L * U(rng));
    const int ci = int(x[0] / w), cj = int(x[1] / w), ck = int(x[2] / w);
    bool ok = true;
    for (int di = -1; di <= 1 && ok; ++di)
      for (int dj = -1; dj <= 1 && ok; ++dj)
        for (int dk = -1; dk <= 1 && ok; ++dk)
          for (std::uint32_t q : cell(ci + di, cj + dj, ck + dk)) {
            Vec3 d = pos[q] - x;
            for (int a = 0; a < 3; ++a) {  // minimum image (cheaper than round())
              if (d[a] > 0.5 * L) d[a] -= L;
              else if (d[a] < -0.5 * L) d[a] += L;
            }
            const double sum = rad[p] + rad[q];
            if (d.squaredNorm() < sum * sum) {
              ok = false;
              break;
            }
          }
    if (!ok) continue;
    cell(ci, cj, ck).push_back(std::uint32_t(p));
    pos.push_back(x);
    ++p;
  }
  std::vector<std::size_t> perm(n);
  for (std::size_t i = 0; i < n; ++i) perm[i] = i;
  std::shuffle(perm.begin(), perm.end(), rng);
  std::vector<Vec3> pos2(n);
  std::vector<double> rad2(n);
  for (std::size_t i = 0; i < n; ++i) {
    pos2[i] = pos[perm[i]];
    rad2[i] = rad[perm[i]];
  }
  pos.swap(pos2);
  rad.swap(rad2);
  Box box;
  box.lo = {0, 0, 0};
  box.hi = {L, L, L};
  return make_snapshot(pos, rad, box);
}

/// Uniform random (overlapping) centres, radii uniform in [rmin, rmax], cube of side L.
inline Snapshot random_overlapping(std::size_t n, double rmin, double rmax, double L,
                                   std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<Vec3> pos(n);
  std::vector<double> rad(n);
  for (std::size_t i = 0; i < n; ++i) {
    pos[i] = Vec3(L * U(rng), L * U(rng), L * U(rng));
    rad[i] = rmin + (rmax - rmin) * U(rng);
  }
  Box box;
  box.lo = {0, 0, 0};
  box.hi = {L, L, L};
  return make_snapshot(pos, rad, box);
}

}  // namespace pack::voronoi::testutil

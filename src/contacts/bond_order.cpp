#include "contacts/bond_order.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "contacts/neighbour_grid.h"
#include "core/errors.h"

namespace pack::contacts {

void spherical_harmonics_6(const Vec3& u, std::complex<double>* out) {
  // std::sph_legendre(l, m, theta) is Y_lm(theta, 0) for m >= 0, phase included;
  // Y_l,-m = (-1)^m conj(Y_lm).
  const double theta = std::acos(std::clamp(u[2], -1.0, 1.0));
  const double phi = std::atan2(u[1], u[0]);
  for (int m = 0; m <= 6; ++m) {
    const std::complex<double> y = std::sph_legendre(6, static_cast<unsigned>(m), theta) * std::polar(1.0, m * phi);
    out[6 + m] = y;
    out[6 - m] = (m % 2 ? -1.0 : 1.0) * std::conj(y);
  }
}

BondOrder bond_order(const Snapshot& s, const std::vector<char>& region, const BondOrderOptions& opt) {
  if (!(opt.cutoff > 0 && std::isfinite(opt.cutoff)))
    throw InputError("bond order: the neighbour cutoff must be a positive number of (R_i + R_j)");
  if (!(opt.solid_bond > -1 && opt.solid_bond < 1))
    throw InputError("bond order: the solid-bond threshold must lie in (-1, 1)");
  if (opt.solid_bonds < 1) throw InputError("bond order: the solid-bond count must be >= 1");
  const std::size_t n = s.position.size();
  BondOrder b;
  b.options = opt;
  b.q6.assign(n, 0.0);
  b.neighbours.assign(n, 0);
  b.solid_bonds.assign(n, 0);
  b.crystalline.assign(n, 0);
  if (n == 0) return b;
  const double r_max = *std::max_element(s.radius.begin(), s.radius.end());
  const NeighbourGrid grid(s.box, s.position, opt.cutoff * 2 * r_max);
  const std::vector<NeighbourPair> all = grid.pairs();
  std::vector<NeighbourPair> pairs;
  pairs.reserve(all.size());
  for (const auto& p : all)
    if (p.distance > 0 && p.distance < opt.cutoff * (s.radius[p.i] + s.radius[p.j])) pairs.push_back(p);
  // q_6m per particle, summed over both ends of every pair.
  std::vector<std::complex<double>> q(13 * n, 0.0);
  std::complex<double> y[13];
  for (const auto& p : pairs) {
    const Vec3 u = p.branch / p.distance;
    spherical_harmonics_6(u, y);
    // Y_6m(-u) = (-1)^6 Y_6m(u): the reversed bond adds the same harmonics to j.
    for (int m = 0; m < 13; ++m) {
      q[13 * p.i + m] += y[m];
      q[13 * p.j + m] += y[m];
    }
    ++b.neighbours[p.i];
    ++b.neighbours[p.j];
  }
  std::vector<double> norm(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (b.neighbours[i] == 0) continue;
    double s2 = 0;
    for (int m = 0; m < 13; ++m) {
      q[13 * i + m] /= static_cast<double>(b.neighbours[i]);
      s2 += std::norm(q[13 * i + m]);
    }
    norm[i] = std::sqrt(s2);
    b.q6[i] = std::sqrt(4 * std::numbers::pi / 13 * s2);
  }
  // Solid bonds: the normalised correlation of the two q_6 vectors.
  auto correlation = [&](std::size_t i, std::size_t j) {
    if (norm[i] == 0 || norm[j] == 0) return 0.0;
    double re = 0;
    for (int m = 0; m < 13; ++m) re += (q[13 * i + m] * std::conj(q[13 * j + m])).real();
    return re / (norm[i] * norm[j]);
  };
  for (const auto& p : pairs)
    if (correlation(p.i, p.j) > opt.solid_bond) {
      ++b.solid_bonds[p.i];
      ++b.solid_bonds[p.j];
    }
  for (std::size_t i = 0; i < n; ++i) b.crystalline[i] = b.solid_bonds[i] >= opt.solid_bonds ? 1 : 0;
  std::vector<int> group(n, 0);
  if (!region.empty())
    for (std::size_t i = 0; i < n; ++i) group[i] = region[i] ? 0 : -1;
  const OrderMeans m = order_means_by_group(b, group, 1)[0];
  b.q6_mean = m.q6_mean;
  b.crystalline_fraction = m.crystalline_fraction;
  b.n_used = m.n_used;
  return b;
}

std::vector<OrderMeans> order_means_by_group(const BondOrder& b, const std::vector<int>& group, std::size_t n_groups) {
  if (group.size() != b.q6.size())
    throw InputError("group labels have " + std::to_string(group.size()) +
                     " entries, expected one per particle (" + std::to_string(b.q6.size()) + ")");
  std::vector<OrderMeans> m(n_groups);
  std::vector<double> sum(n_groups, 0);
  std::vector<std::int64_t> xtal(n_groups, 0);
  for (std::size_t i = 0; i < group.size(); ++i) {
    const int g = group[i];
    if (g < 0 || static_cast<std::size_t>(g) >= n_groups) continue;
    ++m[g].n_used;
    sum[g] += b.q6[i];
    xtal[g] += b.crystalline[i];
  }
  for (std::size_t g = 0; g < n_groups; ++g)
    if (m[g].n_used > 0) {
      m[g].q6_mean = sum[g] / static_cast<double>(m[g].n_used);
      m[g].crystalline_fraction = static_cast<double>(xtal[g]) / static_cast<double>(m[g].n_used);
    }
  return m;
}

}  // namespace pack::contacts

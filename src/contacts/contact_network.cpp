#include "contacts/contact_network.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "contacts/neighbour_grid.h"
#include "core/errors.h"

namespace pack::contacts {

std::string criterion_name(ContactCriterion c, double tol_radii) {
  if (c == ContactCriterion::SnapshotList) return "snapshot";
  std::ostringstream o;
  o << "geometric(tol=" << tol_radii << " radii)";
  return o.str();
}

ContactNetwork build_contacts(const Snapshot& s, const ContactOptions& opt) {
  const std::string where = s.source.empty() ? std::string("snapshot") : s.source;
  ContactNetwork net;
  net.n_particles = s.size();
  const bool use_list = opt.source == ContactSource::Snapshot ||
                        (opt.source == ContactSource::Auto && s.has_contacts);
  if (use_list) {
    if (!s.has_contacts)
      throw InputError(where + ": contacts from the snapshot's list were asked, but it stores none "
                               "(use the geometric criterion with a tolerance)");
    net.criterion = ContactCriterion::SnapshotList;
    net.edges.reserve(s.contacts.size());
    for (std::size_t c = 0; c < s.contacts.size(); ++c) {
      const Contact& ct = s.contacts[c];
      net.edges.push_back({ct.i, ct.j, static_cast<std::int64_t>(c), -ct.overlap});
      if (ct.j == kWallIndex) ++net.n_wall_contacts;
    }
    return net;
  }
  if (!std::isfinite(opt.tol_radii) || opt.tol_radii < 0)
    throw InputError("--contact-tol: " + std::to_string(opt.tol_radii) +
                     " must be a finite number >= 0 (in radii)");
  net.criterion = ContactCriterion::Geometric;
  net.tol_radii = opt.tol_radii;
  if (s.size() == 0) return net;
  const double rmax = *std::max_element(s.radius.begin(), s.radius.end());
  // Widest possible contact distance: two of the largest spheres plus the tolerance.
  const double cutoff = rmax * (2 + opt.tol_radii);
  NeighbourGrid grid(s.box, s.position, cutoff);
  std::vector<NeighbourPair> pairs;  // of one particle at a time: bounded memory at any N
  for (std::size_t i = 0; i < s.size(); ++i) {
    grid.pairs_of(i, pairs);
    for (const NeighbourPair& p : pairs) {
      const double ri = s.radius[p.i], rj = s.radius[p.j];
      const double gap = p.distance - ri - rj;
      if (gap <= opt.tol_radii * std::min(ri, rj)) {
        net.edges.push_back({p.i, p.j, -1, gap});
        if (p.i == p.j) ++net.n_self_image;
      }
    }
  }
  return net;
}

std::vector<int> contact_counts(const ContactNetwork& net, bool count_wall_contacts) {
  std::vector<int> k(net.n_particles, 0);
  for (const ContactEdge& e : net.edges) {
    if (e.j == kWallIndex) {
      if (count_wall_contacts) ++k[e.i];
      continue;
    }
    ++k[e.i];
    ++k[e.j];  // a self-image contact (i == j) adds two ends to the same particle
  }
  return k;
}

namespace {

/// Contacts per particle after the rattler removal of `opt` (-1 for a removed rattler), and
/// the removal's record in `st`.
std::vector<int> counts_after_removal(const ContactNetwork& net, const CoordinationOptions& opt,
                                      CoordinationStats& st) {
  const std::size_t n = net.n_particles;
  std::vector<int> k = contact_counts(net, opt.count_wall_contacts);
  std::vector<char> removed(n, 0);
  if (opt.rattlers.remove) {
    if (opt.rattlers.min_contacts < 1)
      throw InputError("rattler rule: minimum contacts " + std::to_string(opt.rattlers.min_contacts) +
                       " must be >= 1");
    st.rattlers_removed = true;
    st.rattler_min_contacts = opt.rattlers.min_contacts;
    // Adjacency (CSR) so that removing a particle updates its neighbours' counts.
    std::vector<std::uint32_t> start(n + 1, 0);
    for (const ContactEdge& e : net.edges) {
      if (e.j == kWallIndex) continue;
      ++start[e.i + 1];
      ++start[e.j + 1];
    }
    for (std::size_t q = 0; q < n; ++q) start[q + 1] += start[q];
    std::vector<std::int64_t> adj(start[n]);
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (const ContactEdge& e : net.edges) {
      if (e.j == kWallIndex) continue;
      adj[fill[e.i]++] = e.j;
      adj[fill[e.j]++] = e.i;
    }
    // Passes: remove all current violators at once, then recount (a pass = one iteration).
    std::vector<std::size_t> batch;
    while (true) {
      batch.clear();
      for (std::size_t q = 0; q < n; ++q)
        if (!removed[q] && k[q] < opt.rattlers.min_contacts) batch.push_back(q);
      if (batch.empty()) break;
      ++st.rattler_iterations;
      for (std::size_t q : batch) removed[q] = 1;
      for (std::size_t q : batch)
        for (std::uint32_t a = start[q]; a < start[q + 1]; ++a) {
          const std::int64_t nb = adj[a];
          if (static_cast<std::size_t>(nb) != q) --k[nb];
        }
    }
    for (std::size_t q = 0; q < n; ++q)
      if (removed[q]) {
        ++st.n_rattlers;
        k[q] = -1;
      }
  }
  return k;
}

/// Z, its error and P(Z) of each group from the counts `k` (-1: removed), one pass.
/// group(q) is the group of particle q in [0, stats.size()) or -1.
template <class Group>
void group_statistics(const std::vector<int>& k, Group group, std::vector<CoordinationStats>& stats) {
  const std::size_t n = k.size(), ng = stats.size();
  std::vector<double> sum(ng, 0), sum2(ng, 0);
  for (std::size_t q = 0; q < n; ++q) {
    const int g = group(q);
    if (g < 0) continue;
    CoordinationStats& st = stats[g];
    ++st.n_region;
    if (k[q] < 0) {
      ++st.n_rattlers_region;
      continue;
    }
    ++st.n_counted;
    sum[g] += k[q];
    sum2[g] += static_cast<double>(k[q]) * k[q];
    if (static_cast<std::size_t>(k[q]) >= st.histogram.size()) st.histogram.resize(k[q] + 1, 0);
    ++st.histogram[k[q]];
  }
  for (std::size_t g = 0; g < ng; ++g) {
    CoordinationStats& st = stats[g];
    if (st.n_counted > 0) {
      const double m = static_cast<double>(st.n_counted);
      st.Z = sum[g] / m;
      // Sample variance of the per-particle counts; clamp: round-off can make it -0.
      const double var = st.n_counted > 1 ? std::max(0.0, (sum2[g] - sum[g] * sum[g] / m) / (m - 1)) : 0.0;
      st.Z_err = std::sqrt(var / m);
      st.P.resize(st.histogram.size());
      for (std::size_t z = 0; z < st.histogram.size(); ++z) st.P[z] = st.histogram[z] / m;
    }
    auto hist = [&](std::size_t z) { return z < st.histogram.size() ? st.histogram[z] : 0; };
    st.n0 = hist(0);
    st.n1 = hist(1);
    st.n2 = hist(2);
  }
}

}  // namespace

CoordinationStats coordination(const ContactNetwork& net, const CoordinationOptions& opt) {
  const std::size_t n = net.n_particles;
  if (!opt.region.empty() && opt.region.size() != n)
    throw InputError("region mask has " + std::to_string(opt.region.size()) +
                     " entries, expected one per particle (" + std::to_string(n) + ")");
  std::vector<CoordinationStats> st(1);
  std::vector<int> k = counts_after_removal(net, opt, st[0]);
  group_statistics(k, [&](std::size_t q) { return opt.region.empty() || opt.region[q] != 0 ? 0 : -1; }, st);
  st[0].contacts_per_particle = std::move(k);
  return std::move(st[0]);
}

std::vector<CoordinationStats> coordination_by_group(const ContactNetwork& net, const CoordinationOptions& opt,
                                                     const std::vector<int>& group, std::size_t n_groups) {
  const std::size_t n = net.n_particles;
  if (group.size() != n)
    throw InputError("group labels have " + std::to_string(group.size()) +
                     " entries, expected one per particle (" + std::to_string(n) + ")");
  CoordinationStats removal;
  const std::vector<int> k = counts_after_removal(net, opt, removal);
  std::vector<CoordinationStats> st(n_groups);
  for (auto& g : st) {
    g.rattlers_removed = removal.rattlers_removed;
    g.rattler_min_contacts = removal.rattler_min_contacts;
    g.n_rattlers = removal.n_rattlers;
    g.rattler_iterations = removal.rattler_iterations;
  }
  group_statistics(k, [&](std::size_t q) { return group[q] >= 0 && static_cast<std::size_t>(group[q]) < n_groups ? group[q] : -1; }, st);
  return st;
}

}  // namespace pack::contacts

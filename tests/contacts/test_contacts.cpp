// Known-answer and cross-check tests of the contact network and Z (src/CONVENTIONS.md,
// "Contacts, coordination"; lattice Z from the table "Lattices with known answers").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <tuple>

#include "contacts/contact_network.h"
#include "contacts/neighbour_grid.h"
#include "core/errors.h"
#include "lattices.h"

using namespace pack;
using namespace pack::contacts;
using pack::testing::Lattice;
using pack::testing::make_lattice;

namespace {

struct LatticeCase {
  Lattice lattice;
  int n;
  double z;
};

class LatticeZ : public ::testing::TestWithParam<LatticeCase> {};

// Z = 6, 8, 12, 12 exactly at contact (src/CONVENTIONS.md lattice table).
TEST_P(LatticeZ, ExactAtContact) {
  const LatticeCase c = GetParam();
  Snapshot s = make_lattice(c.lattice, c.n);
  ContactNetwork net = build_contacts(s);
  EXPECT_EQ(net.criterion, ContactCriterion::Geometric);
  CoordinationStats st = coordination(net);
  EXPECT_EQ(st.n_counted, s.size());
  EXPECT_DOUBLE_EQ(st.Z, c.z);
  EXPECT_DOUBLE_EQ(st.Z_err, 0.0);
  ASSERT_EQ(st.histogram.size(), static_cast<std::size_t>(c.z) + 1);
  EXPECT_EQ(st.histogram.back(), s.size());
  EXPECT_DOUBLE_EQ(st.P.back(), 1.0);
  EXPECT_EQ(st.n0 + st.n1 + st.n2, 0u);
}

// A uniform gap of 1e-5 d (= 2e-5 radii) is above the tolerance 1e-6 radii: no contacts.
TEST_P(LatticeZ, ZeroWithGapAboveTolerance) {
  const LatticeCase c = GetParam();
  Snapshot s = make_lattice(c.lattice, c.n, 1 + 1e-5);
  CoordinationStats st = coordination(build_contacts(s, {ContactSource::Auto, 1e-6}));
  EXPECT_DOUBLE_EQ(st.Z, 0.0);
  EXPECT_EQ(st.n0, s.size());
  // ... and with a tolerance above the gap, every neighbour is back.
  CoordinationStats st2 = coordination(build_contacts(s, {ContactSource::Auto, 1e-4}));
  EXPECT_DOUBLE_EQ(st2.Z, c.z);
}

// Smallest boxes: one or two cells per axis, where particles touch through several
// periodic images of each other (or their own image).
TEST_P(LatticeZ, TinyPeriodicBoxCountsEveryImage) {
  const LatticeCase c = GetParam();
  Snapshot s = make_lattice(c.lattice, 1);
  EXPECT_DOUBLE_EQ(coordination(build_contacts(s)).Z, c.z);
  Snapshot s2 = make_lattice(c.lattice, 2);
  EXPECT_DOUBLE_EQ(coordination(build_contacts(s2)).Z, c.z);
}

INSTANTIATE_TEST_SUITE_P(Lattices, LatticeZ,
                         ::testing::Values(LatticeCase{Lattice::SC, 4, 6}, LatticeCase{Lattice::BCC, 3, 8},
                                           LatticeCase{Lattice::FCC, 3, 12}, LatticeCase{Lattice::HCP, 3, 12}),
                         [](const auto& info) { return std::string(pack::testing::lattice_name(info.param.lattice)); });

TEST(LatticeZ, SingleSimpleCubicParticleTouchesItsSixImages) {
  Snapshot s = make_lattice(Lattice::SC, 1);
  ContactNetwork net = build_contacts(s);
  EXPECT_EQ(net.edges.size(), 3u);
  EXPECT_EQ(net.n_self_image, 3u);
  EXPECT_DOUBLE_EQ(coordination(net).Z, 6.0);
}

// Open box: an n^3 simple-cubic block has 3 n^2 (n-1) contacts (no periodic images).
TEST(OpenBoundaries, SimpleCubicBlockHasNoImageContacts) {
  const int n = 5;
  Snapshot s = make_lattice(Lattice::SC, n);
  for (int a = 0; a < 3; ++a) s.box.periodic[a] = false;
  ContactNetwork net = build_contacts(s);
  EXPECT_EQ(net.edges.size(), static_cast<std::size_t>(3 * n * n * (n - 1)));
  // Periodic in x only: the x-layers now touch across the boundary as well.
  s.box.periodic[0] = true;
  EXPECT_EQ(build_contacts(s).edges.size(), static_cast<std::size_t>(3 * n * n * (n - 1) + n * n));
}

// Region: interior of the open block has Z = 6; the region's boundary contacts to
// particles outside still count for the particles inside.
TEST(Region, ContactsLeavingTheRegionStillCount) {
  const int n = 5;
  Snapshot s = make_lattice(Lattice::SC, n);
  for (int a = 0; a < 3; ++a) s.box.periodic[a] = false;
  CoordinationOptions opt;
  opt.region.assign(s.size(), 0);
  std::size_t inside = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec3& p = s.position[i];
    if (p.minCoeff() > 0.5 && p.maxCoeff() < n - 1.5) {
      opt.region[i] = 1;
      ++inside;
    }
  }
  CoordinationStats st = coordination(build_contacts(s), opt);
  EXPECT_EQ(st.n_region, inside);
  EXPECT_EQ(inside, 27u);
  EXPECT_DOUBLE_EQ(st.Z, 6.0);
  // The whole block: (2 * 3 n^2 (n-1)) / n^3.
  EXPECT_DOUBLE_EQ(coordination(build_contacts(s)).Z, 6.0 * n * n * (n - 1) / (n * n * n));
  opt.region.resize(3);
  EXPECT_THROW(coordination(build_contacts(s), opt), InputError);
}

Snapshot open_snapshot(const std::vector<Vec3>& p, double r = 0.5) {
  Snapshot s;
  s.source = "hand-built";
  for (int a = 0; a < 3; ++a) {
    s.box.lo[a] = -10;
    s.box.hi[a] = 10;
    s.box.periodic[a] = false;
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    s.position.push_back(p[i]);
    s.radius.push_back(r);
    s.id.push_back(static_cast<std::int64_t>(i) + 1);
  }
  s.validate_and_wrap();
  return s;
}

// Rattler removal: a chain of three loses its ends in pass 1 and its middle in pass 2;
// a triangle (2 contacts each) survives the rule "< 2 contacts".
TEST(Rattlers, IteratedRemovalWithStatedRule) {
  const double h = std::sqrt(3.0) / 2;
  Snapshot s = open_snapshot({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0),              // chain
                              Vec3(0, 5, 0), Vec3(1, 5, 0), Vec3(0.5, 5 + h, 0),        // triangle
                              Vec3(-5, -5, -5)});                                        // isolated
  ContactNetwork net = build_contacts(s);
  ASSERT_EQ(net.edges.size(), 5u);
  CoordinationStats keep = coordination(net);
  EXPECT_FALSE(keep.rattlers_removed);
  EXPECT_EQ(keep.n_counted, 7u);
  EXPECT_EQ(keep.n0, 1u);
  EXPECT_EQ(keep.n1, 2u);
  EXPECT_EQ(keep.n2, 4u);
  EXPECT_DOUBLE_EQ(keep.Z, 10.0 / 7);

  CoordinationOptions opt;
  opt.rattlers = {true, 2};
  CoordinationStats st = coordination(net, opt);
  EXPECT_EQ(st.n_rattlers, 4u);
  EXPECT_EQ(st.rattler_iterations, 2);
  EXPECT_EQ(st.n_counted, 3u);
  EXPECT_DOUBLE_EQ(st.Z, 2.0);
  EXPECT_EQ(st.contacts_per_particle[1], -1);
  EXPECT_EQ(st.contacts_per_particle[3], 2);
  // Default rule d + 1 = 4: the triangle goes too.
  opt.rattlers = {true, 4};
  CoordinationStats all = coordination(net, opt);
  EXPECT_EQ(all.n_counted, 0u);
  EXPECT_DOUBLE_EQ(all.Z, 0.0);
}

// Groups (the slabs of a height profile): each group's statistics are those of a region
// mask of that group, with one removal for all; -1 and out-of-range labels are in no group.
TEST(Rattlers, GroupsGiveTheStatisticsOfTheirRegionMasks) {
  const double h = std::sqrt(3.0) / 2;
  Snapshot s = open_snapshot({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0),
                              Vec3(0, 5, 0), Vec3(1, 5, 0), Vec3(0.5, 5 + h, 0), Vec3(-5, -5, -5)});
  const ContactNetwork net = build_contacts(s);
  const std::vector<int> group = {0, 0, 1, 1, 1, -1, 7};  // 7: beyond the 2 groups
  for (bool remove : {false, true}) {
    CoordinationOptions opt;
    opt.rattlers = {remove, 2};
    const auto st = coordination_by_group(net, opt, group, 2);
    ASSERT_EQ(st.size(), 2u);
    for (int g = 0; g < 2; ++g) {
      CoordinationOptions mask = opt;
      mask.region.assign(s.size(), 0);
      for (std::size_t i = 0; i < s.size(); ++i) mask.region[i] = group[i] == g;
      const CoordinationStats want = coordination(net, mask);
      EXPECT_EQ(st[g].n_region, want.n_region) << g;
      EXPECT_EQ(st[g].n_counted, want.n_counted) << g;
      EXPECT_EQ(st[g].Z, want.Z) << g;
      EXPECT_EQ(st[g].Z_err, want.Z_err) << g;
      EXPECT_EQ(st[g].histogram, want.histogram) << g;
      EXPECT_EQ(st[g].n_rattlers, want.n_rattlers) << g;
      EXPECT_EQ(st[g].n_rattlers_region, want.n_rattlers_region) << g;
      EXPECT_TRUE(st[g].contacts_per_particle.empty());
    }
    // Without removal: group 0 is the chain's end and middle (1 + 2 contacts), group 1 the
    // other end and two triangle corners (1 + 2 + 2); with "< 2" the chain is gone.
    EXPECT_DOUBLE_EQ(st[0].Z, remove ? 0.0 : 1.5);
    EXPECT_DOUBLE_EQ(st[1].Z, remove ? 2.0 : 5.0 / 3);
  }
  EXPECT_THROW(coordination_by_group(net, {}, std::vector<int>(3, 0), 1), InputError);
}

// Frictionless rule on a jammed-like lattice: nothing is a rattler in FCC.
TEST(Rattlers, FccHasNone) {
  CoordinationOptions opt;
  opt.rattlers.remove = true;
  CoordinationStats st = coordination(build_contacts(make_lattice(Lattice::FCC, 2)), opt);
  EXPECT_EQ(st.n_rattlers, 0u);
  EXPECT_DOUBLE_EQ(st.Z, 12.0);
}

// The snapshot's own list wins when present (JKR contacts at negative overlap), and
// floor contacts count for their particle.
TEST(SnapshotList, UsedWhenPresentAndSaysSo) {
  Snapshot s = open_snapshot({Vec3(0, 0, 0.5), Vec3(1.001, 0, 0.5), Vec3(5, 5, 5)});
  s.has_contacts = true;
  Contact c;
  c.i = 0;
  c.j = 1;
  c.overlap = -0.001;  // JKR tail: apart, still in contact
  s.contacts.push_back(c);
  Contact w;
  w.i = 0;
  w.j = kWallIndex;
  s.contacts.push_back(w);
  ContactNetwork net = build_contacts(s);
  EXPECT_EQ(net.criterion, ContactCriterion::SnapshotList);
  EXPECT_EQ(net.criterion_text(), "snapshot");
  EXPECT_EQ(net.n_wall_contacts, 1u);
  CoordinationStats st = coordination(net);
  EXPECT_DOUBLE_EQ(st.Z, 3.0 / 3);
  CoordinationOptions nowall;
  nowall.count_wall_contacts = false;
  EXPECT_DOUBLE_EQ(coordination(net, nowall).Z, 2.0 / 3);
  // Geometric on request: the gap of 0.001 d is above tol = 1e-6 radii.
  ContactNetwork geo = build_contacts(s, {ContactSource::Geometric, 1e-6});
  EXPECT_EQ(geo.criterion, ContactCriterion::Geometric);
  EXPECT_EQ(geo.edges.size(), 0u);
  EXPECT_EQ(geo.criterion_text(), "geometric(tol=1e-06 radii)");
  EXPECT_EQ(build_contacts(s, {ContactSource::Geometric, 0.01}).edges.size(), 1u);
}

TEST(SnapshotList, MissingListOrBadToleranceIsAnInputError) {
  Snapshot s = open_snapshot({Vec3(0, 0, 0)});
  EXPECT_THROW(build_contacts(s, {ContactSource::Snapshot, 0}), InputError);
  EXPECT_THROW(build_contacts(s, {ContactSource::Geometric, -1}), InputError);
  EXPECT_THROW(build_contacts(s, {ContactSource::Geometric, NAN}), InputError);
  try {
    build_contacts(s, {ContactSource::Geometric, -1});
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--contact-tol"), std::string::npos);
  }
}

// Cross-check against brute force over explicit images: random polydisperse,
// overlapping spheres, periodic in x and y, open in z, in a small box.
TEST(NeighbourGrid, MatchesBruteForceWithMixedBoundaries) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0, 1);
  Snapshot s;
  s.box.hi = {6, 5, 7};
  s.box.periodic = {true, true, false};
  for (int k = 0; k < 400; ++k) {
    s.position.push_back(Vec3(6 * u(rng), 5 * u(rng), 7 * u(rng)));
    s.radius.push_back(0.2 + 0.3 * u(rng));
    s.id.push_back(k);
  }
  s.validate_and_wrap();
  const double tol = 0.05;
  ContactNetwork net = build_contacts(s, {ContactSource::Geometric, tol});
  std::multiset<std::pair<std::int64_t, std::int64_t>> got, want;
  for (const ContactEdge& e : net.edges) got.insert({e.i, e.j});
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i; j < s.size(); ++j)
      for (int ix = -1; ix <= 1; ++ix)
        for (int iy = -1; iy <= 1; ++iy) {
          if (i == j && (ix < 0 || (ix == 0 && iy <= 0))) continue;  // one of each +/- image
          const Vec3 d = s.position[j] + Vec3(6.0 * ix, 5.0 * iy, 0) - s.position[i];
          if (d.norm() <= s.radius[i] + s.radius[j] + tol * std::min(s.radius[i], s.radius[j]))
            want.insert({static_cast<std::int64_t>(i), static_cast<std::int64_t>(j)});
        }
  EXPECT_GT(want.size(), 300u);
  EXPECT_EQ(got, want);
}

TEST(NeighbourGrid, RejectsBadCutoff) {
  Box b;
  std::vector<Vec3> p{Vec3(0.5, 0.5, 0.5)};
  EXPECT_THROW(NeighbourGrid(b, p, 0), InputError);
  EXPECT_THROW(NeighbourGrid(b, p, INFINITY), InputError);
}

}  // namespace

// Bond-orientational order: known values on the lattices, the addition theorem of the
// harmonics, no crystal in a random gas, the region mask, bad options.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "contacts/bond_order.h"
#include "core/errors.h"
#include "lattices.h"

using namespace pack;
using namespace pack::contacts;
using namespace pack::testing;

// sum_m |Y_6m|^2 = 13 / (4 pi) for every direction (addition theorem), and Y_60 of the
// z axis is sqrt(13 / (4 pi)).
TEST(BondOrder, HarmonicsObeyTheAdditionTheorem) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  for (int k = 0; k < 100; ++k) {
    const Vec3 u = Vec3(g(rng), g(rng), g(rng)).normalized();
    std::complex<double> y[13];
    spherical_harmonics_6(u, y);
    double s = 0;
    for (const auto& c : y) s += std::norm(c);
    EXPECT_NEAR(s, 13 / (4 * std::numbers::pi), 1e-12);
    for (int m = 1; m <= 6; ++m)  // Y_6,-m = (-1)^m conj(Y_6m)
      EXPECT_NEAR(std::abs(y[6 - m] - (m % 2 ? -1.0 : 1.0) * std::conj(y[6 + m])), 0, 1e-14);
  }
  std::complex<double> y[13];
  spherical_harmonics_6(Vec3(0, 0, 1), y);
  EXPECT_NEAR(y[6].real(), std::sqrt(13 / (4 * std::numbers::pi)), 1e-12);
}

// Steinhardt et al. 1983 (and Mickel et al. 2013, table 1): q6 of the first shell of
// SC 0.35355 (= 1/sqrt 8), BCC 8 + 6 neighbours 0.51069, FCC 0.57452, HCP 0.48476. Every
// sphere of a perfect lattice is crystalline.
TEST(BondOrder, LatticesGiveTheirKnownQ6AndAreCrystalline) {
  struct Case { Lattice l; double q6; int nb; };
  for (const Case& c : {Case{Lattice::SC, 1 / std::sqrt(8.0), 6}, Case{Lattice::BCC, 0.51069, 14},
                        Case{Lattice::FCC, 0.57452, 12}, Case{Lattice::HCP, 0.48476, 12}}) {
    const Snapshot s = make_lattice(c.l, 3);
    BondOrderOptions o;
    o.solid_bonds = std::min(8, c.nb);
    const BondOrder b = bond_order(s, {}, o);
    for (std::size_t i = 0; i < s.position.size(); ++i) {
      EXPECT_EQ(b.neighbours[i], c.nb) << lattice_name(c.l) << " " << i;
      EXPECT_NEAR(b.q6[i], c.q6, 5e-5) << lattice_name(c.l) << " " << i;
      EXPECT_EQ(b.crystalline[i], 1) << lattice_name(c.l) << " " << i;
    }
    EXPECT_NEAR(b.q6_mean, c.q6, 5e-5);
    EXPECT_DOUBLE_EQ(b.crystalline_fraction, 1.0);
    EXPECT_EQ(b.n_used, static_cast<std::int64_t>(s.position.size()));
  }
}

// An ideal gas at a dense-liquid number of neighbours has no solid bonds to speak of.
TEST(BondOrder, RandomGasIsNotCrystalline) {
  Snapshot s = make_lattice(Lattice::SC, 8);  // 512 sites in an 8^3 periodic box
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 8);
  for (auto& p : s.position) p = Vec3(u(rng), u(rng), u(rng));
  s.validate_and_wrap();
  BondOrderOptions o;
  o.cutoff = 1.6;  // ~ 8.6 neighbours at this density, like a dense first shell
  const BondOrder b = bond_order(s, {}, o);
  EXPECT_LT(b.crystalline_fraction, 0.02);
  EXPECT_GT(b.q6_mean, 0.2);  // random bonds: q6 ~ 1/sqrt(N_b) scale, far from 0 and from 0.57
  EXPECT_LT(b.q6_mean, 0.45);
}

TEST(BondOrder, RegionMaskChoosesTheAveragedParticles) {
  const Snapshot s = make_lattice(Lattice::FCC, 2);
  std::vector<char> region(s.position.size(), 0);
  region[0] = region[5] = 1;
  const BondOrder b = bond_order(s, region);
  EXPECT_EQ(b.n_used, 2);
  EXPECT_NEAR(b.q6_mean, 0.57452, 5e-5);
  EXPECT_THROW(bond_order(s, {}, BondOrderOptions{0.0, 0.7, 8}), InputError);
  EXPECT_THROW(bond_order(s, {}, BondOrderOptions{1.2, 1.0, 8}), InputError);
  EXPECT_THROW(bond_order(s, {}, BondOrderOptions{1.2, 0.7, 0}), InputError);
}

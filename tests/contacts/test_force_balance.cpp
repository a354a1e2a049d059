// Force-balance counts on hand-built frictional clusters with known answers
// (src/CONVENTIONS.md "The counting argument"; paper eq. ZmiuAd).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "contacts/contact_network.h"
#include "contacts/force_balance.h"
#include "core/errors.h"
#include "dem/contact_kernels.h"  // resting_force_factor: the blend the DEM applies

using namespace pack;
using namespace pack::contacts;

namespace {

Snapshot cluster(double r = 0.5) {
  Snapshot s;
  s.source = "cluster";
  for (int a = 0; a < 3; ++a) {
    s.box.lo[a] = -10;
    s.box.hi[a] = 10;
    s.box.periodic[a] = false;
  }
  const Vec3 p[4] = {Vec3(0, 0, r), Vec3(2 * r, 0, r), Vec3(4 * r, 0, r), Vec3(6 * r, 0, r)};
  for (int i = 0; i < 4; ++i) {
    s.position.push_back(p[i]);
    s.radius.push_back(r);
    s.id.push_back(i + 1);
  }
  s.has_contacts = true;
  return s;
}

Contact make(std::int64_t i, std::int64_t j, std::uint32_t flags) {
  Contact c;
  c.i = i;
  c.j = j;
  c.normal_force = Vec3(-1, 0, 0);  // any non-zero load
  c.rolling_torque = Vec3(0, 1e-3, 0);
  c.twisting_torque = Vec3(1e-3, 0, 0);
  c.flags = flags;
  return c;
}

// Counts worked out by hand. Region {0,1,2}; particle 3 is outside.
//   0-1 none at threshold      weight 1   : N_n 1   N_t 2  N_T 3
//   1-2 sliding                weight 1   : N_n 1   N_t 0  N_T 3
//   0-wall rolling             weight 1/2 : N_n .5  N_t 1  N_T .5 (twisting only)
//   2-3 sliding + twisting     weight 1/2 : N_n .5  N_t 0  N_T 1  (rolling only)
// Particles of the region with a contact below the sliding threshold: 0 (0-1, wall) and 1
// (0-1); particle 2 has only sliding contacts. So f1 = 2/3, E_t = 3 N f1 = 6.
// => N_n 3, N_t 3, N_T 7.5, E_f 9, E_t 6, ratio 13.5/15 = 0.9, f2 = 1/2, g = 5/6,
//    Z = 2 measured; Z_pred = 6 (5/3) / (1 + 1 + 2.5) = 20/9, and ratio = Z / Z_pred.
TEST(ForceBalance, HandBuiltClusterFromFlags) {
  Snapshot s = cluster();
  s.contacts = {make(0, 1, 0), make(1, 2, kContactSliding), make(0, kWallIndex, kContactRolling),
                make(2, 3, kContactSliding | kContactTwisting)};
  s.validate_and_wrap();
  ForceBalanceOptions opt;
  opt.region = {1, 1, 1, 0};
  ForceBalance fb = force_balance(s, opt);
  ASSERT_TRUE(fb.has_forces) << fb.note;
  EXPECT_EQ(fb.threshold_source, "flags");
  EXPECT_EQ(fb.n_region, 3u);
  EXPECT_DOUBLE_EQ(fb.N_n, 3);
  EXPECT_DOUBLE_EQ(fb.N_t, 3);
  EXPECT_DOUBLE_EQ(fb.N_T, 7.5);
  EXPECT_DOUBLE_EQ(fb.E_f, 9);
  EXPECT_DOUBLE_EQ(fb.E_t, 6);
  EXPECT_EQ(fb.n_torque_particles, 2u);
  EXPECT_DOUBLE_EQ(fb.isostaticity, 0.9);
  EXPECT_DOUBLE_EQ(fb.frac_sliding, 0.5);
  EXPECT_DOUBLE_EQ(fb.frac_rolling, 0.5 / 3);
  EXPECT_DOUBLE_EQ(fb.frac_twisting, 0.5 / 3);
  EXPECT_DOUBLE_EQ(fb.f1, 2.0 / 3);
  EXPECT_DOUBLE_EQ(fb.f2, 0.5);
  EXPECT_DOUBLE_EQ(fb.g, 7.5 / 9);
  EXPECT_DOUBLE_EQ(fb.Z_measured, 2);
  EXPECT_DOUBLE_EQ(fb.Z_predicted, 20.0 / 9);
  EXPECT_DOUBLE_EQ(fb.isostaticity, fb.Z_measured / fb.Z_predicted);
  EXPECT_EQ(fb.limits.find("stored"), 0u);
  // Z from the force balance agrees with coordination() on the same network and region.
  CoordinationOptions co;
  co.region = opt.region;
  EXPECT_DOUBLE_EQ(coordination(build_contacts(s), co).Z, fb.Z_measured);
}

// Limits of the counting formula (paper eq. ZmiuAdrs): 6, 4/(1+g), 2.
TEST(ForceBalance, CountingFormulaLimits) {
  EXPECT_DOUBLE_EQ(counting_formula_z(0, 0, 0), 6);
  EXPECT_DOUBLE_EQ(counting_formula_z(1, 1, 0), 4);
  EXPECT_DOUBLE_EQ(counting_formula_z(1, 1, 0.5), 4 / 1.5);
  EXPECT_DOUBLE_EQ(counting_formula_z(1, 1, 1), 2);
}

// Frictionless: every contact at the (zero) Coulomb limit, no torques: Z_pred = 6 and
// an isostatic frictionless packing (Z = 6) has unknowns = E_f.
TEST(ForceBalance, FrictionlessRecomputedAllSliding) {
  Snapshot s = cluster();
  for (auto [i, j] : {std::pair{0, 1}, {1, 2}, {2, 3}}) {
    Contact c;
    c.i = i;
    c.j = j;
    c.normal_force = Vec3(-2, 0, 0);
    s.contacts.push_back(c);
  }
  s.set_meta("mu_f", 0.0);
  s.validate_and_wrap();
  ForceBalance fb = force_balance(s);
  ASSERT_TRUE(fb.has_forces);
  EXPECT_EQ(fb.threshold_source.rfind("recomputed", 0), 0u);
  EXPECT_DOUBLE_EQ(fb.frac_sliding, 1.0);
  EXPECT_DOUBLE_EQ(fb.N_t, 0);
  EXPECT_DOUBLE_EQ(fb.N_T, 0);
  EXPECT_FALSE(fb.rolling_resistance);
  EXPECT_DOUBLE_EQ(fb.f1, 0);  // no particle has a contact below the (zero) Coulomb limit
  EXPECT_DOUBLE_EQ(fb.E_t, 0);
  EXPECT_DOUBLE_EQ(fb.Z_predicted, 6);
  EXPECT_DOUBLE_EQ(fb.Z_measured, 1.5);
}

// Recomputed sliding: |F_t| >= (1 - tol) mu_f |F_ne + 2 F_C| with F_C = (3/2) pi w R,
// R the reduced radius; adhesive (attractive) normal force sign taken from the geometry.
TEST(ForceBalance, RecomputedCoulombLimitWithAdhesion) {
  const double r = 1e-6, mu = 0.3, w = 0.03;
  Snapshot s = cluster(r);
  s.set_meta("mu_f", mu);
  s.set_meta("w", w);
  const double R = r / 2;
  const double fc = 1.5 * std::numbers::pi * w * R;
  const double fne[3] = {1e-7, -0.5 * fc, 0.2 * fc};  // repulsive, attractive, repulsive
  const double frac[3] = {1.0, 0.99995, 0.99};        // |F_t| / limit
  for (int c = 0; c < 3; ++c) {
    Contact ct;
    ct.i = c;
    ct.j = c + 1;
    // Repulsive force on i points from j to i, i.e. along -x here.
    ct.normal_force = Vec3(-fne[c], 0, 0);
    const double limit = mu * std::abs(fne[c] + 2 * fc);
    ct.tangential_force = Vec3(0, frac[c] * limit, 0);
    s.contacts.push_back(ct);
  }
  s.validate_and_wrap();
  ForceBalanceOptions opt;
  opt.threshold_tol = 1e-3;
  ForceBalance fb = force_balance(s, opt);
  ASSERT_EQ(fb.flags.size(), 3u);
  EXPECT_TRUE(fb.flags[0] & kContactSliding);
  EXPECT_TRUE(fb.flags[1] & kContactSliding);
  EXPECT_FALSE(fb.flags[2] & kContactSliding);
  EXPECT_DOUBLE_EQ(fb.frac_sliding, 2.0 / 3);
  opt.threshold_tol = 1e-6;
  fb = force_balance(s, opt);
  EXPECT_FALSE(fb.flags[1] & kContactSliding);
  // Without the adhesion term the attractive contact's limit is mu |F_ne| < |F_t|.
  opt.work_of_adhesion = 0.0;
  fb = force_balance(s, opt);
  EXPECT_TRUE(fb.flags[1] & kContactSliding);
  EXPECT_TRUE(fb.flags[2] & kContactSliding);
}

// A reduced-stiffness run's caps blend from the simulated contact's (F_C of w_sim) to the
// real material's (F_C of w) as a contact ages from resting_age to twice it; recompute
// must blend each contact by its stored age, as the DEM did. Three contacts whose |F_t|
// sits at the cap their age gives: young (0.5 t, the simulated cap), mid-blend (1.5 t,
// halfway) and old (3 t) with |F_t| at the simulated cap, below its resting one.
TEST(ForceBalance, ResistingCapsFollowEachContactsStoredAge) {
  const double r = 1e-6, mu = 0.3, f = 1000, w_sim = 0.001, t_rest = 2e-8;
  const double F = pack::dem::kernel::resting_force_factor(f);
  Snapshot s = cluster(r);
  s.set_meta("mu_f", mu);
  s.set_meta("w_sim", w_sim);
  s.set_meta("w", w_sim * F);
  s.set_meta("stiffness_reduction", f);
  s.set_meta("resting_age", t_rest);
  const double fc_sim = 1.5 * std::numbers::pi * w_sim * (r / 2);
  const double fne = 0.3 * fc_sim;
  const double age[3] = {0.5 * t_rest, 1.5 * t_rest, 3 * t_rest};
  const double fc_cap[3] = {fc_sim, fc_sim * (1 + (F - 1) * 0.5), fc_sim};
  for (int c = 0; c < 3; ++c) {
    Contact ct;
    ct.i = c;
    ct.j = c + 1;
    ct.normal_force = Vec3(-fne, 0, 0);
    ct.tangential_force = Vec3(0, mu * (fne + 2 * fc_cap[c]), 0);
    ct.age = age[c];
    s.contacts.push_back(ct);
  }
  s.has_contact_age = true;
  s.validate_and_wrap();
  ForceBalanceOptions opt;
  opt.thresholds = ThresholdSource::Recompute;
  opt.threshold_tol = 1e-9;
  ForceBalance fb = force_balance(s, opt);
  ASSERT_TRUE(fb.sliding_known) << fb.note;
  EXPECT_TRUE(fb.flags[0] & kContactSliding);
  EXPECT_TRUE(fb.flags[1] & kContactSliding);
  EXPECT_FALSE(fb.flags[2] & kContactSliding);
  EXPECT_NE(fb.limits.find("2 contacts younger than 2 resting_age"), std::string::npos) << fb.limits;
  // Without ages every contact is taken as resting: only caps of the real w apply.
  s.has_contact_age = false;
  fb = force_balance(s, opt);
  for (int c = 0; c < 3; ++c) EXPECT_FALSE(fb.flags[c] & kContactSliding) << c;
  EXPECT_NE(fb.limits.find("no contact ages stored"), std::string::npos) << fb.limits;
  // Negative or non-finite ages are refused when the snapshot is checked.
  s.has_contact_age = true;
  s.contacts[1].age = -1e-9;
  EXPECT_THROW(s.validate_and_wrap(), InputError);
}

// Rolling / twisting thresholds: limits supplied by the caller replace the DEM's.
TEST(ForceBalance, RecomputedTorqueLimitsFromCallbacks) {
  Snapshot s = cluster();
  s.set_meta("mu_f", 1.0);
  s.set_meta("w", 0.0);
  s.contacts = {make(0, 1, 0), make(1, 2, 0)};
  s.contacts[1].rolling_torque = Vec3(0, 5e-3, 0);
  s.validate_and_wrap();
  ForceBalanceOptions opt;
  ForceBalance unknown = force_balance(s, opt);  // Auto: rolling not recomputable (no xi_crit, E, w = 0)
  EXPECT_FALSE(unknown.rolling_known);
  EXPECT_TRUE(unknown.sliding_known);
  EXPECT_NE(unknown.note.find("rolling limit"), std::string::npos) << unknown.note;
  EXPECT_NE(unknown.note.find("--xi-crit"), std::string::npos) << unknown.note;
  opt.rolling_limit = [](const Contact&, const ContactLoad&) { return 5e-3; };
  opt.twisting_limit = [](const Contact&, const ContactLoad& ld) {
    EXPECT_DOUBLE_EQ(ld.r_eff, 0.25);  // two spheres of radius 0.5
    return 1.0;
  };
  ForceBalance fb = force_balance(s, opt);
  EXPECT_TRUE(fb.rolling_known);
  EXPECT_FALSE(fb.flags[0] & kContactRolling);
  EXPECT_TRUE(fb.flags[1] & kContactRolling);
  EXPECT_DOUBLE_EQ(fb.frac_rolling, 0.5);
  // Region = all 4: N_n 2, N_t 4 (none sliding: F_t = 0 < limit 1 * |F_ne|),
  // N_T = 3 + 1 = 4; particles 0, 1, 2 have a contact below sliding: f1 = 3/4
  // -> f2 = 1, g = 2/3, Z_pred = 6 (7/4) / 5 = 21/10.
  EXPECT_DOUBLE_EQ(fb.N_t, 4);
  EXPECT_DOUBLE_EQ(fb.N_T, 4);
  EXPECT_DOUBLE_EQ(fb.f1, 0.75);
  EXPECT_DOUBLE_EQ(fb.Z_predicted, 2.1);
}

// The DEM's Marshall (2009) limits, recomputed from w, E, nu and xi_crit (or theta_crit):
// twisting 3 pi a F_s,crit / 16, rolling 4 F_C (a/a0)^(3/2) xi_crit; a contact exactly at
// each limit is flagged, 1% below is not. F_ne in the caps is the elastic JKR force of a,
// F_C (4 (a/a0)^3 - 4 (a/a0)^(3/2)), not the stored normal force, which here carries a
// dashpot part of 0.1 F_C. The closed forms are written out here, not taken from the
// kernels, so that the test checks the kernels' use.
TEST(ForceBalance, MarshallTorqueLimitsFromParameters) {
  const double r = 1e-6, mu = 0.3, w = 0.03, E = 1e8, nu = 0.3, xi = 2e-9;
  const double estar = E / (2 * (1 - nu * nu));
  const double R = r / 2, fc = 1.5 * std::numbers::pi * w * R;
  const double a0 = std::cbrt(9 * std::numbers::pi * (w / 2) * R * R / estar);
  const double a = 1.2 * a0, fne = fc * (4 * std::pow(1.2, 3) - 4 * std::pow(1.2, 1.5));
  const double mt = 3 * std::numbers::pi * a * mu * std::abs(fne + 2 * fc) / 16;
  const double mr = 4 * fc * std::pow(a / a0, 1.5) * xi;
  auto build = [&](double roll_scale) {
    Snapshot s = cluster(r);
    s.set_meta("mu_f", mu);
    s.set_meta("w", w);
    s.set_meta("E", E);
    s.set_meta("nu", nu);
    for (int c = 0; c < 2; ++c) {
      Contact ct;
      ct.i = c;
      ct.j = c + 1;
      ct.normal_force = Vec3(-(fne + 0.1 * fc), 0, 0);  // elastic + dashpot
      ct.contact_radius = a;
      const double frac = c == 0 ? 1.0 : 0.99;
      ct.twisting_torque = Vec3(frac * mt, 0, 0);
      ct.rolling_torque = Vec3(0, frac * mr * roll_scale, 0);
      s.contacts.push_back(ct);
    }
    s.validate_and_wrap();
    return s;
  };
  Snapshot s = build(1.0);
  s.set_meta("xi_crit", xi);
  ForceBalanceOptions opt;
  opt.thresholds = ThresholdSource::Recompute;
  ForceBalance fb = force_balance(s, opt);
  EXPECT_TRUE(fb.rolling_known && fb.twisting_known);
  EXPECT_EQ(fb.flags[0] & (kContactRolling | kContactTwisting), kContactRolling | kContactTwisting);
  EXPECT_EQ(fb.flags[1] & (kContactRolling | kContactTwisting), 0u);
  EXPECT_DOUBLE_EQ(fb.frac_rolling, 0.5);
  EXPECT_DOUBLE_EQ(fb.frac_twisting, 0.5);
  EXPECT_EQ(fb.n_radius_snapshot, 2u);
  EXPECT_EQ(fb.n_fne_elastic, 2u);
  EXPECT_NE(fb.limits.find("xi_crit = 2e-09 m (metadata 'xi_crit')"), std::string::npos) << fb.limits;
  EXPECT_NE(fb.limits.find("twisting"), std::string::npos) << fb.limits;
  // The option wins over the metadata: xi_crit twice as large puts contact 0 below its cap.
  opt.xi_crit = 2 * xi;
  fb = force_balance(s, opt);
  EXPECT_FALSE(fb.flags[0] & kContactRolling);
  EXPECT_NE(fb.limits.find("(--xi-crit)"), std::string::npos) << fb.limits;
  // theta_crit = xi_crit / R gives the same limit as xi_crit for this contact size (the
  // option wins over the metadata's xi_crit).
  opt.xi_crit.reset();
  opt.theta_crit = xi / R;
  fb = force_balance(s, opt);
  EXPECT_EQ(fb.flags[0] & kContactRolling, kContactRolling);
  EXPECT_FALSE(fb.flags[1] & kContactRolling);
  EXPECT_NE(fb.limits.find("(--theta-crit)"), std::string::npos) << fb.limits;
  // Without a stored contact radius, a is JKR a(delta) from E, nu and the geometry: the
  // spheres touch (delta = 0), where a = a0 (2/3)^(2/3) (delta(a) = 0 in the JKR law).
  Snapshot g = build(1.0);
  g.set_meta("xi_crit", xi);
  const double a_touch = a0 * std::pow(2.0 / 3.0, 2.0 / 3.0);
  const double mr_touch = 4 * fc * std::pow(a_touch / a0, 1.5) * xi;
  for (int c = 0; c < 2; ++c) {
    g.contacts[c].contact_radius = 0;
    g.contacts[c].rolling_torque = Vec3(0, (c == 0 ? 1.0 : 0.99) * mr_touch, 0);
    g.contacts[c].twisting_torque = Vec3::Zero();
  }
  ForceBalanceOptions go;
  go.thresholds = ThresholdSource::Recompute;
  fb = force_balance(g, go);
  EXPECT_EQ(fb.n_radius_computed, 2u);
  EXPECT_TRUE(fb.flags[0] & kContactRolling);
  EXPECT_FALSE(fb.flags[1] & kContactRolling);
  // Without E or nu, that radius (and a0) cannot be had: refused, naming the options.
  g.metadata.erase("E");
  try {
    force_balance(g, go);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--youngs-modulus"), std::string::npos) << e.what();
  }
}

// Recompute refuses every missing parameter of a limit it has to recompute, naming the
// option; mu_f and w are always needed.
TEST(ForceBalance, RecomputeRefusesMissingParametersNamingTheOption) {
  auto message = [](const Snapshot& s, const ForceBalanceOptions& o) {
    try {
      force_balance(s, o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  Snapshot s = cluster();
  s.contacts = {make(0, 1, 0)};  // carries rolling and twisting torques
  s.contacts[0].contact_radius = 0.01;
  s.validate_and_wrap();
  ForceBalanceOptions opt;
  opt.thresholds = ThresholdSource::Recompute;
  EXPECT_NE(message(s, opt).find("--mu-f"), std::string::npos) << message(s, opt);
  opt.mu_f = 0.3;
  // A missing w once silently became 0 (F_C = 0). Now refused like mu_f.
  EXPECT_NE(message(s, opt).find("--w"), std::string::npos) << message(s, opt);
  opt.work_of_adhesion = 0.01;
  const std::string roll = message(s, opt);
  EXPECT_NE(roll.find("--xi-crit"), std::string::npos) << roll;
  EXPECT_NE(roll.find("--theta-crit"), std::string::npos) << roll;
  opt.xi_crit = 1e-3;
  opt.theta_crit = 1e-2;
  const std::string both = message(s, opt);
  EXPECT_NE(both.find("--xi-crit"), std::string::npos) << both;
  EXPECT_NE(both.find("--theta-crit"), std::string::npos) << both;
  opt.theta_crit.reset();
  EXPECT_NE(message(s, opt).find("--youngs-modulus"), std::string::npos) << message(s, opt);
  opt.youngs_modulus = 1e6;
  EXPECT_NE(message(s, opt).find("--poisson"), std::string::npos) << message(s, opt);
  opt.poisson = 0.3;
  EXPECT_EQ(message(s, opt), "no error");
  // A model without rolling torques needs no rolling parameters.
  s.contacts[0].rolling_torque = Vec3::Zero();
  ForceBalanceOptions plain;
  plain.thresholds = ThresholdSource::Recompute;
  plain.mu_f = 0.3;
  plain.work_of_adhesion = 0.01;
  EXPECT_EQ(message(s, plain), "no error");
  // Auto without w: sliding reported unknown (not guessed with w = 0).
  ForceBalanceOptions autom;
  autom.mu_f = 0.3;
  ForceBalance fb = force_balance(s, autom);
  EXPECT_FALSE(fb.sliding_known);
  EXPECT_NE(fb.note.find("--w"), std::string::npos) << fb.note;
}

// The counting identity: with f1, f2, g measured as documented, the isostaticity ratio is
// Z_measured / Z_predicted, so a network with ratio exactly 1 has Z_formula = Z measured.
// Constructed: 4 particles, all 6 pairs in contact (K4, Z = 3); 3 contacts below the
// sliding threshold touching all 4 particles (f1 = 1, N_t = 6), 3 at the rolling threshold,
// none twisting (N_T = 2*3 + 6 = 12): N_n + N_t + N_T = 24 = E_f + E_t = 12 + 12.
// f2 = 1/2, g = 2/3: Z_formula = 6 * 2 / (1 + 1 + 2) = 3.
TEST(ForceBalance, ConstructedNetworkWithRatioOneHasZFormulaEqualZ) {
  Snapshot s = cluster();
  const std::uint32_t S = kContactSliding, R = kContactRolling;
  s.contacts = {make(0, 1, R), make(2, 3, R), make(0, 2, R), make(0, 3, S), make(1, 2, S), make(1, 3, S)};
  s.validate_and_wrap();
  ForceBalance fb = force_balance(s);
  ASSERT_TRUE(fb.has_forces);
  EXPECT_EQ(fb.N_n, 6);
  EXPECT_EQ(fb.N_t, 6);
  EXPECT_EQ(fb.N_T, 12);
  EXPECT_EQ(fb.E_f, 12);
  EXPECT_EQ(fb.E_t, 12);
  EXPECT_EQ(fb.isostaticity, 1.0);
  EXPECT_EQ(fb.f1, 1.0);
  EXPECT_EQ(fb.f2, 0.5);
  EXPECT_DOUBLE_EQ(fb.g, 2.0 / 3);
  EXPECT_EQ(fb.Z_measured, 3.0);
  EXPECT_DOUBLE_EQ(fb.Z_predicted, fb.Z_measured);
  EXPECT_NEAR(fb.Z_predicted, 3.0, 1e-15);
}

// The same identity on random networks and flags: ratio = Z / Z_formula to round-off.
TEST(ForceBalance, RatioIsZOverZFormulaOnRandomNetworks) {
  std::uint64_t state = 12345;
  auto next = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<std::uint32_t>(state >> 33);
  };
  for (int trial = 0; trial < 200; ++trial) {
    Snapshot s = cluster();
    for (int c = 0; c < 6; ++c) {
      const std::int64_t i = next() % 4, j = (i + 1 + next() % 3) % 4;
      s.contacts.push_back(make(i, next() % 5 == 0 ? kWallIndex : j, next() % 8));
    }
    s.validate_and_wrap();
    ForceBalanceOptions opt;
    opt.region = {1, 1, static_cast<char>(next() % 2), 1};
    ForceBalance fb = force_balance(s, opt);
    if (fb.N_n == 0) continue;
    EXPECT_NEAR(fb.isostaticity, fb.Z_measured / fb.Z_predicted, 1e-14) << "trial " << trial;
  }
}

TEST(ForceBalance, NoForcesIsReportedAndSkipped) {
  Snapshot s = cluster();
  s.has_contacts = false;
  s.validate_and_wrap();
  ForceBalance fb = force_balance(s);
  EXPECT_FALSE(fb.has_forces);
  EXPECT_NE(fb.note.find("skipped"), std::string::npos);
  s.has_contacts = true;
  Contact c;
  c.i = 0;
  c.j = 1;
  s.contacts.push_back(c);
  fb = force_balance(s);
  EXPECT_FALSE(fb.has_forces);
  EXPECT_NE(fb.note.find("all zero"), std::string::npos);
}

TEST(ForceBalance, BadOptionsAreInputErrors) {
  Snapshot s = cluster();
  s.contacts = {make(0, 1, 0)};
  s.contacts[0].rolling_torque = s.contacts[0].twisting_torque = Vec3::Zero();
  s.validate_and_wrap();
  ForceBalanceOptions opt;
  opt.thresholds = ThresholdSource::Recompute;
  opt.work_of_adhesion = 0.01;
  EXPECT_THROW(force_balance(s, opt), InputError);  // no mu_f anywhere
  // Auto without flags and without mu_f: sliding unknown, said, not an error.
  ForceBalance fb = force_balance(s);
  EXPECT_FALSE(fb.sliding_known);
  EXPECT_NE(fb.note.find("sliding limit"), std::string::npos) << fb.note;
  EXPECT_NE(fb.note.find("--mu-f"), std::string::npos) << fb.note;
  opt.mu_f = -0.1;
  EXPECT_THROW(force_balance(s, opt), InputError);
  opt.mu_f = 0.1;
  EXPECT_NO_THROW(force_balance(s, opt));
  opt.work_of_adhesion = -1;
  EXPECT_THROW(force_balance(s, opt), InputError);
  opt.work_of_adhesion = 0.01;
  opt.threshold_tol = 1.5;
  EXPECT_THROW(force_balance(s, opt), InputError);
  opt.threshold_tol = 1e-3;
  opt.region = {1};
  EXPECT_THROW(force_balance(s, opt), InputError);
}

}  // namespace

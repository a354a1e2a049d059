// Known-answer tests of the engine: two-body impacts (Hertz, JKR), sliding and rolling
// thresholds of a sphere on the floor, checkpoint resume.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "dem/contact_kernels.h"
#include "dem/contact_model.h"
#include "dem/engine.h"
#include "core/errors.h"

namespace k = pack::dem::kernel;
using pack::Vec3;
using pack::dem::ContactModel;
using pack::dem::Engine;
using pack::dem::EngineSettings;
using pack::dem::make_part;
using pack::dem::Material;
using pack::dem::Mechanism;
using pack::InputError;
using pack::dem::rebalance_shares;

namespace {

constexpr double kRadius = 5e-6;  // m
constexpr double kRho = 2500;     // kg/m^3
const Material kMat{1e8, 0.3, kRho};

ContactModel model(const char* normal, double w, const char* damping, double e,
                   const char* sliding, double mu, const char* rolling, double xi,
                   const char* twisting) {
  return ContactModel(make_part(Mechanism::Normal, normal, {{"w", w}}),
                      make_part(Mechanism::Damping, damping, {{"e", e}}),
                      make_part(Mechanism::Sliding, sliding, {{"mu", mu}}),
                      make_part(Mechanism::Rolling, rolling, {{"xi_crit", xi}}),
                      make_part(Mechanism::Twisting, twisting));
}

double sphere_mass() { return kRho * 4.0 / 3.0 * std::numbers::pi * std::pow(kRadius, 3); }

struct ImpactResult {
  double contact_time = 0, peak_force = 0, v_out = 0, energy_in = 0, energy_out = 0;
  bool separated = false;
};

// Two equal spheres approaching head-on at relative speed v along x, no gravity.
ImpactResult head_on(const ContactModel& m, double v, double dt, double max_time) {
  EngineSettings s;
  s.periodic_xy = false;
  s.floor = false;
  s.gravity = Vec3::Zero();
  s.dt = dt;
  Engine e(m, m, kMat, kMat, s);
  const double gap = 0.01 * kRadius;
  e.add_particle(Vec3(-kRadius - gap, 0, 0), Vec3(0.5 * v, 0, 0), kRadius);
  e.add_particle(Vec3(kRadius + gap, 0, 0), Vec3(-0.5 * v, 0, 0), kRadius);
  ImpactResult r;
  r.energy_in = e.energy().kinetic_translation;
  bool touched = false;
  std::int64_t first = -1, last = -1;
  while (e.time() < max_time) {
    e.step();
    const bool in_contact = !e.contacts().empty();
    if (in_contact) {
      touched = true;
      if (first < 0) first = e.steps();
      last = e.steps();
      r.peak_force = std::max(r.peak_force, e.forces()[0].norm());
    } else if (touched) {
      r.separated = true;
      break;
    }
  }
  r.contact_time = (last - first + 1) * dt;
  r.v_out = e.velocities()[1][0] - e.velocities()[0][0];
  r.energy_out = e.energy().kinetic_translation;
  return r;
}

}  // namespace

TEST(HertzImpact, ContactTimeAndPeakForceWithinOnePercent) {
  const auto m = model("hertz", 0, "none", 1, "none", 0, "none", 1e-9, "none");
  const double v = 0.5;
  const double e_eff = k::effective_modulus(kMat.youngs_modulus, kMat.poisson,
                                            kMat.youngs_modulus, kMat.poisson);
  const double m_eff = 0.5 * sphere_mass(), r_eff = 0.5 * kRadius;
  const double tc = k::hertz_contact_time(m_eff, r_eff, e_eff, v);
  const auto r = head_on(m, v, tc / 2000, 10 * tc);
  ASSERT_TRUE(r.separated);
  EXPECT_NEAR(r.contact_time / tc, 1.0, 0.01);
  EXPECT_NEAR(r.peak_force / k::hertz_peak_force(m_eff, r_eff, e_eff, v), 1.0, 0.01);
  // Energy conserved without damping: the Verlet error is O((dt/tc)^2).
  EXPECT_NEAR(r.energy_out / r.energy_in, 1.0, 1e-6);
  EXPECT_NEAR(r.v_out, v, 1e-6 * v);  // elastic: speed returned
}

TEST(HertzImpact, RestitutionMatchesDampingFormulaAtAnySpeed) {
  // alpha is calibrated from e (restitution_for_alpha); for Hertz the restitution of the
  // law eta = alpha sqrt(m k_N) does not depend on speed, so e is recovered at every v.
  for (double e : {0.9, 0.5}) {
    const auto m = model("hertz", 0, "tsuji", e, "none", 0, "none", 1e-9, "none");
    for (double v : {0.05, 0.5, 2.0}) {
      const double e_eff = k::effective_modulus(kMat.youngs_modulus, kMat.poisson,
                                                kMat.youngs_modulus, kMat.poisson);
      const double tc = k::hertz_contact_time(0.5 * sphere_mass(), 0.5 * kRadius, e_eff, v);
      const auto r = head_on(m, v, tc / 1000, 10 * tc);
      ASSERT_TRUE(r.separated);
      EXPECT_NEAR(r.v_out / v, e, 0.01 * e) << "e=" << e << " v=" << v;
    }
  }
}

namespace {
// Energy lost in one undamped JKR cycle: the tension tail from delta = 0 to -delta_C,
// W = -Integral_{-delta_C}^{0} F dd = c F_C delta_C with, in x = a/a0 along the branch,
// c = -6^(1/3) [G(x0) - G(xc)], G(x) = (16/5) x^5 - (16/3) x^(7/2) + (4/3) x^2,
// x0 = (2/3)^(2/3) (delta = 0), xc = (1/6)^(2/3) (pull-off); c = 0.93550.
// A head-on collision sticks when (1/2) m_eff v^2 < W: v_c = sqrt(2 W / m_eff).
double jkr_cycle_loss_coefficient() {
  auto g = [](double x) { return 3.2 * std::pow(x, 5) - 16.0 / 3.0 * std::pow(x, 3.5) + 4.0 / 3.0 * x * x; };
  return -k::kCbrt6 * (g(std::pow(2.0 / 3.0, 2.0 / 3.0)) - g(std::pow(1.0 / 6.0, 2.0 / 3.0)));
}
}  // namespace

TEST(JkrImpact, CriticalStickingVelocityFromEnergyBalance) {
  EXPECT_NEAR(jkr_cycle_loss_coefficient(), 0.93550, 1e-5);
  const double w = 0.05;
  const auto m = model("jkr", w, "none", 1, "none", 0, "none", 1e-9, "none");
  const double e_eff = k::effective_modulus(kMat.youngs_modulus, kMat.poisson,
                                            kMat.youngs_modulus, kMat.poisson);
  const double r_eff = 0.5 * kRadius, m_eff = 0.5 * sphere_mass();
  const double fc = k::jkr_pulloff_force(r_eff, w);
  const double a0 = k::jkr_zero_load_radius(r_eff, w, e_eff);
  const double dc = k::jkr_pulloff_distance(a0, r_eff);
  const double v_c = std::sqrt(2 * jkr_cycle_loss_coefficient() * fc * dc / m_eff);
  const double tc = k::hertz_contact_time(m_eff, r_eff, e_eff, v_c);
  const double dt = std::min(tc / 2000, dc / v_c / 400);
  // Just below: captured (never separates within 20 contact times).
  const auto below = head_on(m, 0.97 * v_c, dt, 20 * tc);
  EXPECT_FALSE(below.separated);
  // Just above: escapes with the kinetic energy left after the loss W.
  for (double f : {1.03, 1.5}) {
    const auto above = head_on(m, f * v_c, dt, 20 * tc);
    ASSERT_TRUE(above.separated) << f;
    const double expect = v_c * std::sqrt(f * f - 1);
    EXPECT_NEAR(above.v_out / expect, 1.0, 0.02) << f;
  }
}

namespace {
// A sphere resting on the adhesive floor under gravity, settled.
Engine sphere_on_floor(const ContactModel& m, double dt, bool lock_rotation) {
  EngineSettings s;
  s.periodic_xy = false;
  s.floor = true;
  s.dt = dt;
  Engine e(m, m, kMat, kMat, s);
  e.add_particle(Vec3(0, 0, kRadius), Vec3::Zero(), kRadius);
  if (lock_rotation) e.lock_rotation(0);
  for (int i = 0; i < 20000; ++i) e.step();
  return e;
}
}  // namespace

TEST(SlidingThreshold, PullJustBelowHoldsJustAboveSlides) {
  const double w = 0.05, mu = 0.3;
  const auto m = model("jkr", w, "tsuji", 0.5, "mindlin", mu, "none", 1e-9, "none");
  const double dt = 2e-9;
  for (double frac : {0.97, 1.03}) {
    Engine e = sphere_on_floor(m, dt, true);
    auto c = e.contacts();
    ASSERT_EQ(c.size(), 1u);
    const double f_ne = c[0].normal_force.norm() * (c[0].normal_force[2] > 0 ? 1 : -1);
    const double fc = k::jkr_pulloff_force(kRadius, w);
    const double f_crit = k::sliding_limit(mu, f_ne, fc);
    // Ramp the pull over 2e4 steps (many tangential periods), then hold.
    const int ramp = 20000, hold = 20000;
    for (int i = 0; i < ramp + hold; ++i) {
      const double f = frac * f_crit * std::min(1.0, (i + 1.0) / ramp);
      e.set_external_force(0, Vec3(f, 0, 0));
      e.step();
    }
    c = e.contacts();
    ASSERT_EQ(c.size(), 1u) << frac;
    if (frac < 1) {
      EXPECT_LT(std::fabs(e.velocities()[0][0]), 1e-6) << "held below the limit";
      EXPECT_FALSE(c[0].flags & pack::kContactSliding);
      EXPECT_NEAR(c[0].tangential_force[0], -frac * f_crit, 1e-3 * f_crit);
    } else {
      // Net force (frac - 1) F_crit accelerates it: v ~ 0.03 F_crit t / m > 0.
      EXPECT_GT(e.velocities()[0][0], 0.5 * (frac - 1) * f_crit * hold * dt / e.mass(0));
      EXPECT_TRUE(c[0].flags & pack::kContactSliding);
    }
  }
}

TEST(RollingThreshold, TorqueJustBelowHoldsJustAboveRolls) {
  const double w = 0.05, xi = 5e-9;
  const auto m = model("jkr", w, "tsuji", 0.5, "mindlin", 0.5, "sds", xi, "none");
  const double dt = 2e-9;
  for (double frac : {0.97, 1.03}) {
    Engine e = sphere_on_floor(m, dt, false);
    auto c = e.contacts();
    ASSERT_EQ(c.size(), 1u);
    const double a0 = k::jkr_zero_load_radius(kRadius, w, k::effective_modulus(1e8, 0.3, 1e8, 0.3));
    const double fc = k::jkr_pulloff_force(kRadius, w);
    const double m_crit = k::rolling_limit(k::rolling_stiffness(fc, c[0].contact_radius, a0), xi);
    const int ramp = 40000, hold = 40000;
    for (int i = 0; i < ramp + hold; ++i) {
      const double t = frac * m_crit * std::min(1.0, (i + 1.0) / ramp);
      e.set_external_torque(0, Vec3(0, t, 0));
      e.step();
    }
    c = e.contacts();
    ASSERT_EQ(c.size(), 1u) << frac;
    if (frac < 1) {
      EXPECT_LT(std::fabs(e.angular_velocities()[0][1]) * kRadius, 1e-6);
      EXPECT_FALSE(c[0].flags & pack::kContactRolling);
      EXPECT_NEAR(c[0].rolling_torque[1], -frac * m_crit, 2e-3 * m_crit);
    } else {
      EXPECT_GT(e.angular_velocities()[0][1] * kRadius, 1e-5);  // rolling away
      EXPECT_TRUE(c[0].flags & pack::kContactRolling);
    }
  }
}

TEST(Checkpoint, ResumeIsBitIdentical) {
  const auto m = model("jkr", 0.05, "tsuji", 0.5, "mindlin", 0.3, "sds", 2e-9, "marshall");
  EngineSettings s;
  s.box_x = s.box_y = 20 * kRadius;
  s.dt = 5e-9;
  auto build = [&]() {
    Engine e(m, m, kMat, kMat, s);
    for (int q = 0; q < 40; ++q)
      e.add_particle(Vec3((q % 6 + 0.5) * 3 * kRadius, (q / 6 % 6 + 0.5) * 3 * kRadius,
                          kRadius * (1.2 + 2.5 * (q / 36) + 0.3 * (q % 3))),
                     Vec3(0.01 * (q % 5), -0.02 * (q % 3), -0.3), kRadius);
    return e;
  };
  Engine a = build();
  for (int i = 0; i < 4000; ++i) a.step();
  Engine b = build();
  for (int i = 0; i < 2000; ++i) b.step();
  std::stringstream ck;
  b.save(ck);
  Engine c = build();
  c.load(ck, "memory");
  for (int i = 0; i < 2000; ++i) c.step();
  ASSERT_EQ(a.size(), c.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.positions()[i], c.positions()[i]) << i;
    EXPECT_EQ(a.angular_velocities()[i], c.angular_velocities()[i]) << i;
  }
  EXPECT_GT(a.contacts().size(), 0u);
  std::stringstream bad("not a checkpoint");
  EXPECT_THROW(c.load(bad, "bad.ck"), pack::InputError);
  // A checkpoint of another format (here the one before the touching masks were stored
  // beside the contact states) is named as such, not as garbage.
  std::string old = ck.str();
  old[7] = '7';
  std::stringstream older(old);
  try {
    c.load(older, "old.ck");
    FAIL() << "an older format was read";
  } catch (const pack::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("old.ck: checkpoint of another dem-pack version (format 7"),
              std::string::npos) << e.what();
  }
}

// Work-skipping (Engine::update_frozen): a resting sphere far below the only moving one is
// frozen and holds still; a sphere landing on it is carried as by a rigid substrate; the
// frozen one wakes when the moving one comes within the depth, and at rest both freeze.
TEST(Freezing, BuriedRestingSphereFreezesCarriesItsNeighbourAndWakes) {
  EngineSettings s;
  s.periodic_xy = false;
  s.dt = 2e-9;
  // Strong adhesion and damping: the landing sphere sticks.
  const ContactModel m = model("jkr", 0.2, "tsuji", 0.05, "mindlin", 0.3, "sds", 2e-9, "marshall");
  Engine e(m, m, kMat, kMat, s);
  e.add_particle(Vec3(0, 0, kRadius), Vec3::Zero(), kRadius);
  for (int q = 0; q < 20000; ++q) e.step();  // settles onto the floor
  const double depth = 6 * kRadius, disp = 1e-4 * kRadius;
  e.add_particle(Vec3(0.1 * kRadius, 0, 12 * kRadius), Vec3(0, 0, -0.2), kRadius);
  EXPECT_EQ(e.update_frozen(depth, disp), 0u);  // first call: no displacement known yet
  for (int q = 0; q < 200; ++q) e.step();
  EXPECT_EQ(e.update_frozen(depth, disp), 1u);
  ASSERT_TRUE(e.frozen(0));
  EXPECT_FALSE(e.frozen(1));
  const Vec3 x0 = e.positions()[0];
  EXPECT_EQ(e.velocities()[0], Vec3::Zero());
  bool woke = false;
  for (int block = 0; block < 1500; ++block) {
    for (int q = 0; q < 200; ++q) e.step();
    if (!woke) {
      EXPECT_EQ(e.positions()[0], x0);  // not integrated while frozen
    }
    e.update_frozen(depth, disp);
    // Woken exactly when the moving sphere is within `depth` above it.
    if (!e.frozen(0)) woke = true;
    if (!woke) {
      EXPECT_GE(e.positions()[1][2] - depth, x0[2] - 1e-3 * kRadius);
    }
  }
  EXPECT_TRUE(woke);
  // The upper sphere stays on the lower one (adhesive contact), both at rest: frozen.
  EXPECT_NEAR(e.positions()[1][2] - e.positions()[0][2], 2 * kRadius, 0.05 * kRadius);
  EXPECT_EQ(e.frozen_count(), 2u);
  EXPECT_EQ(e.contacts().size(), 2u);  // floor-0 and 0-1 kept while frozen
  e.wake_all();
  EXPECT_EQ(e.frozen_count(), 0u);
  for (int q = 0; q < 2000; ++q) e.step();
  EXPECT_NEAR(e.positions()[1][2] - e.positions()[0][2], 2 * kRadius, 0.05 * kRadius);
  e.check_finite();
}

namespace {
// A deposition on the engine alone: 100 spheres dropped one every 100 steps from random
// points (fixed generator) into a periodic box of 5 x 5 cells, then 6000 steps more.
struct DropResult {
  std::vector<Vec3> x, w;
  std::size_t contacts = 0;
  std::int64_t rebuilds = 0;
};
DropResult drop(double skin_radii, int threads, std::vector<double> pair_cut = {},
                std::vector<double> particle_cut = {}, bool fixed = false) {
  const auto m = model("jkr", 0.05, "tsuji", 0.5, "mindlin", 0.3, "sds", 2e-9, "marshall");
  EngineSettings s;
  s.box_x = s.box_y = 12 * kRadius;
  s.dt = 5e-9;
  s.skin = skin_radii * kRadius;
  s.threads = threads;
  Engine e(m, m, kMat, kMat, s);
  e.set_parallel_threshold(0);  // a team of threads even while the box is nearly empty
  if (fixed) e.fix_thread_shares(pair_cut, particle_cut);
  std::uint64_t seed = 12345;
  auto uniform = [&]() {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(seed >> 11) * 0x1.0p-53;
  };
  for (int q = 0; q < 100; ++q) {
    e.add_particle(Vec3(uniform() * s.box_x, uniform() * s.box_y, kRadius * (4 + 4 * uniform())),
                   Vec3(0, 0, -0.5), kRadius);
    e.advance(100);
  }
  e.advance(6000);
  return {e.positions(), e.angular_velocities(), e.contacts().size(), e.rebuilds()};
}
}  // namespace

// The neighbour list is an optimisation: the Verlet skin (how often the list is rebuilt)
// and the thread count (how its rows are shared) must not change a single bit of the
// trajectory; a contact missed by a stale list would.
TEST(NeighbourList, SkinAndThreadsDoNotChangeTheTrajectory) {
  const DropResult ref = drop(0.1, 1);
  // The spheres have landed and touch (a snapshot of a bouncing layer: 16-25 contacts,
  // depending on the round-off of the contact law; none would mean nothing was tested).
  EXPECT_GT(ref.contacts, 10u);
  for (auto [skin, threads] : {std::pair{0.35, 1}, std::pair{0.1, 2}, std::pair{0.35, 2}}) {
    const DropResult r = drop(skin, threads);
    ASSERT_EQ(r.x.size(), ref.x.size());
    for (std::size_t i = 0; i < r.x.size(); ++i) {
      ASSERT_EQ(r.x[i], ref.x[i]) << "skin " << skin << " threads " << threads << " sphere " << i;
      ASSERT_EQ(r.w[i], ref.w[i]) << "skin " << skin << " threads " << threads << " sphere " << i;
    }
    if (skin > 0.1) {
      EXPECT_LT(r.rebuilds, ref.rebuilds);  // the larger skin is exercised
    }
  }
}

// Which thread integrates which sphere and computes which pair changes no bit either: the
// shares are rebalanced from timings while a run goes on, so lopsided fixed shares (a
// thread with a tenth of the pairs and nine tenths of the spheres, the reverse, three
// threads) must give the one-thread trajectory.
TEST(NeighbourList, ThreadSharesDoNotChangeTheTrajectory) {
  const DropResult ref = drop(0.1, 1);
  struct Case {
    int threads;
    std::vector<double> pair, particles;
  };
  for (const Case& c : {Case{2, {0, 0.1, 1}, {0, 0.9, 1}}, Case{2, {0, 0.9, 1}, {0, 0.1, 1}},
                        Case{3, {0, 0.2, 0.3, 1}, {0, 0.7, 0.8, 1}}, Case{2, {}, {}}}) {
    const DropResult r = drop(0.1, c.threads, c.pair, c.particles, true);
    ASSERT_EQ(r.x.size(), ref.x.size());
    for (std::size_t i = 0; i < r.x.size(); ++i) {
      ASSERT_EQ(r.x[i], ref.x[i]) << c.threads << " threads, sphere " << i;
      ASSERT_EQ(r.w[i], ref.w[i]) << c.threads << " threads, sphere " << i;
    }
  }
}

TEST(ThreadShares, RebalanceMovesHalfwayToEqualTimes) {
  // Equal shares, thread 1 three times slower: speeds 0.5 and 1/6, shares 3/4 and 1/4 at
  // equal times, halfway there 0.625 and 0.375.
  std::vector<double> cut = {0, 0.5, 1};
  rebalance_shares(cut, {1.0, 3.0});
  EXPECT_NEAR(cut[1], 0.625, 1e-15);
  EXPECT_EQ(cut[2], 1.0);
  // Equal times: the shares stay.
  rebalance_shares(cut, {2.0, 2.0});
  EXPECT_NEAR(cut[1], 0.625, 1e-15);
  // A thread that never finishes keeps a tenth of an equal share (here 0.05, then
  // normalised), never zero.
  for (int k = 0; k < 40; ++k) rebalance_shares(cut, {1.0, 1e9});
  EXPECT_GT(1 - cut[1], 0.04);
  EXPECT_LT(1 - cut[1], 0.06);
  // No measurement (a zero, a NaN, a count mismatch): unchanged.
  const std::vector<double> before = cut;
  rebalance_shares(cut, {0.0, 1.0});
  rebalance_shares(cut, {std::nan(""), 1.0});
  rebalance_shares(cut, {1.0, 1.0, 1.0});
  EXPECT_EQ(cut, before);
}

TEST(ThreadShares, FixedSharesAreChecked) {
  const auto m = model("jkr", 0.05, "tsuji", 0.5, "mindlin", 0.3, "sds", 2e-9, "marshall");
  EngineSettings s;
  s.box_x = s.box_y = 12 * kRadius;
  s.threads = 2;
  Engine e(m, m, kMat, kMat, s);
  EXPECT_NO_THROW(e.fix_thread_shares({0, 0.3, 1}, {}));
  EXPECT_THROW(e.fix_thread_shares({0, 1}, {}), InputError);            // one thread's worth
  EXPECT_THROW(e.fix_thread_shares({0, 0.6, 0.5}, {}), InputError);     // not ending at 1
  EXPECT_THROW(e.fix_thread_shares({}, {0, 0, 1}), InputError);         // an empty share
  EXPECT_THROW(e.fix_thread_shares({}, {0.1, 0.5, 1}), InputError);     // not from 0
}

// A sphere added far from every other joins the list without a rebuild; one added within
// reach of another (not touching) forces one.
TEST(NeighbourList, FarInjectionNeedsNoRebuildNearOneDoes) {
  const auto m = model("jkr", 0.05, "tsuji", 0.5, "mindlin", 0.3, "sds", 2e-9, "marshall");
  EngineSettings s;
  s.box_x = s.box_y = 40 * kRadius;
  s.gravity = Vec3::Zero();
  s.dt = 5e-9;
  Engine e(m, m, kMat, kMat, s);
  for (int q = 0; q < 80; ++q)  // a layer at rest just on the floor (no overlap), 4 r_p apart
    e.add_particle(Vec3((q % 10 + 0.5) * 4 * kRadius, (q / 10 + 0.5) * 4 * kRadius, kRadius), Vec3::Zero(), kRadius);
  e.step();
  const std::int64_t built = e.rebuilds();
  e.add_particle(Vec3(20 * kRadius, 20 * kRadius, 30 * kRadius), Vec3::Zero(), kRadius);
  e.step();
  EXPECT_EQ(e.rebuilds(), built);
  // 2.05 r_p above a sphere of the layer: inside the list's cutoff, not in contact.
  e.add_particle(Vec3(2 * kRadius, 2 * kRadius, 3.05 * kRadius), Vec3::Zero(), kRadius);
  e.step();
  EXPECT_EQ(e.rebuilds(), built + 1);
  EXPECT_TRUE(e.contacts().empty());  // nothing touches: only the list was at stake
}

// The top of the pile is that of the spheres held by the floor through contacts: a pair that
// touches in flight (a rebounder that caught a falling sphere) does not lift it, whereas the
// same pair resting on the pile does.
TEST(PileTop, SpheresTouchingInFlightAreNotThePile) {
  const auto m = model("jkr", 0.05, "tsuji", 0.5, "mindlin", 0.3, "sds", 2e-9, "marshall");
  EngineSettings s;
  s.box_x = s.box_y = 20 * kRadius;
  s.gravity = Vec3::Zero();
  s.dt = 5e-9;
  const double touch = 1.999 * kRadius;  // centre distance of two touching spheres
  // `count` touching spheres stacked upwards from centre height z.
  auto column = [&](Engine& e, double x, double z, int count) {
    for (int q = 0; q < count; ++q) e.add_particle(Vec3(x, x, z + q * touch), Vec3::Zero(), kRadius);
  };
  const double z_floor = 0.999 * kRadius;  // touching the floor
  Engine e(m, m, kMat, kMat, s);
  column(e, 5 * kRadius, z_floor, 2);       // two on the floor
  column(e, 12 * kRadius, 30 * kRadius, 2);  // a pair in flight
  e.step();
  ASSERT_EQ(e.contacts().size(), 3u);  // floor-0, 0-1, 2-3
  EXPECT_NEAR(e.pile_top(), z_floor + touch + kRadius, 1e-3 * kRadius);
  EXPECT_EQ(e.held_by_floor(), (std::vector<std::uint8_t>{1, 1, 0, 0}));
  // The same pair once it rests on the pile: now it is its top.
  Engine f(m, m, kMat, kMat, s);
  column(f, 5 * kRadius, z_floor, 4);
  f.step();
  ASSERT_EQ(f.contacts().size(), 4u);
  EXPECT_NEAR(f.pile_top(), z_floor + 3 * touch + kRadius, 1e-3 * kRadius);
}

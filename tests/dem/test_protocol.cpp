// Tests of the configuration layer (derivations, soft-contact rule, time-step refusal,
// messages), the deposition protocol (determinism across thread counts, checkpoint
// resume, stability sweep), the equilibrium diagram against short DEM runs, and the
// LAMMPS emitter.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <unistd.h>

#include "core/errors.h"
#include "dem/config.h"
#include "dem/contact_kernels.h"
#include "dem/deposition.h"
#include "dem/equilibrium.h"
#include "dem/lammps_emit.h"

namespace k = pack::dem::kernel;
using namespace pack::dem;
using pack::Vec3;

namespace {
std::string tmpdir(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("dem_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(p);
  return p.string();
}
DemConfig small(int n) {
  DemConfig c;
  c.n = n;
  c.ad = 8.0;
  c.mu = 0.3;
  c.a0_max_radii = 0.05;  // softer than the default: these tests check the protocol, fast
  return c;
}
}  // namespace

TEST(Config, AdDerivesWorkOfAdhesionAndSaysSo) {
  DemConfig c;
  c.set("Ad", "8", "--Ad");
  c.set("mu", "0.01", "--mu");
  const Derived d = derive(c);
  // w = Ad 2 rho_p U0^2 R = 8 * 2 * 2500 * 0.25 * 2.5e-6.
  EXPECT_NEAR(d.work_adhesion, 8 * 2 * 2500 * 0.25 * 2.5e-6, 1e-15);
  EXPECT_NEAR(d.ad, 8, 1e-12);
  ASSERT_FALSE(d.notes.empty());
  EXPECT_NE(d.notes[0].find("derived from Ad = 8"), std::string::npos);
}

TEST(Config, PhysicsReferenceValuesOfAd) {
  // PHYSICS.md: rho 2500, U0 0.5: r_p = 1 um, w = 30 mJ/m^2 -> Ad = 48; 50 um -> 0.96.
  DemConfig c;
  c.work_adhesion = 0.03;
  c.r_p = 1e-6;
  EXPECT_NEAR(derive(c).ad, 48, 1e-9);
  c.r_p = 50e-6;
  EXPECT_NEAR(derive(c).ad, 0.96, 1e-12);
}

TEST(Config, SoftContactRuleKeepsA0AtTheCapAndNeverAboveRealStiffness) {
  DemConfig c;
  c.ad = 48.0;
  const Derived d = derive(c);
  EXPECT_NEAR(d.a0_radii, c.a0_max_radii, 1e-9);
  EXPECT_LT(d.youngs_modulus, c.youngs_modulus_real);
  EXPECT_TRUE(d.warnings.empty());
  // A tiny Ad needs no softening beyond the cap: a0 at the real modulus is already small
  // and the rule can only soften, never stiffen beyond E_real.
  c.ad = 1e-9;
  c.a0_max_radii = 1e-6;
  EXPECT_DOUBLE_EQ(derive(c).youngs_modulus, c.youngs_modulus_real);
}

TEST(Config, ExplicitSoftModulusWarnsAboutA0) {
  // The LAMMPS run: E = 5 MPa, r_p = 5 um, Ad = 48 -> a0 = 0.34 r_p: too soft.
  DemConfig c;
  c.ad = 48.0;
  c.youngs_modulus = 5e6;
  c.poisson = 0.3;
  const Derived d = derive(c);
  EXPECT_NEAR(d.a0_radii, 0.34, 0.03);
  ASSERT_FALSE(d.warnings.empty());
  EXPECT_NE(d.warnings[0].find("soft contacts"), std::string::npos);
}

TEST(Config, TooLargeTimeStepIsRefusedBeforeTheRun) {
  DemConfig c = small(10);
  c.dt = 1e-6;
  try {
    derive(c);
    FAIL();
  } catch (const pack::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("too large"), std::string::npos) << e.what();
  }
}

TEST(Config, UnknownKeyAndBadValueMessagesNameThePlace) {
  DemConfig c;
  try {
    c.set("mu_f", "0.1", "run.cfg:3");
    FAIL();
  } catch (const pack::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("run.cfg:3: unknown key 'mu_f' (known: n r_p"), std::string::npos);
  }
  try {
    c.set("mu", "abc", "--mu");
    FAIL();
  } catch (const pack::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--mu: 'mu' expects a number, found 'abc'"), std::string::npos);
  }
  const std::string dir = tmpdir("cfg");
  std::ofstream(dir + "/bad.cfg") << "# comment\nmu = 0.1\nAd 8\n";
  try {
    c.read_file(dir + "/bad.cfg");
    FAIL();
  } catch (const pack::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.cfg:3: expected 'key = value'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(c.read_file(dir + "/missing.cfg"), pack::MissingInputError);
  std::filesystem::remove_all(dir);
}

TEST(Deposition, InjectsOnScheduleWithoutOverlapAndRecordsMetadata) {
  DemConfig c = small(20);
  Deposition run(c);
  const std::int64_t per = static_cast<std::int64_t>(run.derived().interval / run.derived().dt);
  run.advance(5 * per + per / 2);  // sphere k is due at k * interval: 0..5 are in
  EXPECT_EQ(run.inserted(), 6);
  for (std::size_t i = 0; i < run.engine().size(); ++i) {
    EXPECT_LE(run.engine().positions()[i][2], run.derived().height + 1e-12);
    for (std::size_t j = i + 1; j < run.engine().size(); ++j)
      EXPECT_GT((run.engine().positions()[i] - run.engine().positions()[j]).norm(), 2 * c.r_p);
  }
  const pack::Snapshot s = run.snapshot();
  EXPECT_EQ(s.metadata.at("Ad"), "8");
  EXPECT_EQ(s.metadata.at("seed"), "1");
  EXPECT_EQ(s.metadata.at("stop_reason"), "running");
  EXPECT_EQ(s.metadata.at("model.normal"), "jkr");
  EXPECT_TRUE(s.metadata.count("a0_over_rp"));
  EXPECT_TRUE(s.metadata.count("version"));
  EXPECT_TRUE(s.has_contacts);
}

TEST(Deposition, BitIdenticalOnOneAndTwoThreads) {
  std::vector<Vec3> pos[2], vel[2];
  for (int t = 0; t < 2; ++t) {
    DemConfig c = small(40);
    c.threads = t + 1;
    c.height_radii = 2;
    c.interval = 1e-6;  // dense stream so that contacts form within the test's steps
    Deposition run(c);
    run.engine().set_parallel_threshold(0);  // thread even this small system
    run.advance(3000);
    pos[t] = run.engine().positions();
    vel[t] = run.engine().angular_velocities();
    if (t == 0) {
      EXPECT_GE(run.engine().contacts().size(), 2u);
    }
  }
  ASSERT_EQ(pos[0].size(), pos[1].size());
  for (std::size_t i = 0; i < pos[0].size(); ++i) {
    EXPECT_EQ(pos[0][i], pos[1][i]) << i;
    EXPECT_EQ(vel[0][i], vel[1][i]) << i;
  }
}

TEST(Deposition, CheckpointResumesBitIdentically) {
  const std::string dir = tmpdir("ck");
  DemConfig c = small(30);
  c.height_radii = 4;
  c.interval = 1e-6;
  Deposition a(c);
  a.advance(8000);
  Deposition b(c);
  b.advance(5000);
  b.save_checkpoint(dir + "/run.ck");
  Deposition r(c);
  r.resume(dir + "/run.ck");
  r.advance(3000);
  EXPECT_GT(a.engine().contacts().size(), 0u);
  ASSERT_EQ(a.engine().size(), r.engine().size());
  EXPECT_EQ(a.inserted(), r.inserted());
  for (std::size_t i = 0; i < a.engine().size(); ++i) EXPECT_EQ(a.engine().positions()[i], r.engine().positions()[i]);
  // A checkpoint of other inputs is refused.
  DemConfig other = c;
  other.mu = 0.1;
  Deposition o(other);
  EXPECT_THROW(o.resume(dir + "/run.ck"), pack::InputError);
  std::filesystem::remove_all(dir);
}

// Freezing (freeze_depth > 0) keeps the run deterministic: 1 and 2 threads agree bit for
// bit, and a checkpoint taken while spheres are frozen resumes bit-identically.
TEST(Deposition, FreezingIsDeterministicAndResumesBitIdentically) {
  const std::string dir = tmpdir("freeze");
  DemConfig c = small(60);  // a narrow column, so that the pile is several layers deep
  c.side_radii = 6;
  c.height_radii = 20;
  c.interval = 4e-6;
  c.ad = 40.0;
  c.restitution = 0.1;
  c.freeze_depth = 2;
  c.freeze_displacement = 0.02;  // coarse, so that spheres freeze within the test's steps
  c.check_every = 100;
  std::vector<Vec3> pos[3];
  std::size_t frozen[3] = {0, 0, 0};
  for (int t = 0; t < 3; ++t) {
    DemConfig ct = c;
    ct.threads = t == 1 ? 2 : 1;
    Deposition run(ct);
    run.engine().set_parallel_threshold(0);
    if (t < 2) {
      run.advance(64000);
      frozen[t] = run.engine().frozen_count();
      run.advance(4000);
    } else {  // resume from a checkpoint written at step 64000
      Deposition first(ct);
      first.advance(64000);
      first.save_checkpoint(dir + "/run.ck");
      run.resume(dir + "/run.ck");
      frozen[t] = run.engine().frozen_count();
      run.advance(4000);
    }
    pos[t] = run.engine().positions();
  }
  EXPECT_GT(frozen[0], 0u);  // the test exercises frozen spheres
  EXPECT_EQ(frozen[0], frozen[1]);
  EXPECT_EQ(frozen[0], frozen[2]);
  for (int t = 1; t < 3; ++t) {
    ASSERT_EQ(pos[0].size(), pos[t].size());
    for (std::size_t i = 0; i < pos[0].size(); ++i) EXPECT_EQ(pos[0][i], pos[t][i]) << t << " " << i;
  }
  std::filesystem::remove_all(dir);
}

TEST(Deposition, StopsAtRestAndSaysWhich) {
  // Few spheres, strong adhesion and strong damping: they stick and come to rest quickly.
  // (With e = 0.7 they bounce off the floor: the rebound speed 0.7 U0 exceeds the JKR
  // critical sticking speed at this a0.)
  DemConfig c = small(6);
  c.ad = 40.0;
  c.restitution = 0.1;
  c.height_radii = 6;
  c.interval = 5e-6;
  c.check_every = 500;
  c.max_steps = 400000;
  Deposition run(c);
  const StopReason r = run.run([](const Deposition&) {});
  EXPECT_EQ(r, StopReason::AtRest) << stop_reason_name(r);
  const auto e = run.engine().energy();
  EXPECT_LT(e.max_speed, c.rest_speed * c.u0);
  EXPECT_EQ(run.snapshot().metadata.at("stop_reason"), "at rest");
  for (const auto& p : run.engine().positions()) EXPECT_GT(p[2], 0);
}

#include "stability_case.h"

TEST(Stability, CornersOfTheSweep) {
  for (double mu : {1e-5, 10.0})
    for (double ad : {0.05, 50.0}) pack::dem::testing::stability_case(mu, ad, 10000);
}

TEST(EquilibriumDiagram, StaticLinesKnownValues) {
  // Sliding: F/F_C = 2 mu / (sin - mu cos); at 90 degrees 2 mu; below tan(theta) = mu never.
  EXPECT_NEAR(sliding_equilibrium_force(std::numbers::pi / 2, 0.1), 0.2, 1e-15);
  EXPECT_TRUE(std::isinf(sliding_equilibrium_force(0.05, 0.1)));
  // Rolling at 90 degrees: P = 0, (a/a0)^1.5 = 1 -> F/F_C = 4 xi/r_p.
  EXPECT_NEAR(rolling_equilibrium_force(std::numbers::pi / 2, 1e-3), 4e-3, 1e-15);
  const double th = 0.5, xi = 4e-4;
  const double f = rolling_equilibrium_force(th, xi);
  EXPECT_NEAR(f * std::sin(th), 4 * xi * 0.5 * (1 + std::sqrt(1 + f * std::cos(th))), 1e-14);
}

namespace {
// A sphere on a fixed sphere at angle theta under a vertical force F (ramped), both from
// the contact law of the module. Returns the change of the contact angle (rad) and the
// threshold flags seen.
struct PairOutcome {
  double angle_change = 0;
  std::uint32_t flags = 0;
};
PairOutcome pair_statics(double theta, double f_over_fc, double mu, double xi) {
  const double r = 5e-6, w = 0.05;
  const Material mat{1e8, 0.3, 2500};
  auto model = ContactModel(make_part(Mechanism::Normal, "jkr", {{"w", w}}),
                            make_part(Mechanism::Damping, "tsuji", {{"e", 0.3}}),
                            make_part(Mechanism::Sliding, "mindlin", {{"mu", mu}}),
                            make_part(Mechanism::Rolling, "sds", {{"xi_crit", xi}}),
                            make_part(Mechanism::Twisting, "marshall"));
  EngineSettings s;
  s.periodic_xy = false;
  s.floor = false;
  s.gravity = Vec3::Zero();
  s.dt = 1e-8;
  Engine e(model, model, mat, mat, s);
  const double r_eff = 0.5 * r, e_eff = k::effective_modulus(1e8, 0.3, 1e8, 0.3);
  const double fc = k::jkr_pulloff_force(r_eff, w), a0 = k::jkr_zero_load_radius(r_eff, w, e_eff);
  const double dc = k::jkr_pulloff_distance(a0, r_eff);
  const double p = f_over_fc * std::cos(theta);
  const double y = 0.5 * (1 + std::sqrt(1 + p));
  const double delta = k::jkr_overlap(a0 * std::pow(y, 2.0 / 3.0), a0, dc);
  const double dist = 2 * r - delta;
  e.add_particle(Vec3::Zero(), Vec3::Zero(), r, Vec3::Zero(), true);
  e.add_particle(dist * Vec3(std::sin(theta), 0, std::cos(theta)), Vec3::Zero(), r);
  // Settle the contact unloaded, then ramp the force.
  for (int i = 0; i < 5000; ++i) e.step();
  const int ramp = 30000, hold = 20000;
  PairOutcome out;
  for (int i = 0; i < ramp + hold; ++i) {
    e.set_external_force(1, Vec3(0, 0, -f_over_fc * fc * std::min(1.0, (i + 1.0) / ramp)));
    e.step();
    for (const auto& c : e.contacts()) out.flags |= c.flags;
  }
  const Vec3 x = e.positions()[1];
  out.angle_change = std::fabs(std::atan2(x[0], x[2]) - theta);
  return out;
}
}  // namespace

TEST(EquilibriumDiagram, DemAgreesOnBothSidesOfRollingAndSlidingLines) {
  const double th = 30 * std::numbers::pi / 180, xi = 2e-9, r = 5e-6;
  // mu = 0.3: the rolling line lies far below the sliding line -> rolling decides.
  const double f_roll = rolling_equilibrium_force(th, xi / r);
  ASSERT_LT(f_roll, sliding_equilibrium_force(th, 0.3));
  auto hold = pair_statics(th, 0.8 * f_roll, 0.3, xi);
  EXPECT_LT(hold.angle_change, 1e-3);
  auto roll = pair_statics(th, 1.25 * f_roll, 0.3, xi);
  EXPECT_GT(roll.angle_change, 1e-2);
  EXPECT_TRUE(roll.flags & pack::kContactRolling);
  // mu = 1e-4: the sliding line lies below the rolling line -> sliding decides.
  const double f_slide = sliding_equilibrium_force(th, 1e-4);
  ASSERT_LT(f_slide, f_roll);
  auto hold2 = pair_statics(th, 0.8 * f_slide, 1e-4, xi);
  EXPECT_LT(hold2.angle_change, 1e-3);
  auto slide = pair_statics(th, 1.25 * f_slide, 1e-4, xi);
  EXPECT_GT(slide.angle_change, 1e-2);
  EXPECT_TRUE(slide.flags & pack::kContactSliding);
}

TEST(EquilibriumDiagram, WritesDataAndGnuplotScript) {
  const std::string dir = tmpdir("eq");
  DemConfig c;
  const auto files = write_equilibrium_diagram(dir, c, false);
  ASSERT_EQ(files.size(), 2u);
  std::ifstream in(dir + "/equilibrium.csv");
  std::string line, header;
  while (std::getline(in, line) && line[0] == '#') {}
  header = line;
  EXPECT_NE(header.find("rolling_rp_1um"), std::string::npos) << header;
  EXPECT_NE(header.find("sliding_mu_1e-04"), std::string::npos) << header;
  EXPECT_THROW(write_equilibrium_diagram(dir, c, false), pack::OutputError);  // no --force
  std::filesystem::remove_all(dir);
}

TEST(LammpsEmit, WritesGranularInputWithSameInsertion) {
  const std::string dir = tmpdir("lmp");
  DemConfig c = small(5);
  const Derived d = derive(c);
  emit_lammps(dir, c, d, false);
  std::ifstream in(dir + "/in.deposit");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  EXPECT_NE(s.find("pair_style granular"), std::string::npos);
  EXPECT_NE(s.find("jkr "), std::string::npos);
  EXPECT_NE(s.find("tangential mindlin NULL 1.0 0.3"), std::string::npos);
  EXPECT_NE(s.find("rolling sds"), std::string::npos);
  EXPECT_NE(s.find("twisting marshall"), std::string::npos);
  EXPECT_NE(s.find("fix floor all wall/gran granular"), std::string::npos);
  // gamma = w / 2 in the jkr keyword.
  EXPECT_NE(s.find(" " + pack::format_exact(0.5 * d.work_adhesion) + " damping tsuji"), std::string::npos);
  // Same first position as the deposition's attempt 0 for sphere 0.
  const double x0 = d.box_side * hash_uniform(c.seed, 0, 0, 0);
  EXPECT_NE(s.find("create_atoms 1 single " + pack::format_exact(x0)), std::string::npos);
  std::size_t count = 0, pos = 0;
  while ((pos = s.find("create_atoms", pos)) != std::string::npos) ++count, ++pos;
  EXPECT_EQ(count, 5u);
  std::filesystem::remove_all(dir);
}

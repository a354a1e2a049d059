// Known-answer tests of the reduced-stiffness law (src/dem/README.md, "Reduced
// stiffness"): a sphere hitting a fixed sphere at stiffness reduction f must be captured
// or rebound as the real material (f = 1) does, with the same normal restitution,
// tangential velocity ratio and spin within 0.02. Head-on impacts keep them at every f
// (the law makes the JKR collision similar); oblique ones lose accuracy as the longer
// contact feels the curvature of the target (error ~ f^0.45): the tests state the range
// where 0.02 holds, which is what the default f = 100 rests on.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/errors.h"
#include "dem/contact_kernels.h"
#include "dem/impact.h"

namespace k = pack::dem::kernel;
using pack::dem::ImpactOutcome;
using pack::dem::ImpactSetup;
using pack::dem::simulate_impact;

namespace {
constexpr double kU0 = 0.5;  // m/s, the paper's injection speed
const std::vector<double> kSpeeds = {0.1, 0.2, 0.4, 0.7, 1.0, 1.4, 2.0, 2.8, 3.8, 5.0};  // x U0

// Largest difference of the outcome between f and the real material over the speeds up to
// `max_u0` x U0; -1 if capture and rebound disagree at any of them.
double worst(double w, double mu, double angle_deg, double f, double max_u0) {
  double dev = 0;
  for (double vu : kSpeeds) {
    if (vu > max_u0 + 1e-12) continue;
    ImpactSetup s;
    s.work_adhesion = w;
    s.mu_f = mu;
    s.speed = vu * kU0;
    s.angle = angle_deg * std::numbers::pi / 180;
    const ImpactOutcome real = simulate_impact(s);
    s.reduction.factor = f;
    const ImpactOutcome red = simulate_impact(s);
    if (red.captured != real.captured) return -1;
    dev = std::max({dev, std::fabs(red.normal_restitution - real.normal_restitution),
                    std::fabs(red.tangential_ratio - real.tangential_ratio), std::fabs(red.spin - real.spin)});
  }
  return dev;
}
}  // namespace

TEST(ReducedStiffness, HeadOnImpactsKeepCaptureAndRestitutionAtEveryFactor) {
  // Ad = 8 and 48 at r_p = 1 um (w = 5 and 30 mJ/m^2).
  for (double w : {0.005, 0.03})
    for (double f : {10.0, 100.0, 1000.0}) {
      const double d = worst(w, 0.3, 0, f, 5.0);
      EXPECT_GE(d, 0) << "capture differs: w=" << w << " f=" << f;
      EXPECT_LT(d, 0.02) << "w=" << w << " f=" << f;
    }
}

TEST(ReducedStiffness, HeadOnImpactsBothCaptureAndRebound) {
  // The speeds above span the sticking threshold, so the test exercises both outcomes.
  ImpactSetup s;
  s.speed = 0.1 * kU0;
  EXPECT_TRUE(simulate_impact(s).captured);
  s.speed = 2 * kU0;
  const ImpactOutcome o = simulate_impact(s);
  EXPECT_FALSE(o.captured);
  EXPECT_GT(o.normal_restitution, 0.3);
  EXPECT_LT(o.normal_restitution, 0.5);  // below the Hertz value e = 0.5: adhesion takes some
}

TEST(ReducedStiffness, ObliqueImpactsWithinTwoPercentWhereTheLawHolds) {
  for (double w : {0.005, 0.03})
    for (double mu : {0.01, 0.3, 10.0})
      for (double ang : {30.0, 45.0, 60.0}) {
        // f = 10: every speed up to 5 U0.
        double d = worst(w, mu, ang, 10, 5.0);
        EXPECT_GE(d, 0) << w << " " << mu << " " << ang;
        EXPECT_LT(d, 0.02) << "f=10 w=" << w << " mu=" << mu << " angle=" << ang;
        // f = 100 (the default): up to U0, the fastest impact of the deposition (a sphere
        // lands at sqrt(U0^2 + 2 g H), 1.0003 U0 at r_p = 1 um).
        d = worst(w, mu, ang, 100, 1.0);
        EXPECT_GE(d, 0) << w << " " << mu << " " << ang;
        EXPECT_LT(d, 0.02) << "f=100 w=" << w << " mu=" << mu << " angle=" << ang;
      }
}

TEST(ReducedStiffness, TheLawFailsBeyondItsRange) {
  // The limits above are real limits: at 60 degrees and 5 U0 the error exceeds 0.02 for
  // f = 100, and already at U0 for f = 1000 (which is why the default is 100; capture and
  // rebound still agree there).
  EXPECT_GT(worst(0.03, 0.3, 60, 100, 5.0), 0.02);
  EXPECT_GT(worst(0.03, 0.3, 60, 1000, 1.0), 0.02);
}

TEST(ReducedStiffness, PlainSofteningChangesTheOutcome) {
  // Softening E without scaling w raises the JKR velocity scale: at f = 100 a head-on
  // impact at U0 loses far more of its speed than the real material's (the bias the
  // scaling law removes).
  ImpactSetup s;
  s.speed = kU0;
  const ImpactOutcome real = simulate_impact(s);
  s.reduction.factor = 100;
  s.reduction.scale_adhesion = false;
  const ImpactOutcome soft = simulate_impact(s);
  EXPECT_GT(std::fabs(soft.normal_restitution - real.normal_restitution), 0.05);
}

TEST(ReducedStiffness, PulloffWorkAndVelocityScaleAreKept) {
  // W = Integral of F over the tension tail = c F_C delta_C (tests/dem/test_engine.cpp):
  // under the law F_C ~ f^(-2/5) and delta_C ~ f^(2/5), so W and v_J are unchanged.
  const double r_eff = 0.5e-6, w = 0.03, e_eff = k::effective_modulus(70e9, 0.17, 70e9, 0.17);
  auto tail_work = [&](double ww, double ee) {
    const double fc = k::jkr_pulloff_force(r_eff, ww), a0 = k::jkr_zero_load_radius(r_eff, ww, ee);
    const double dc = k::jkr_pulloff_distance(a0, r_eff);
    // Integrate -F along the stable branch from delta = 0 down to -delta_C (midpoint rule).
    const int n = 200000;
    double work = 0;
    for (int i = 0; i < n; ++i) {
      const double d = -dc * (i + 0.5) / n;
      work -= k::jkr_force(k::jkr_contact_radius(d, a0, dc), a0, fc) * dc / n;
    }
    return std::make_pair(work, fc * dc);
  };
  const auto real = tail_work(w, e_eff);
  for (double f : {10.0, 100.0, 1000.0}) {
    const auto red = tail_work(k::reduced_work_of_adhesion(w, f), e_eff / f);
    EXPECT_NEAR(red.first / real.first, 1.0, 1e-9) << f;
    EXPECT_NEAR(red.second / real.second, 1.0, 1e-12) << f;
    EXPECT_NEAR(k::reduced_work_of_adhesion(w, f), w * std::pow(f, -0.4), 1e-18);
  }
}

TEST(ReducedStiffness, CapturedSphereRollsAsFarAsTheRealOneOnlyWithRestingResistances) {
  // After a capture the sphere rolls on the target at the real speed over real distances:
  // the rolling work it must lose is the real material's only if resting contacts resist
  // with the real F_C (the default law). Under the earlier law (every resistance scaled
  // with F_C,sim = F_C f^(-2/5)) it rolls several times further. r_p = 1 um, w = 30 mJ/m^2
  // (Ad = 48), mu_f = 10 (rolling-dominated), oblique captures at 40 and 60 degrees.
  double worst_new = 0, worst_old = 0;
  for (double angle : {40.0, 60.0})
    for (double v : {0.1, 0.2}) {
      ImpactSetup s;
      s.work_adhesion = 0.03;
      s.mu_f = 10;
      s.speed = v;
      s.angle = angle * std::numbers::pi / 180;
      s.follow_capture = 100;
      const ImpactOutcome real = simulate_impact(s);
      ASSERT_TRUE(real.captured) << angle << " deg, " << v << " m/s";
      for (double f : {10.0, 100.0}) {
        s.reduction.factor = f;
        s.similarity = false;
        const ImpactOutcome now = simulate_impact(s);
        s.similarity = true;
        const ImpactOutcome old = simulate_impact(s);
        ASSERT_TRUE(now.captured && old.captured);
        worst_new = std::max(worst_new, std::fabs(now.swept_angle - real.swept_angle));
        worst_old = std::max(worst_old, std::fabs(old.swept_angle - real.swept_angle));
      }
      s.reduction.factor = 1;
    }
  std::printf("post-capture rolling angle, largest difference from f = 1: %.4f rad (resting "
              "resistances), %.4f rad (earlier law)\n", worst_new, worst_old);
  EXPECT_LT(worst_new, 0.01);
  EXPECT_GT(worst_old, 0.05);
}

// The time step of the collision (ImpactSetup::dt), which bench_dem --impacts-dt uses to
// measure what a packing's step does to one collision.
TEST(ImpactTimeStep, ElasticHertzImpactKeepsItsClosedFormsAtACoarseStep) {
  // No adhesion, no damping: e_n = 1 and the contact lasts the Hertz time (m_eff = m for a
  // sphere on a fixed sphere, R = r/2) to within the step's discretisation.
  ImpactSetup s;
  s.work_adhesion = 0;
  s.restitution = 1;
  s.mu_f = 0;
  s.speed = kU0;
  const double r = s.radius, m = s.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double tc = k::hertz_contact_time(m, 0.5 * r, k::effective_modulus(70e9, 0.17, 70e9, 0.17), s.speed);
  for (double steps : {200.0, 40.0, 20.0}) {
    s.dt = tc / steps;
    const ImpactOutcome o = simulate_impact(s);
    ASSERT_FALSE(o.captured) << steps;
    EXPECT_NEAR(o.normal_restitution, 1.0, 2.0 / (steps * steps)) << steps;
    EXPECT_NEAR(o.contact_time, tc, 1.01 * s.dt) << steps;
  }
}

TEST(ImpactTimeStep, ConvergesAndRefusesAStepAboveHalfTheContact) {
  // The adhesive, damped impact at U0 (Ad = 48 at r_p = 1 um) approaches the reference
  // (1/200 of the contact time) as the step shrinks; a step too large is an input error.
  ImpactSetup s;
  s.speed = kU0;
  s.reduction.factor = 100;
  const double ref = simulate_impact(s).normal_restitution;
  const double tc = k::hertz_contact_time(s.density * 4.0 / 3.0 * std::numbers::pi * 1e-18, 0.5e-6,
                                          k::effective_modulus(0.7e9, 0.17, 0.7e9, 0.17), s.speed);
  double previous = 1;
  for (double steps : {10.0, 40.0, 160.0}) {
    s.dt = tc / steps;
    const double dev = std::fabs(simulate_impact(s).normal_restitution - ref);
    EXPECT_LT(dev, previous) << steps;
    previous = dev;
  }
  EXPECT_LT(previous, 0.005);
  s.dt = -1e-9;
  EXPECT_THROW(simulate_impact(s), pack::InputError);
  s.dt = 100 * tc;
  EXPECT_THROW(simulate_impact(s), pack::InputError);
}

// The time-step rule (src/dem/README.md, "Time step"): the error of a step on the
// collisions of one material, and the largest ladder step within the tolerance.
namespace {
using pack::dem::choose_time_step;
using pack::dem::TimeStepChoice;
using pack::dem::TimeStepError;

// Silica at r_p = 1 um and f = 100, as dem-pack runs every Ad >= 0.16.
ImpactSetup silica(double w, double mu) {
  ImpactSetup s;
  s.work_adhesion = w;
  s.mu_f = mu;
  s.reduction.factor = 100;
  return s;
}
constexpr double kRayleigh = 1.0042764718994103e-08;  // t_R of silica at f = 100, r_p = 1 um
}  // namespace

TEST(TimeStepRule, ErrorShrinksWithTheStep) {
  // The strongest adhesion of the paper's range (Ad 48): at 0.15 t_R the snap-off of the
  // neck is resolved by whole steps (error ~0.03), at 0.05 t_R it is below 0.01.
  const TimeStepError err(silica(0.03, 10), kU0);
  const double coarse = err(0.15 * kRayleigh), fine = err(0.05 * kRayleigh);
  EXPECT_GT(coarse, 0.02);
  EXPECT_LT(fine, 0.01);
  EXPECT_GT(fine, 0);  // a different step is a different integration
}

TEST(TimeStepRule, TakesTheLargestLadderStepWithinTheTolerance) {
  for (double w : {0.03, 0.005, 0.0006}) {
    const ImpactSetup m = silica(w, 0.3);
    const double cap = 1.46e-9;  // t_c/30 of this material at the landing speed
    const TimeStepChoice c = choose_time_step(m, kU0, kRayleigh, cap);
    ASSERT_TRUE(c.met) << w;
    EXPECT_LE(c.error, pack::dem::kTimeStepTolerance) << w;
    EXPECT_LE(c.dt, cap) << w;
    // Every larger step of the ladder (capped) was refused: its error exceeds the tolerance.
    const TimeStepError err(m, kU0);
    EXPECT_NEAR(err(c.dt), c.error, 1e-15) << w;
    for (double f : pack::dem::kTimeStepLadder) {
      const double dt = std::min(f * kRayleigh, cap);
      if (dt > c.dt * (1 + 1e-12)) EXPECT_GT(err(dt), pack::dem::kTimeStepTolerance) << w << " " << f;
    }
  }
  // Weak adhesion (w = 0.6 mJ/m^2, Ad ~1) is resolved at the cap itself, t_c/30.
  EXPECT_DOUBLE_EQ(choose_time_step(silica(0.0006, 0.3), kU0, kRayleigh, 1.46e-9).dt, 1.46e-9);
}

TEST(TimeStepRule, AnUnreachableToleranceTakesTheSmallestStepAndSaysSo) {
  const TimeStepChoice c = choose_time_step(silica(0.03, 0.3), kU0, kRayleigh, 1.46e-9, 1e-9);
  EXPECT_FALSE(c.met);
  EXPECT_DOUBLE_EQ(c.dt, 0.05 * kRayleigh);
  EXPECT_EQ(c.tried, 5);
  EXPECT_THROW(choose_time_step(silica(0.03, 0.3), kU0, kRayleigh, 0.0), pack::InputError);
  EXPECT_THROW(TimeStepError(silica(0.03, 0.3), kU0)(-1e-9), pack::InputError);
}

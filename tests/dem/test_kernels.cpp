// Known-answer tests of the contact-law kernels against the closed forms of src/dem/README.md
// ("JKR contact") and Marshall 2009, and of the part registry / composition rules.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/errors.h"
#include "core/tolerances.h"
#include "dem/contact_kernels.h"
#include "dem/contact_model.h"

namespace k = pack::dem::kernel;
using pack::dem::Mechanism;

namespace {
// Silica-like pair: r_p = 1 um, w = 30 mJ/m^2, E = 70 GPa, nu = 0.17 (src/dem/README.md).
constexpr double kR = 0.5e-6;  // reduced radius of two equal spheres
constexpr double kW = 0.03;
const double kE = k::effective_modulus(70e9, 0.17, 70e9, 0.17);
const double kFc = k::jkr_pulloff_force(kR, kW);
const double kA0 = k::jkr_zero_load_radius(kR, kW, kE);
const double kDc = k::jkr_pulloff_distance(kA0, kR);
}  // namespace

TEST(NormalJkr, PulloffForceIsThreePiGammaR) {
  // F_C = 3 pi gamma R with gamma = w/2 (this code takes w, the work of adhesion).
  EXPECT_DOUBLE_EQ(kFc, 3 * std::numbers::pi * (kW / 2) * kR);
}

TEST(NormalJkr, ZeroLoadRadiusIsRealisticForSilica) {
  // Silica: r_p = 1 um, w = 30 mJ/m^2 gives a0 ~ 0.014 r_p.
  EXPECT_NEAR(kA0 / 1e-6, 0.014, 0.001);
}

TEST(NormalJkr, ForceIsZeroAtA0) { EXPECT_NEAR(k::jkr_force(kA0, kA0, kFc), 0.0, 1e-15 * kFc); }

TEST(NormalJkr, MinimumForceIsMinusFc) {
  // dF/da = 0 at (a/a0)^(3/2) = 1/2, F = -F_C there; check it is the minimum.
  const double am = kA0 * std::pow(0.5, 2.0 / 3.0);
  EXPECT_NEAR(k::jkr_force(am, kA0, kFc), -kFc, 1e-14 * kFc);
  for (double f : {0.9, 0.99, 1.01, 1.1}) EXPECT_GT(k::jkr_force(am * f, kA0, kFc), -kFc);
}

TEST(NormalJkr, PulloffAtMinusDeltaCWithFiveNinthsFc) {
  const double a = k::jkr_contact_radius(-kDc, kA0, kDc);
  EXPECT_NEAR(a / kA0, std::pow(1.0 / 6.0, 2.0 / 3.0), 1e-7);  // double root: sqrt-conditioned
  EXPECT_NEAR(k::jkr_force(a, kA0, kFc) / kFc, -5.0 / 9.0, 1e-12);
  EXPECT_NEAR(k::jkr_overlap(kA0 * std::pow(1.0 / 6.0, 2.0 / 3.0), kA0, kDc), -kDc, 1e-14 * kDc);
}

TEST(NormalJkr, OverlapMatchesDimensionalForm) {
  // delta = a^2/R - sqrt(4 pi gamma a / E*) = a^2/R - sqrt(2 pi w a / E*).
  for (double x : {0.3, 0.7, 1.0, 2.0, 5.0}) {
    const double a = x * kA0;
    const double ref = a * a / kR - std::sqrt(2 * std::numbers::pi * kW * a / kE);
    EXPECT_NEAR(k::jkr_overlap(a, kA0, kDc), ref, 1e-12 * std::fabs(ref) + 1e-14 * kDc);
  }
}

TEST(NormalJkr, ForceMatchesDimensionalForm) {
  // F = 4 E* a^3 / (3 R) - sqrt(8 pi w E* a^3), w = 2 gamma (Johnson, Kendall, Roberts
  // 1971, with their Delta-gamma = w).
  for (double x : {0.3, 0.7, 1.0, 2.0, 5.0}) {
    const double a = x * kA0;
    const double ref = 4 * kE * a * a * a / (3 * kR) -
                       std::sqrt(8 * std::numbers::pi * kW * kE * a * a * a);
    EXPECT_NEAR(k::jkr_force(a, kA0, kFc), ref, 1e-11 * kFc);
  }
}

TEST(NormalJkr, InversionClosedFormExactTo1e12) {
  // a(delta(a)) = a on the stable branch, from just above pull-off to deep compression.
  const double x_c = std::pow(1.0 / 6.0, 2.0 / 3.0);
  double worst = 0;
  for (int q = 0; q <= 2000; ++q) {
    const double x = x_c * (1.02 + q * 0.01) ;  // up to ~20 a_C
    const double a = x * kA0;
    const double d = k::jkr_overlap(a, kA0, kDc);
    const double back = k::jkr_contact_radius(d, kA0, kDc);
    worst = std::max(worst, std::fabs(back - a) / a);
  }
  EXPECT_LT(worst, pack::tol::kJkrInversionRelative);
}

TEST(NormalJkr, InversionResidualSmallNearPulloff) {
  // Near the double root at -delta_C, a(delta) is sqrt-conditioned; the residual in delta
  // is what the closed form can guarantee there.
  for (double f : {-1.0, -0.999999, -0.99, -0.9, -0.5, 0.0, 1e-6, 1.0, 10.0, 1e3}) {
    const double d = f * kDc;
    const double a = k::jkr_contact_radius(d, kA0, kDc);
    EXPECT_NEAR(k::jkr_overlap(a, kA0, kDc), d, 1e-12 * (kDc + std::fabs(d))) << f;
  }
}

// The engine works with the root s = sqrt(a/a0) of the overlap law and evaluates the force
// and the rolling stiffness from it: the root solves s^4 - (2/3) s - d/2 = 0 (d the overlap
// in units of 6^(1/3) delta_C), warm Newton finds the closed form's root, and the root
// forms agree with the radius forms.
TEST(NormalJkr, RootSolvesTheOverlapLawAndGivesTheSameForce) {
  for (double d_over_dc : {-0.999, -0.5, 0.0, 0.3, 1.0, 5.0, 40.0}) {
    const double delta = d_over_dc * kDc, d = delta / (k::kCbrt6 * kDc);
    const double s = k::jkr_root(delta, kDc);
    EXPECT_NEAR(s * s * s * s - 2.0 / 3.0 * s - 0.5 * d, 0.0, 1e-14 * (1 + std::fabs(d)))
        << "delta/delta_C " << d_over_dc;
    EXPECT_NEAR(kA0 * s * s, k::jkr_contact_radius(delta, kA0, kDc), 1e-15 * kA0);
    int it = 0;
    EXPECT_NEAR(k::jkr_root_newton(delta, kDc, s * 1.001, &it), s, 2e-15 * s);
    EXPECT_GT(it, 0) << "delta/delta_C " << d_over_dc;
    const double a = kA0 * s * s;
    EXPECT_NEAR(k::jkr_force_from_root(s, kFc), k::jkr_force(a, kA0, kFc), 1e-13 * kFc);
    EXPECT_NEAR(k::rolling_stiffness_from_root(kFc, s), k::rolling_stiffness(kFc, a, kA0),
                1e-14 * k::rolling_stiffness(kFc, a, kA0));
  }
  // An unusable guess (below the pull-off root) falls back to the closed form.
  int it = 0;
  EXPECT_DOUBLE_EQ(k::jkr_root_newton(kDc, kDc, 0.5, &it), k::jkr_root(kDc, kDc));
  EXPECT_EQ(it, -1);
}

TEST(NormalJkr, WarmNewtonMatchesClosedForm) {
  const double x_c = std::pow(1.0 / 6.0, 2.0 / 3.0);
  int max_it = 0, sum_it = 0;
  for (int q = 0; q <= 500; ++q) {
    const double a = kA0 * x_c * (1.02 + q * 0.02);
    const double d = k::jkr_overlap(a, kA0, kDc);
    // Guess from a step 1% away, as between two time steps.
    int it = 0;
    const double back = k::jkr_contact_radius_newton(d, kA0, kDc, a * 1.01, &it);
    EXPECT_NEAR(back, a, 1e-12 * a);
    EXPECT_GT(it, 0);  // converged by Newton, not the fallback
    max_it = std::max(max_it, it);
    sum_it += it;
  }
  EXPECT_LE(max_it, 10);        // the worst cases sit next to the pull-off double root
  EXPECT_LE(sum_it / 501.0, 4.5);  // typical: 3-4 iterations from a 1% guess
}

TEST(NormalJkr, ContactFormsAtZeroOverlapWithForceMinusEightNinthsFc) {
  // At delta = 0: (a/a0)^(3/2) = 2/3, F = F_C (4 (4/9) - 4 (2/3)) = -8/9 F_C.
  const double a = k::jkr_contact_radius(0.0, kA0, kDc);
  EXPECT_NEAR(a / kA0, std::pow(2.0 / 3.0, 2.0 / 3.0), 1e-13);
  EXPECT_NEAR(k::jkr_force(a, kA0, kFc) / kFc, -8.0 / 9.0, 1e-12);
}

TEST(NormalHertz, IsJkrWithVanishingAdhesion) {
  const double delta = 1e-9;
  const double a_h = k::hertz_contact_radius(kR, delta);
  const double f_h = k::hertz_force(a_h, kR, kE);
  EXPECT_NEAR(f_h, 4.0 / 3.0 * kE * std::sqrt(kR) * std::pow(delta, 1.5), 1e-12 * f_h);
  double prev = 1;
  for (double w : {1e-4, 1e-6, 1e-8}) {
    const double a0 = k::jkr_zero_load_radius(kR, w, kE), dc = k::jkr_pulloff_distance(a0, kR);
    const double fc = k::jkr_pulloff_force(kR, w);
    const double f = k::jkr_force(k::jkr_contact_radius(delta, a0, dc), a0, fc);
    const double rel = std::fabs(f - f_h) / f_h;
    EXPECT_LT(rel, prev);  // converges as w -> 0
    prev = rel;
  }
  EXPECT_LT(prev, 1e-3);
}

TEST(DampingTsuji, UndampedRestitutionIsOne) {
  EXPECT_NEAR(k::restitution_for_alpha(0.0), 1.0, 1e-6);
}

TEST(DampingTsuji, AlphaRestitutionRoundTripAndMonotone) {
  double prev = 1.0 + 1e-9;
  for (double e : {0.95, 0.9, 0.7, 0.5, 0.3, 0.1}) {
    const double a = k::alpha_for_restitution(e);
    EXPECT_NEAR(k::restitution_for_alpha(a), e, 1e-4) << e;
    EXPECT_LT(k::restitution_for_alpha(a), prev);
    prev = k::restitution_for_alpha(a);
  }
}

TEST(DampingTsuji, CalibrationReproducesTsujiPolynomial) {
  // Tsuji, Tanaka, Ishida (1992) fitted alpha(e) for eta = alpha sqrt(m k_n) delta^(1/4),
  // F = k_n delta^(3/2); the polynomial below is that fit (as used by LAMMPS 'damping
  // tsuji'). Our eta = alpha' sqrt(m_eff (3/2) k_n delta^(1/2)) is the same law with
  // alpha = alpha' sqrt(3)/2 when Tsuji's mass is 2 m_eff. The fit is good to ~1e-3.
  auto tsuji = [](double e) {
    return 1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * std::pow(e, 3) +
           27.467 * std::pow(e, 4) - 18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
  };
  for (double e : {0.9, 0.7, 0.5, 0.3}) {
    const double ours = k::alpha_for_restitution(e) * std::sqrt(3.0) / 2;
    EXPECT_NEAR(ours, tsuji(e), 3e-3 * tsuji(e) + 2e-4) << e;
  }
}

TEST(SlidingMindlin, StiffnessAndAdhesionAwareLimit) {
  EXPECT_DOUBLE_EQ(k::sliding_stiffness(2e9, 1e-8), 8 * 2e9 * 1e-8);
  // At the load-controlled pull-off F_ne = -F_C the limit is mu F_C, not zero.
  EXPECT_DOUBLE_EQ(k::sliding_limit(0.3, -kFc, kFc), 0.3 * kFc);
  EXPECT_DOUBLE_EQ(k::sliding_limit(0.3, 2e-6, 0.0), 0.3 * 2e-6);
}

TEST(TwistingMarshall, StiffnessAndLimit) {
  EXPECT_DOUBLE_EQ(k::twisting_stiffness(100.0, 1e-8), 0.5 * 100 * 1e-16);
  EXPECT_DOUBLE_EQ(k::twisting_limit(1e-8, 1e-6), 3 * std::numbers::pi * 1e-8 * 1e-6 / 16);
}

TEST(RollingSds, StiffnessFromFcAndContactRadius) {
  EXPECT_NEAR(k::rolling_stiffness(kFc, kA0, kA0), 4 * kFc, 1e-15 * kFc);
  EXPECT_NEAR(k::rolling_stiffness(kFc, 4 * kA0, kA0), 32 * kFc, 1e-13 * kFc);
  EXPECT_DOUBLE_EQ(k::rolling_limit(4 * kFc, 2e-9), 8e-9 * kFc);
}

TEST(SpringDashpotSlider, BelowLimitIsElasticAboveLimitSaturates) {
  pack::Vec3 spring = pack::Vec3::Zero(), f;
  const pack::Vec3 rate(1e-3, 0, 0);
  // 10 steps of 1e-6 s: spring 1e-8 m, k = 100 N/m -> 1e-6 N, limit 2e-6 N: elastic.
  for (int s = 0; s < 10; ++s)
    EXPECT_FALSE(k::spring_dashpot_slider(spring, rate, 100.0, 0.0, 2e-6, 1e-6, f));
  EXPECT_NEAR(f[0], -1e-6, 1e-18);
  // 20 more: it would reach 3e-6 N; capped at 2e-6 N with the spring at the cap length.
  bool capped = false;
  for (int s = 0; s < 20; ++s) capped = k::spring_dashpot_slider(spring, rate, 100.0, 0.0, 2e-6, 1e-6, f);
  EXPECT_TRUE(capped);
  EXPECT_NEAR(f.norm(), 2e-6, 1e-18);
  EXPECT_NEAR(spring.norm(), 2e-8, 1e-20);
  double phi = 0, m = 0;
  EXPECT_TRUE(k::spring_dashpot_slider(phi, 1.0, 1.0, 0.0, 0.5, 1.0, m));
  EXPECT_DOUBLE_EQ(m, -0.5);
}

TEST(Registry, UnknownKeywordListsKnownOnes) {
  try {
    pack::dem::make_part(Mechanism::Normal, "dmt");
    FAIL();
  } catch (const pack::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown normal model 'dmt' (known: jkr, hertz)"),
              std::string::npos) << e.what();
  }
}

TEST(Registry, ParameterOutOfRangeNamesItAndRange) {
  try {
    pack::dem::make_part(Mechanism::Damping, "tsuji", {{"e", 1.5}});
    FAIL();
  } catch (const pack::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("damping tsuji: parameter 'e' must be in (0, 1], found 1.5"),
              std::string::npos) << e.what();
  }
}

namespace {
pack::dem::ContactModel make_model(const char* normal, const char* rolling, double w = 0.03) {
  using pack::dem::make_part;
  return pack::dem::ContactModel(make_part(Mechanism::Normal, normal, {{"w", w}}),
                                 make_part(Mechanism::Damping, "tsuji"),
                                 make_part(Mechanism::Sliding, "mindlin"),
                                 make_part(Mechanism::Rolling, rolling),
                                 make_part(Mechanism::Twisting, "marshall"));
}
}  // namespace

TEST(ContactModel, RefusesRollingSdsWithHertzNamingBoth) {
  try {
    make_model("hertz", "sds");
    FAIL();
  } catch (const pack::ModelError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("rolling 'sds'"), std::string::npos) << m;
    EXPECT_NE(m.find("normal 'hertz' is not cohesive"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(make_model("hertz", "none"));
}

TEST(ContactModel, MixesWorkOfAdhesionGeometricallyAndSerialises) {
  auto a = make_model("jkr", "sds", 0.04), b = make_model("jkr", "sds", 0.01);
  auto m = a.mix(b);
  EXPECT_NEAR(m.part(Mechanism::Normal).params().at("w"), 0.02, 1e-15);
  auto d = m.describe();
  EXPECT_EQ(d.at("model.normal"), "jkr");
  EXPECT_EQ(d.at("model.rolling"), "sds");
  EXPECT_EQ(d.at("model.normal.w"), "0.02");
  EXPECT_TRUE(m.extends_beyond_contact());
  EXPECT_FALSE(make_model("hertz", "none").extends_beyond_contact());
  EXPECT_THROW(make_model("jkr", "sds").mix(make_model("hertz", "none")), pack::ModelError);
}

TEST(ContactModel, ResolvesCoefficientsAndSwitches) {
  pack::dem::Material mat{70e9, 0.17, 2500};
  auto c = make_model("jkr", "none").resolve(mat, mat);
  EXPECT_TRUE(c.adhesive);
  EXPECT_FALSE(c.rolling);
  EXPECT_TRUE(c.sliding && c.twisting && c.damping);
  EXPECT_NEAR(c.e_eff, 70e9 / (2 * (1 - 0.17 * 0.17)), 1);
  EXPECT_NEAR(c.restitution, pack::dem::kDefaultRestitution, 1e-15);  // registry default
}

TEST(RestingResistance, WeightRisesLinearlyFromOneToTwoRestingAges) {
  const double t = 1e-7;
  EXPECT_EQ(k::resting_resistance_weight(0.0, t), 0.0);
  EXPECT_EQ(k::resting_resistance_weight(t, t), 0.0);
  EXPECT_NEAR(k::resting_resistance_weight(1.5 * t, t), 0.5, 1e-12);
  EXPECT_EQ(k::resting_resistance_weight(2 * t, t), 1.0);
  EXPECT_EQ(k::resting_resistance_weight(1.0, t), 1.0);
  EXPECT_EQ(k::resting_resistance_weight(1.0, 0.0), 0.0);  // no resting regime
}

TEST(RestingResistance, AgeIsTwiceTheLongerOfHertzAndJkrTimes) {
  // 1 um silica pair at 0.5 m/s: Hertz time vs sqrt(m delta_C / F_C); weak adhesion leaves
  // the Hertz time, strong adhesion at low stiffness the JKR time.
  const double r_eff = 0.5e-6, m_eff = 0.5 * 2500 * 4.0 / 3.0 * std::numbers::pi * 1e-18;
  const double e_eff = k::effective_modulus(70e9, 0.17, 70e9, 0.17);
  const double th = k::hertz_contact_time(m_eff, r_eff, e_eff, 0.5);
  EXPECT_DOUBLE_EQ(k::resting_contact_age(m_eff, r_eff, e_eff, 0.0, 0.5), 2 * th);
  for (double w : {1e-4, 0.03}) {
    const double fc = k::jkr_pulloff_force(r_eff, w);
    const double dc = k::jkr_pulloff_distance(k::jkr_zero_load_radius(r_eff, w, e_eff), r_eff);
    EXPECT_DOUBLE_EQ(k::resting_contact_age(m_eff, r_eff, e_eff, w, 0.5),
                     2 * std::max(th, std::sqrt(m_eff * dc / fc)));
  }
}

TEST(RestingResistance, FactorsTakeTheSimulatedContactToTheRealOne) {
  // F_C ~ w R and a0 ~ (w R^2 / E*)^(1/3): with E*/f and w f^(-2/5) the real F_C is the
  // simulated one times f^(2/5), the real a0 the simulated one times f^(-1/5).
  const double r_eff = 0.5e-6, w = 0.03, e_eff = k::effective_modulus(70e9, 0.17, 70e9, 0.17);
  for (double f : {10.0, 100.0, 1000.0}) {
    const double ws = k::reduced_work_of_adhesion(w, f);
    EXPECT_NEAR(k::jkr_pulloff_force(r_eff, ws) * k::resting_force_factor(f) /
                    k::jkr_pulloff_force(r_eff, w), 1.0, 1e-14);
    EXPECT_NEAR(k::jkr_zero_load_radius(r_eff, ws, e_eff / f) * k::resting_radius_factor(f) /
                    k::jkr_zero_load_radius(r_eff, w, e_eff), 1.0, 1e-14);
  }
  EXPECT_EQ(k::resting_force_factor(1.0), 1.0);
  EXPECT_EQ(k::resting_radius_factor(1.0), 1.0);
}

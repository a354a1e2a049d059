// Two-body impact of a sphere on a fixed sphere of the same material, simulated with the
// engine: the check of the reduced-stiffness laws at the level of one collision
// (src/dem/README.md, "Reduced stiffness"). A run at stiffness reduction f is compared
// with the same impact at f = 1 (the real material).
#pragma once
#include <vector>

#include "dem/contact_model.h"

namespace pack::dem {

/// One impact. The parts and the material are those of the real material (as for a run).
struct ImpactSetup {
  double radius = 1e-6;        // r_p of both spheres (m)
  double density = 2500;       // rho_p (kg/m^3)
  double youngs_modulus = 70e9;  // real E (Pa)
  double poisson = 0.17;
  double work_adhesion = 0.03;   // real w (J/m^2); 0 = Hertz
  double restitution = 0.5;      // e of the damping part (1: undamped)
  double mu_f = 0.3;             // sliding friction (0: frictionless, no twisting)
  double theta_crit = 0.03;      // critical rolling angle (0: no rolling resistance)
  StiffnessReduction reduction;  // f and the law; a resting_age of 0 under scale_adhesion
                                 // is set from this impact (kernel::resting_contact_age)
                                 // unless `similarity`
  bool similarity = false;       // the earlier law: simulated resistances at every age
  double speed = 0.5;            // impact speed (m/s)
  double angle = 0;              // angle between the velocity and the line of centres (rad)
  /// After a capture, keep following the captured sphere until it has come to rest on the
  /// target (speed and spin r below 1e-3 of the impact speed) or for at most this many
  /// r_p / speed; 0: stop at the capture. Measures the motion after the collision.
  double follow_capture = 0;
  /// Time step (s); 0: 1/200 of the reference time below (the converged reference). A
  /// packing's time step here measures what that step does to one collision.
  double dt = 0;
};

/// What came out: captured (still touching after the observation time) or rebound with
/// the normal and tangential velocity ratios and the spin, all measured along the normal
/// and tangent of the first contact.
struct ImpactOutcome {
  bool captured = false;
  double normal_restitution = 0;      // -v_n,out / v_n,in (0 when captured)
  double tangential_ratio = 0;        // v_t,out / v_t,in of the centre (0 when captured or head-on)
  double spin = 0;                    // omega r / speed after the impact
  double contact_time = 0;            // duration of the first contact (s); 0 when captured
  double max_overlap = 0;             // largest overlap over r_p
  double swept_angle = 0;             // angle the line of centres turned from the first
                                      // touch to the end (rad; with follow_capture)
  double settle_time = 0;             // time from the first touch to rest (s; with
                                      // follow_capture; 0 if not at rest by the limit)
  std::int64_t steps = 0;
};

/// Simulates the impact with a time step of 1/200 (or `dt`) of the reference time, the
/// larger of the Hertz contact time and the JKR time sqrt(m delta_C / F_C) of the simulated
/// contact, for at most 102 reference times after the first touch. Throws InputError for
/// out-of-range setups.
ImpactOutcome simulate_impact(const ImpactSetup& s);

/// Difference of two outcomes of the same impact: the largest |difference| of normal
/// restitution, tangential ratio and spin; +infinity when one captures and the other
/// rebounds.
double outcome_difference(const ImpactOutcome& a, const ImpactOutcome& b);

/// The impact set every collision check here uses: speeds in units of U0, angles (deg)
/// between the velocity and the line of centres.
inline constexpr double kImpactSpeedsU0[] = {0.05, 0.1, 0.2, 0.4, 0.7, 1.0, 1.4, 2.0, 3.0, 5.0};
inline constexpr double kImpactAnglesDeg[] = {0, 30, 60};

/// The error of a time step on collisions of one material and law (src/dem/README.md,
/// "Defaults", the time step): the largest outcome_difference from the converged collision (dt = 0 in
/// simulate_impact), over angles kImpactAnglesDeg, kTimeStepSpeeds + 1 speeds from 0.05
/// to 5 U0 (geometric) and the band of steps kTimeStepBand x dt. The converged collisions
/// are simulated once, at construction.
inline constexpr int kTimeStepSpeeds = 20;
inline constexpr double kTimeStepBand[] = {1.0, 0.95, 0.9};
class TimeStepError {
 public:
  TimeStepError(const ImpactSetup& material, double u0);
  double operator()(double dt) const;

 private:
  std::vector<ImpactSetup> set_;
  std::vector<ImpactOutcome> converged_;
};

/// The time-step rule: of the ladder kTimeStepLadder (fractions of the Rayleigh time t_R),
/// each capped at `dt_max`, the largest step whose TimeStepError is at most `tolerance`
/// (a capture changed counts as infinite). If none is, the smallest, with met = false.
inline constexpr double kTimeStepLadder[] = {0.15, 0.125, 0.1, 0.075, 0.05};
inline constexpr double kTimeStepTolerance = 0.015;
struct TimeStepChoice {
  double dt = 0;         // (s)
  double fraction = 0;   // dt / t_R
  double error = 0;      // TimeStepError at dt
  bool met = false;      // error <= tolerance
  int tried = 0;         // ladder steps evaluated
};
TimeStepChoice choose_time_step(const ImpactSetup& material, double u0, double rayleigh_time,
                                double dt_max, double tolerance = kTimeStepTolerance);

}  // namespace pack::dem

// Inputs of a dem-pack run (scene, real material, reduced stiffness, contact law, time
// step, stop rule), their documented defaults, the key = value config-file form, and the
// derived quantities: (r_p, w, Ad) inside the paper's ranges, the simulated E and w of the
// reduced-stiffness contact, a0/r_p, delta_C/r_p, the Rayleigh and Hertz times, the time
// step and its safety check. Everything is explained in src/dem/README.md.
#pragma once
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dem/contact_model.h"
#include "dem/engine.h"
#include "dem/impact.h"

namespace pack::dem {

/// The paper's parameter ranges (its protocol paragraph): r_p 1-50 um,
/// w 0.1-30 mJ/m^2.
inline constexpr double kPaperRadiusMin = 1e-6, kPaperRadiusMax = 50e-6;   // m
inline constexpr double kPaperWorkMin = 1e-4, kPaperWorkMax = 30e-3;       // J/m^2

/// Every input, SI units. Defaults and their sources are in config_keys() and
/// src/dem/README.md. Quantities of the real material; the simulated contact follows from
/// the stiffness reduction.
struct DemConfig {
  // Scene and protocol (the paper: N = 1000, H = 80 r_p, L = 20 r_p, U0 = 0.5 m/s).
  std::int64_t n = 1000;          // number of spheres
  std::optional<double> r_p;      // particle radius (m); default: from Ad (see derive)
  double r_p_spread = 0;          // relative half-width of a uniform radius distribution
  double rho_p = 2500;            // density (kg/m^3), silica
  double u0 = 0.5;                // injection speed (m/s), downward
  double height_radii = 80;       // injection plane H / r_p above the pile top
  double side_radii = 20;         // periodic side L / r_p
  double interval = 0;            // injection interval (s); 0: 2 r_p / U0
  int insert_tries = 100;         // random positions tried per sphere before waiting a step
  double gravity = 9.81;          // (m/s^2)
  // Real material and adhesion.
  double youngs_modulus = 70e9;   // E of the real material (Pa), silica
  double poisson = 0.17;          // nu, silica
  std::optional<double> work_adhesion;  // w (J/m^2)
  std::optional<double> ad;       // Ad = w / (2 rho_p U0^2 R), R = r_p/2
  // Reduced stiffness: E_sim = E / f; with scaling "jkr" also w_sim = w f^(-2/5) and the
  // real material's resistances in resting contacts; "similarity" the earlier law (g and
  // every resistance scaled with w); "none" is plain softening.
  std::optional<double> stiffness_reduction;  // f; default: the rule in derive()
  std::string scaling = "jkr";
  // Contact parts (registry keywords) and parameters.
  std::string normal = "jkr", damping = "tsuji", sliding = "mindlin", rolling = "sds",
              twisting = "marshall";
  double restitution = kDefaultRestitution;  // e of a Hertz impact (damping tsuji)
  double mu_f = 0.3;                         // sliding friction coefficient
  double theta_crit = kDefaultThetaCrit;     // critical rolling angle xi_crit / R
  std::optional<double> xi_crit;             // critical rolling displacement (m), overrides
  // Floor: same law; its own values if set (negative: same as the particles).
  double wall_youngs_modulus = -1, wall_mu_f = -1, wall_work_adhesion = -1;
  // Time step and stop rule.
  double dt = 0;                  // (s); 0: dt_rayleigh x Rayleigh time, or the rule
  double dt_rayleigh = 0;         // dt as a fraction of the Rayleigh time; 0: the time-step
                                  // rule (choose_time_step, src/dem/README.md "Defaults")
  double rest_speed = 1e-3;       // at rest: max |v| and max |omega| r below this x U0
  double rest_energy = 1e-6;      // and mean kinetic energy below this x (1/2) m U0^2
  std::int64_t check_every = 1000;  // steps between stop-rule checks
  double stall_time = 0;          // stalled: no new low of the motion for this long (s); 0: rule
  double rest_window = -1;        // at rest also when the contact network held this long
                                  // (s); -1: H/(2 U0); 0: off (speed rule only)
  double freeze_depth = 0;        // work-skipping: freeze resting spheres this many r_p
                                  // below the lowest moving one (0: off); see Engine
  double freeze_displacement = 1e-4;  // "moving": displaced by this x r_p per check
  bool pile_sleep = true;         // work-skipping: a pile at rest sleeps while spheres that
                                  // have not landed fly above it (Deposition)
  std::int64_t max_steps = 0;     // step limit (0: none)
  double max_time = 0;            // simulated-time limit (s; 0: none)
  std::uint64_t seed = 1;
  int threads = 1;
  bool thread_balance = true;     // shares of the threads follow their timings (Engine)

  /// Sets one input from text. `where` names the source for messages ("--mu-f",
  /// "run.cfg:12"). Throws InputError for an unknown key (listing the known ones) or a
  /// value that is not a number / out of range.
  void set(const std::string& key, const std::string& value, const std::string& where);
  /// Reads a key = value file ('#' comments, blank lines). Throws MissingInputError /
  /// InputError with file:line.
  void read_file(const std::string& path);
};

/// One documented input: key (option name without the dashes), unit, default text,
/// meaning and source of the default.
struct ConfigKey {
  std::string key, unit, default_value, help;
};
const std::vector<ConfigKey>& config_keys();

/// Everything computed from the inputs before the run.
struct Derived {
  double r_p = 0;             // particle radius used (m)
  double work_adhesion = 0;   // w of the real material (J/m^2)
  double ad = 0;              // Ad of the run (real w)
  double youngs_modulus = 0;  // E of the real material (Pa)
  double stiffness_reduction = 1;  // f
  double youngs_modulus_sim = 0;   // E simulated = E / f (Pa)
  double work_adhesion_sim = 0;    // w simulated (J/m^2)
  double e_eff = 0, g_eff = 0;     // simulated E*, G* of a particle pair (Pa)
  double a0_radii = 0;        // simulated a0 / r_p (pair of equal spheres)
  double delta_c_radii = 0;   // simulated delta_C / r_p
  double a0_radii_real = 0;   // a0 / r_p of the real material
  double pulloff_over_weight = 0;      // F_C / (m g) of the real material (pair)
  double pulloff_over_weight_sim = 0;  // F_C / (m g) simulated (= real under the adhesive law)
  double jkr_velocity = 0;    // v_J = sqrt(F_C delta_C / m_eff), real = simulated under "jkr" (m/s)
  double jkr_velocity_real = 0;  // v_J of the real material (m/s)
  double xi_crit_pair = 0;    // critical rolling displacement of a particle pair (m)
  double rayleigh_time = 0;   // t_R of the simulated E (s)
  double hertz_time = 0;      // Hertz contact time of a head-on impact at the landing speed (s)
  double dt = 0;              // (s)
  std::string dt_rule;        // where dt came from: "impacts" (the rule), "--dt", "--dt-rayleigh"
  double dt_error = 0;        // the rule's largest collision difference at dt
  double interval = 0;        // injection interval (s)
  double box_side = 0, height = 0;  // L, H (m)
  double landing_speed = 0;   // impact speed after a fall of H: sqrt(U0^2 + 2 g H) (m/s)
  double gravity_sim = 0;     // simulated gravity: g f^(-2/5) under "similarity", else g (m/s^2)
  double resting_age = 0;     // contacts older than this rest ("jkr" law; 0: never) (s)
  double injection_speed = 0; // simulated injection speed: lands at landing_speed (m/s)
  double stall_time = 0;      // (s)
  double rest_window = 0;     // network rule's window (s); 0: off
  double stiffest_omega_dt = 0;  // largest spring frequency x dt of the contact law
  std::vector<std::string> notes;     // what was derived from what ("w from Ad ...")
  std::vector<std::string> warnings;  // parameters outside the paper's ranges, coarse steps
};

/// Derives (r_p, w, Ad), the reduced-stiffness contact, a0/r_p and the time step, and
/// checks the step: throws ModelError (before any run) if dt > t_c/10 or omega dt > 0.5
/// for the stiffest spring; InputError for inconsistent or out-of-range inputs; warns
/// for values outside the paper's ranges.
Derived derive(const DemConfig& c);

/// The sphere-on-sphere impact of this run's material and law that the time-step rule
/// simulates (choose_time_step; src/dem/README.md, "Defaults").
ImpactSetup time_step_material(const DemConfig& c, const Derived& d);

/// The contact models (particle, floor) and real materials for the engine.
struct ModelSet {
  ContactModel particle, wall;
  Material particle_material, wall_material;
  StiffnessReduction reduction;
};
ModelSet make_models(const DemConfig& c, const Derived& d);

/// All inputs and derived values as metadata keys for the snapshot (mu_f, w, r_p, rho_p,
/// U0, Ad, seed, protocol, E, E_sim, w_sim, stiffness_reduction, a0_over_rp, ...).
std::map<std::string, std::string> run_metadata(const DemConfig& c, const Derived& d);

}  // namespace pack::dem

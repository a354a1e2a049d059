#include "contacts/force_balance.h"

#include <cmath>
#include <initializer_list>
#include <limits>
#include <sstream>

#include "core/contact_mechanics.h"  // F_C, a0, delta_C, E*, R: the closed forms the DEM uses too
#include "core/errors.h"
#include "dem/contact_kernels.h"  // the DEM's own force and limit kernels (header only)

namespace pack::contacts {

namespace k = pack::dem::kernel;
namespace mech = pack::mechanics;

double counting_formula_z(double f1, double f2, double g) {
  return 6 * (1 + f1) / (1 + 2 * f2 + 3 * g);
}

namespace {

bool at_limit(double load, double limit, double tol) {
  // A zero limit (frictionless, or no adhesion and no load) is always reached.
  return std::abs(load) >= (1 - tol) * std::abs(limit);
}

std::string num(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

/// One parameter of the recomputed limits: the option's value, else the metadata's.
struct Param {
  std::optional<double> value;
  std::string from;  // "--w" or "metadata 'w'"
  std::string text(const std::string& name, const std::string& unit = "") const {
    return name + " = " + num(*value) + (unit.empty() ? "" : " " + unit) + " (" + from + ")";
  }
};

/// The option's value, else the first metadata key present.
Param param(const Snapshot& s, const std::optional<double>& opt, const char* option,
            std::initializer_list<const char*> keys) {
  if (opt) return {opt, option};
  for (const char* key : keys)
    if (auto v = s.meta_double(key)) return {v, std::string("metadata '") + key + "'"};
  return {};
}

}  // namespace

ForceBalance force_balance(const Snapshot& s, const ForceBalanceOptions& opt) {
  ForceBalance fb;
  const std::string where = s.source.empty() ? std::string("snapshot") : s.source;
  const std::size_t n = s.size();
  if (!opt.region.empty() && opt.region.size() != n)
    throw InputError("region mask has " + std::to_string(opt.region.size()) +
                     " entries, expected one per particle (" + std::to_string(n) + ")");
  if (!std::isfinite(opt.threshold_tol) || opt.threshold_tol < 0 || opt.threshold_tol >= 1)
    throw InputError("--threshold-tol: " + std::to_string(opt.threshold_tol) +
                     " must lie in [0, 1)");
  const auto in_region = [&](std::int64_t i) {
    return i >= 0 && (opt.region.empty() || opt.region[i] != 0);
  };
  for (std::size_t i = 0; i < n; ++i)
    if (in_region(static_cast<std::int64_t>(i))) ++fb.n_region;

  if (!s.has_contacts) {
    fb.note = "no contact list in the snapshot: force-balance counts skipped";
    return fb;
  }
  bool any_force = false, any_roll = false, any_twist = false, any_flag = false;
  for (const Contact& c : s.contacts) {
    any_force = any_force || c.normal_force.squaredNorm() > 0 || c.tangential_force.squaredNorm() > 0;
    any_roll = any_roll || c.rolling_torque.squaredNorm() > 0;
    any_twist = any_twist || c.twisting_torque.squaredNorm() > 0;
    any_flag = any_flag || (c.flags & (kContactSliding | kContactRolling | kContactTwisting)) != 0;
  }
  if (!any_force) {
    fb.note = "no contact forces in the snapshot (all zero): force-balance counts skipped";
    return fb;
  }
  fb.has_forces = true;
  fb.rolling_resistance = opt.rolling_resistance.value_or(any_roll);
  fb.twisting_resistance = opt.twisting_resistance.value_or(any_twist);

  bool use_flags = opt.thresholds == ThresholdSource::Flags;
  if (opt.thresholds == ThresholdSource::Auto) {
    auto it = s.metadata.find("contact_flags");
    const bool declared = it != s.metadata.end() && (it->second == "1" || it->second == "present");
    use_flags = declared || any_flag;
  }
  fb.flags.resize(s.contacts.size());
  // What Auto could not recompute (limit -> what it lacks), for the note, in order.
  std::vector<std::pair<std::string, std::vector<std::string>>> unknown;
  auto lacks = [&](const std::string& what, const std::string& need) {
    for (auto& u : unknown)
      if (u.first == what) {
        u.second.push_back(need);
        return;
      }
    unknown.push_back({what, {need}});
  };
  if (use_flags) {
    fb.threshold_source = "flags";
    fb.limits = "stored ContactFlag bits of the snapshot (nothing recomputed)";
    for (std::size_t c = 0; c < s.contacts.size(); ++c) fb.flags[c] = s.contacts[c].flags;
  } else {
    std::ostringstream o;
    o << "recomputed(tol=" << opt.threshold_tol << ")";
    fb.threshold_source = o.str();
    const bool strict = opt.thresholds == ThresholdSource::Recompute;
    // A reduced-stiffness DEM run stores the real material (E, w) and the simulated contact
    // (E_sim, w_sim); its forces, and so its caps, are those of the simulated contact.
    const Param mu = param(s, opt.mu_f, "--mu-f", {"mu_f"});
    const Param w = param(s, opt.work_of_adhesion, "--w", {"w_sim", "w"});
    const Param e = param(s, opt.youngs_modulus, "--youngs-modulus", {"E_sim", "E"});
    const Param nu = param(s, opt.poisson, "--poisson", {"nu"});
    const Param xi = param(s, opt.xi_crit, "--xi-crit", {"xi_crit"});
    const Param theta = param(s, opt.theta_crit, "--theta-crit", {"theta_crit"});
    // Under the "jkr" reduced-stiffness law (metadata resting_age > 0) resting contacts
    // resist as the real material: the caps take F_C of the real w (metadata 'w') and the
    // twisting lever a f^(-1/5), while F_ne stays the simulated contact's
    // (src/dem/README.md, "Reduced stiffness"). Applies unless the caller passes w or E.
    // A contact becomes resting between the ages resting_age and twice it (linear blend,
    // kernel::resting_resistance_weight): with stored contact ages each contact gets its own
    // blend, as the DEM applied it; without, every contact is taken as resting.
    double res_fc_factor = 1, res_lever_factor = 1, res_age = 0;
    std::size_t n_young = 0;  // contacts whose stored age puts them below full resting caps
    std::string res_text;
    {
      const auto age = s.meta_double("resting_age"), w_real = s.meta_double("w"),
                 f_red = s.meta_double("stiffness_reduction");
      if (!opt.work_of_adhesion && !opt.youngs_modulus && age && *age > 0 && w_real &&
          f_red && *f_red >= 1 && w.value && *w.value > 0) {
        res_fc_factor = k::resting_force_factor(*f_red);
        res_lever_factor = k::resting_radius_factor(*f_red);
        res_age = *age;
        res_text = "; resting contacts resist with F_C of w = " + num(*w_real) +
                   " J/m^2 (metadata 'w', resting_age " + num(*age) + " s) and the twisting lever a f^(-1/5)";
      }
    }
    auto check = [&](const Param& p, const char* name, const char* range, bool ok) {
      if (p.value && !ok)
        throw InputError(where + ": " + name + " = " + num(*p.value) + " (" + p.from + ") must be " + range);
    };
    check(mu, "mu_f", "a finite number >= 0", mu.value && std::isfinite(*mu.value) && *mu.value >= 0);
    check(w, "w", "a finite number >= 0 (J/m^2)", w.value && std::isfinite(*w.value) && *w.value >= 0);
    check(e, "E", "a finite number > 0 (Pa)", e.value && std::isfinite(*e.value) && *e.value > 0);
    check(nu, "nu", "in (-1, 0.5)", nu.value && *nu.value > -1 && *nu.value < 0.5);
    check(xi, "xi_crit", "a finite number > 0 (m)", xi.value && std::isfinite(*xi.value) && *xi.value > 0);
    check(theta, "theta_crit", "a finite number > 0", theta.value && std::isfinite(*theta.value) && *theta.value > 0);
    // Options win over metadata; two options (or, without options, two metadata keys)
    // for the one critical rolling parameter are a contradiction.
    const bool xi_opt = opt.xi_crit.has_value(), theta_opt = opt.theta_crit.has_value();
    if ((xi_opt && theta_opt) || (!xi_opt && !theta_opt && xi.value && theta.value))
      throw InputError(where + ": both " + xi.from + " and " + theta.from +
                       " are given: the critical rolling parameter is xi_crit = theta_crit R, give one");
    const Param& roll_crit = xi_opt ? xi : theta_opt ? theta : xi.value ? xi : theta;
    const bool roll_is_theta = &roll_crit == &theta;

    auto missing = [&](const std::string& what, const std::string& options) {
      if (strict)
        throw InputError(where + ": recomputing the " + what + " needs " + options +
                         " (the snapshot's metadata has none either)");
      lacks(what, options);
    };
    std::vector<std::string> used;
    // Sliding: mu_f |F_ne + 2 F_C|; with mu_f = 0 the limit is 0 whatever w is.
    const bool mu_zero = mu.value && *mu.value == 0;
    if (!mu.value) missing("sliding limit mu_f |F_ne + 2 F_C|", "mu_f: pass --mu-f");
    if (!w.value && (strict || (mu.value && !mu_zero)))
      missing("sliding limit mu_f |F_ne + 2 F_C|, F_C = (3/2) pi w R", "the work of adhesion w: pass --w");
    const double wv = w.value.value_or(0.0);
    fb.sliding_known = mu.value && (w.value || mu_zero);
    if (fb.sliding_known)
      used.push_back("sliding mu_f |F_ne + 2 F_C| from " + mu.text("mu_f") +
                     (w.value ? ", " + w.text("w", "J/m^2") : ""));

    // Contact radius: the snapshot's when stored; otherwise JKR a(delta) (Hertz for w = 0)
    // from E* and the overlap of the geometry, which needs E and nu.
    bool any_without_radius = false;
    for (const Contact& c : s.contacts) any_without_radius = any_without_radius || !(c.contact_radius > 0);
    const bool have_elastic = e.value && nu.value;
    const double e_eff = have_elastic ? mech::effective_modulus(*e.value, *nu.value, *e.value, *nu.value) : 0;

    const bool roll_default = fb.rolling_resistance && !opt.rolling_limit;
    const bool twist_default = fb.twisting_resistance && !opt.twisting_limit;
    bool roll_ok = !roll_default || opt.rolling_limit;
    if (roll_default) {
      const std::string what = "rolling limit 4 F_C (a/a0)^(3/2) xi_crit";
      if (!roll_crit.value)
        missing(what, "the critical rolling parameter: pass exactly one of --xi-crit (m) or --theta-crit "
                      "(xi_crit / R)");
      if (!have_elastic) missing(what, "E and nu for a0 = (9 pi w R^2 / (2 E*))^(1/3): pass --youngs-modulus and --poisson");
      if (!w.value) missing(what, "the work of adhesion w: pass --w");
      if (w.value && *w.value == 0) {
        const std::string m = "the snapshot has rolling torques but w = 0 (" + w.from +
                              "): the rolling limit 4 F_C (a/a0)^(3/2) xi_crit needs adhesion (w > 0)";
        if (strict) throw InputError(where + ": " + m);
        lacks(what, "w > 0 (adhesion): found w = 0 (" + w.from + ")");
      }
      roll_ok = roll_crit.value && have_elastic && wv > 0;
      if (roll_ok)
        used.push_back("rolling 4 F_C (a/a0)^(3/2) xi_crit from " +
                       (roll_is_theta ? roll_crit.text("theta_crit") + " (xi_crit = theta_crit R)"
                                      : roll_crit.text("xi_crit", "m")) +
                       ", " + w.text("w", "J/m^2") + ", " + e.text("E", "Pa") + ", " + nu.text("nu"));
    }
    bool twist_ok = !twist_default || opt.twisting_limit;
    if (twist_default) {
      const std::string what = "twisting limit 3 pi a mu_f |F_ne + 2 F_C| / 16";
      if (any_without_radius && !have_elastic)
        missing(what, "E and nu for the contact radius of contacts the snapshot gives none: pass "
                      "--youngs-modulus and --poisson");
      twist_ok = fb.sliding_known && (!any_without_radius || have_elastic);
      if (!fb.sliding_known) lacks(what, "mu_f and w, as the sliding limit");
      if (twist_ok) used.push_back("twisting 3 pi a mu_f |F_ne + 2 F_C| / 16 from mu_f, w");
    }
    if (opt.rolling_limit) used.push_back("rolling from the caller's limit");
    if (opt.twisting_limit) used.push_back("twisting from the caller's limit");
    fb.rolling_known = !fb.rolling_resistance || roll_ok;
    fb.twisting_known = !fb.twisting_resistance || twist_ok;

    for (std::size_t c = 0; c < s.contacts.size(); ++c) {
      const Contact& ct = s.contacts[c];
      ContactLoad ld;
      ld.r_i = s.radius[ct.i];
      ld.r_j = ct.j == kWallIndex ? std::numeric_limits<double>::infinity() : s.radius[ct.j];
      ld.r_eff = mech::reduced_radius(ld.r_i, ld.r_j);  // the wall: R = r_i
      // Signed normal force, > 0 repulsive: F_n on i points from j to i when repulsive.
      // The floor is the lower box bound (as the DEM writes it).
      const Vec3 from_j =
          ct.j == kWallIndex ? Vec3(0, 0, 1) : -s.box.min_image(s.position[ct.i], s.position[ct.j]);
      const double len = from_j.norm();
      ld.f_c = mech::jkr_pulloff_force(ld.r_eff, wv);
      const bool needs_a = (twist_default && twist_ok) || (roll_default && roll_ok) || opt.rolling_limit ||
                           opt.twisting_limit || have_elastic;
      double a0 = 0;
      if (have_elastic && wv > 0) a0 = mech::jkr_zero_load_radius(ld.r_eff, wv, e_eff);
      if (ct.contact_radius > 0) {
        ld.a = ct.contact_radius;
        if (needs_a) ++fb.n_radius_snapshot;
      } else if (have_elastic) {
        const double delta = ct.j == kWallIndex ? ld.r_i - (s.position[ct.i][2] - s.box.lo[2])
                                                : ld.r_i + ld.r_j - len;
        ld.a = wv > 0 ? k::jkr_contact_radius(delta, a0, mech::jkr_pulloff_distance(a0, ld.r_eff))
                      : k::hertz_contact_radius(ld.r_eff, delta);
        ++fb.n_radius_computed;
      }
      // F_ne of the caps is the elastic normal force (the DEM caps with it; the snapshot's
      // normal force adds the normal dashpot, eta v_n): the JKR (Hertz for w = 0) force of
      // the contact radius when E and nu are known, else the snapshot's, signed along the
      // line of centres (> 0 repulsive: F_n on i points from j to i).
      if (have_elastic && (ld.a > 0 || wv > 0)) {
        ld.f_ne = wv > 0 ? k::jkr_force(ld.a, a0, ld.f_c) : k::hertz_force(ld.a, ld.r_eff, e_eff);
        ++fb.n_fne_elastic;
      } else {
        ld.f_ne = len > 0 ? ct.normal_force.dot(from_j) / len : ct.normal_force.norm();
        ++fb.n_fne_snapshot;
      }
      std::uint32_t fl = ct.flags & kContactAdhesiveTail;
      const double res_w = res_age > 0 && s.has_contact_age ? k::resting_resistance_weight(ct.age, res_age) : 1.0;
      n_young += res_w < 1;
      const double f_c_res = ld.f_c * (1 + (res_fc_factor - 1) * res_w);
      const double lever = 1 + (res_lever_factor - 1) * res_w;
      const double f_s_crit = fb.sliding_known ? k::sliding_limit(mu.value.value_or(0), ld.f_ne, f_c_res) : 0;
      if (fb.sliding_known && at_limit(ct.tangential_force.norm(), f_s_crit, opt.threshold_tol))
        fl |= kContactSliding;
      if (fb.rolling_resistance && roll_ok) {
        double limit;
        if (opt.rolling_limit) {
          limit = opt.rolling_limit(ct, ld);
        } else {
          const double xi_c = roll_is_theta ? *roll_crit.value * ld.r_eff : *roll_crit.value;
          limit = k::rolling_limit(k::rolling_stiffness(f_c_res, ld.a, a0), xi_c);
        }
        if (at_limit(ct.rolling_torque.norm(), limit, opt.threshold_tol)) fl |= kContactRolling;
      }
      if (fb.twisting_resistance && twist_ok) {
        const double limit = opt.twisting_limit ? opt.twisting_limit(ct, ld)
                                                : k::twisting_limit(ld.a * lever, f_s_crit);
        if (at_limit(ct.twisting_torque.norm(), limit, opt.threshold_tol)) fl |= kContactTwisting;
      }
      fb.flags[c] = fl;
    }
    std::string text;
    for (const auto& u : used) text += (text.empty() ? "" : "; ") + u;
    if (fb.n_radius_snapshot + fb.n_radius_computed > 0)
      text += "; contact radius a: the snapshot's for " + std::to_string(fb.n_radius_snapshot) +
              " contacts, JKR a(delta) from E, nu and the geometry for " + std::to_string(fb.n_radius_computed);
    text += "; F_ne: the elastic " + std::string(wv > 0 ? "JKR" : "Hertz") + " force of a for " +
            std::to_string(fb.n_fne_elastic) + " contacts, the snapshot's normal force for " +
            std::to_string(fb.n_fne_snapshot);
    if (res_age > 0)
      res_text += s.has_contact_age ? "; " + std::to_string(n_young) +
                                          " contacts younger than 2 resting_age blend the two by their stored age"
                                    : "; no contact ages stored: every contact taken as resting";
    fb.limits = "recomputed: " + (text.empty() ? std::string("nothing") : text) + res_text;
  }

  double w_slide = 0, w_roll = 0, w_twist = 0;
  std::vector<char> torque_particle(n, 0);  // has a contact below the sliding threshold
  for (std::size_t c = 0; c < s.contacts.size(); ++c) {
    const Contact& ct = s.contacts[c];
    if (ct.j == kWallIndex && !opt.count_wall_contacts) continue;
    const double wgt = 0.5 * (in_region(ct.i) + in_region(ct.j));
    if (wgt == 0) continue;
    const std::uint32_t fl = fb.flags[c];
    fb.N_n += wgt;
    if (!(fl & kContactSliding)) {
      fb.N_t += 2 * wgt;
      torque_particle[ct.i] = 1;
      if (ct.j != kWallIndex) torque_particle[ct.j] = 1;
    } else {
      w_slide += wgt;
    }
    if (fl & kContactRolling) w_roll += wgt;
    else if (fb.rolling_resistance) fb.N_T += 2 * wgt;
    if (fl & kContactTwisting) w_twist += wgt;
    else if (fb.twisting_resistance) fb.N_T += wgt;
  }
  for (std::size_t i = 0; i < n; ++i)
    if (torque_particle[i] && in_region(static_cast<std::int64_t>(i))) ++fb.n_torque_particles;
  fb.n_contacts = fb.N_n;
  fb.E_f = 3.0 * fb.n_region;
  fb.E_t = 3.0 * fb.n_torque_particles;
  if (fb.n_region > 0) {
    fb.f1 = static_cast<double>(fb.n_torque_particles) / static_cast<double>(fb.n_region);
    fb.Z_measured = 2 * fb.N_n / fb.n_region;
  }
  if (fb.E_f + fb.E_t > 0) fb.isostaticity = (fb.N_n + fb.N_t + fb.N_T) / (fb.E_f + fb.E_t);
  if (fb.N_n > 0) {
    fb.frac_sliding = w_slide / fb.N_n;
    fb.frac_rolling = w_roll / fb.N_n;
    fb.frac_twisting = w_twist / fb.N_n;
    fb.f2 = fb.N_t / (2 * fb.N_n);
    fb.g = fb.N_T / (3 * fb.N_n);
    fb.Z_predicted = counting_formula_z(fb.f1, fb.f2, fb.g);
  } else {
    fb.note = "no contacts in the region";
  }
  if (!unknown.empty()) {
    std::string u;
    for (const auto& [what, needs] : unknown) {
      std::string n;
      for (const auto& x : needs) n += (n.empty() ? "" : "; ") + x;
      u += (u.empty() ? "" : "; ") + what + " (needs " + n + ")";
    }
    fb.note = (fb.note.empty() ? "" : fb.note + "; ") + "not recomputed, so counted as below threshold: " + u;
  }
  return fb;
}

}  // namespace pack::contacts

// Contact-law kernels of the adhesive DEM (src/README.md, "Contact models are sets of
// parts", layer 1): free, stateless, noexcept functions of plain numbers. Everything the
// part objects compute goes through these, and the known-answer tests check these
// against the closed forms.
//
// Conventions (src/CONVENTIONS.md "JKR contact"): R reduced radius (m), E* effective modulus (Pa),
// G* effective shear modulus (Pa), w work of adhesion (J/m^2), gamma = w/2 the surface
// energy. Overlap delta > 0 in compression (m), F_ne > 0 repulsive (N).
#pragma once
#include <algorithm>
#include <cmath>
#include <numbers>
#include <type_traits>

#include "core/contact_mechanics.h"
#include "core/vec3.h"

namespace pack::dem::kernel {

// The closed forms shared with the analysis live in src/core/contact_mechanics.h.
using mechanics::kCbrt6;

// ---------------------------------------------------------------- material mixing
using mechanics::effective_modulus;
/// Effective shear modulus G*: 1/G* = (2-nu_i)/G_i + (2-nu_j)/G_j, G = E/(2(1+nu))
/// (Mindlin; Marshall 2009 eq. for k_T). Pa.
inline double effective_shear_modulus(double e_i, double nu_i, double e_j, double nu_j) noexcept {
  const double g_i = e_i / (2 * (1 + nu_i)), g_j = e_j / (2 * (1 + nu_j));
  return 1.0 / ((2 - nu_i) / g_i + (2 - nu_j) / g_j);
}
using mechanics::reduced_radius;

// ---------------------------------------------------------------- JKR normal force
using mechanics::jkr_pulloff_force;      // F_C = (3/2) pi w R
using mechanics::jkr_zero_load_radius;   // a0 = (9 pi (w/2) R^2 / E*)^(1/3)
using mechanics::jkr_pulloff_distance;   // delta_C = a0^2 / (2 6^(1/3) R)
/// F_ne = F_C [4 (a/a0)^3 - 4 (a/a0)^(3/2)] (src/CONVENTIONS.md; Marshall 2009) in terms
/// of the root s = sqrt(a/a0) that the overlap inversion works with: 4 F_C s^3 (s^3 - 1).
/// The engine keeps s from the inversion and so skips a division and a square root. N.
inline double jkr_force_from_root(double s, double f_c) noexcept {
  const double s3 = s * s * s;
  return 4 * f_c * s3 * (s3 - 1);
}
/// F_ne(a) (see jkr_force_from_root). N.
inline double jkr_force(double a, double a0, double f_c) noexcept {
  return jkr_force_from_root(std::sqrt(a / a0), f_c);
}
/// delta = delta_C 6^(1/3) [2 (a/a0)^2 - (4/3)(a/a0)^(1/2)] (src/CONVENTIONS.md). m.
inline double jkr_overlap(double a, double a0, double delta_c) noexcept {
  const double x = a / a0;
  return delta_c * kCbrt6 * (2 * x * x - 4.0 / 3.0 * std::sqrt(x));
}

/// sqrt(a/a0) at the pull-off point of the stable branch, (1/6)^(1/3): below it the
/// JKR branch is unstable and delta(a) decreases with a.
inline constexpr double kJkrPulloffS = 0.55032120814910446;  // 6^(-1/3)

/// a(delta) on the stable JKR branch in closed form (Ferrari's quartic), polished by one
/// Newton step. With s = sqrt(a/a0) and d = delta / (6^(1/3) delta_C) the overlap law is
/// the depressed quartic s^4 - (2/3) s - d/2 = 0; its resolvent cubic is
/// m^3 + (d/2) m - 1/18 = 0 (largest real root m > 0), and the largest root is
/// s = [sqrt(2m) + sqrt(-2m + (4/3)/sqrt(2m))] / 2.
/// Valid for delta >= -delta_C; below that the contact does not exist and the pull-off
/// root is returned. delta_C > 0. Returns s = sqrt(a/a0).
inline double jkr_root_scaled(double d) noexcept;
inline double jkr_root(double delta, double delta_c) noexcept {
  return jkr_root_scaled(delta / (kCbrt6 * delta_c));
}
/// jkr_root of the scaled overlap d = delta / (6^(1/3) delta_C) (the form the contact law
/// calls: it keeps 1 / (6^(1/3) delta_C) per contact, a multiplication where the division
/// was one of the longest steps of its chain).
inline double jkr_root_scaled(double d) noexcept {
  const double p3 = d / 6.0;             // P/3 with P = d/2
  const double q2 = -1.0 / 36.0;         // Q/2 with Q = -1/18
  const double disc = q2 * q2 + p3 * p3 * p3;
  double m;
  if (disc >= 0) {  // one real root (Cardano)
    const double sq = std::sqrt(disc);
    m = std::cbrt(-q2 + sq) + std::cbrt(-q2 - sq);
  } else {  // three real roots: the largest, trigonometric form
    const double r = std::sqrt(-p3);
    double c = -q2 / (r * r * r);
    c = c > 1 ? 1 : (c < -1 ? -1 : c);  // clamp: round-off can push |c| past 1
    m = 2 * r * std::cos(std::acos(c) / 3.0);
  }
  const double sm = std::sqrt(2 * m);
  double rad = -2 * m + (4.0 / 3.0) / sm;
  rad = rad > 0 ? rad : 0;  // clamp to 0 at the double root (pull-off point)
  double s = 0.5 * (sm + std::sqrt(rad));
  if (s < kJkrPulloffS) s = kJkrPulloffS;  // delta below -delta_C: no stable root
  // One Newton step on f(s) = s^4 - (2/3) s - d/2 removes the cancellation error of the
  // closed form (f' = 4 s^3 - 2/3 vanishes only at the pull-off point itself).
  const double fp = 4 * s * s * s - 2.0 / 3.0;
  if (fp > 1e-3) s -= (s * s * s * s - 2.0 / 3.0 * s - 0.5 * d) / fp;
  return s;
}
/// a(delta) on the stable JKR branch, a0 s^2 with s = jkr_root(delta, delta_C) (m).
inline double jkr_contact_radius(double delta, double a0, double delta_c) noexcept {
  const double s = jkr_root(delta, delta_c);
  return a0 * s * s;
}

/// s = sqrt(a/a0) by Halley's method (Newton's with the curvature: cubic convergence) on
/// f(s) = s^4 - (2/3) s - d/2 (see jkr_root), warm-started from the root of a previous
/// step, `s_guess`. Between two time steps s changes by ~1e-5 or less, so one step usually
/// reaches round-off where Newton needed two (one division each: the contact law's most
/// expensive line). Above the pull-off value f is increasing and convex; where the curvature
/// term would more than double the Newton step the Newton step is taken. Falls back to the
/// closed form if the guess is unusable, the iterate enters the unstable branch or 20
/// iterations do not converge. `iterations` receives the count (-1: the closed form).
inline double jkr_root_newton_scaled(double d, double s_guess, int* iterations = nullptr) noexcept;
inline double jkr_root_newton(double delta, double delta_c, double s_guess,
                              int* iterations = nullptr) noexcept {
  return jkr_root_newton_scaled(delta / (kCbrt6 * delta_c), s_guess, iterations);
}
/// jkr_root_newton of the scaled overlap d = delta / (6^(1/3) delta_C) (see jkr_root_scaled).
inline double jkr_root_newton_scaled(double d, double s_guess, int* iterations) noexcept {
  double s = s_guess;
  int it = 0;
  double prev = INFINITY;
  if (s > kJkrPulloffS * 1.001 && d > -1.0 / kCbrt6) {
    for (; it < 20; ++it) {
      const double s2 = s * s, s3 = s2 * s;
      const double f = s3 * s - 2.0 / 3.0 * s - 0.5 * d;
      const double fp = 4 * s3 - 2.0 / 3.0;
      const double fpp = 12 * s2;
      const double den = 2 * fp * fp - f * fpp;
      const double step = den > fp * fp ? 2 * f * fp / den : f / fp;
      s -= step;
      if (s <= kJkrPulloffS) break;  // overshoot into the unstable branch: fall back
      // Stop at 1e-15 relative, or when the steps stop shrinking: then they are round-off
      // of f (near pull-off f' is small and amplifies it), and s is as good as it gets.
      // Cubic convergence: after a step of relative size 1e-5 the error is ~ C 1e-15 with
      // C = O(1) away from pull-off (f' > 0.1), so stop there; next to pull-off keep
      // iterating to the round-off floor.
      const double as = std::fabs(step);
      if (as <= 1e-15 * s || (as <= 1e-5 * s && fp > 0.1) || (it > 1 && as >= prev)) {
        if (iterations) *iterations = it + 1;
        return s;
      }
      prev = as;
    }
  }
  if (iterations) *iterations = -1;  // closed form used
  return jkr_root_scaled(d);
}
/// a(delta) by jkr_root_newton, warm-started from a previous contact radius `a_guess` (m).
inline double jkr_contact_radius_newton(double delta, double a0, double delta_c, double a_guess,
                                        int* iterations = nullptr) noexcept {
  const double s = jkr_root_newton(delta, delta_c, std::sqrt(a_guess / a0), iterations);
  return a0 * s * s;
}

// ---------------------------------------------------------------- reduced stiffness
/// Work of adhesion of a reduced-stiffness run: w_sim = w f^(-2/5) for E*_sim = E* / f
/// (src/dem/README.md, "Reduced stiffness"). A JKR pair's head-on collision, Tsuji damping
/// included, depends on the impact speed only through v / v_J with
/// v_J^2 = F_C delta_C / m_eff ~ w^(5/3) R^(4/3) E*^(-2/3) / m_eff (jkr_velocity_scale):
/// this law keeps v_J, hence capture, restitution and the pull-off work F_C delta_C, of
/// the real material. J/m^2.
inline double reduced_work_of_adhesion(double w, double f) noexcept { return w * std::pow(f, -0.4); }
/// Weight of the real material's resistances in a contact of age `age` (s) under the
/// reduced-stiffness law (src/dem/README.md, "Reduced stiffness"): 0 during the collision
/// (age <= t), rising linearly to 1 at age 2 t, 1 after. t <= 0: always 0.
inline double resting_resistance_weight(double age, double t) noexcept {
  if (!(t > 0) || age <= t) return 0.0;
  return age >= 2 * t ? 1.0 : (age - t) / t;
}
/// The velocity scale of a JKR collision, v_J = sqrt(F_C delta_C / m_eff) (m/s); the
/// critical sticking speed of a head-on impact is about 1.37 v_J (0.9355 F_C delta_C of
/// energy lost per undamped cycle; tests/dem).
inline double jkr_velocity_scale(double f_c, double delta_c, double m_eff) noexcept {
  return std::sqrt(f_c * delta_c / m_eff);
}

// ---------------------------------------------------------------- Hertz (w = 0)
/// Hertz contact radius a = sqrt(R delta) (m); 0 for delta <= 0.
inline double hertz_contact_radius(double r_eff, double delta) noexcept {
  return delta > 0 ? std::sqrt(r_eff * delta) : 0.0;
}
/// Hertz force F = (4/3) E* a^3 / R (N), the w -> 0 limit of jkr_force.
inline double hertz_force(double a, double r_eff, double e_eff) noexcept {
  return 4.0 / 3.0 * e_eff * a * a * a / r_eff;
}
/// Tangent normal stiffness dF/ddelta of Hertz, k_N = 2 E* a (N/m); used by the damping.
inline double normal_stiffness(double e_eff, double a) noexcept { return 2 * e_eff * a; }
/// Hertz contact duration of an undamped head-on impact at relative speed v (s):
/// t_c = 2.8683 (m_eff^2 / (R E*^2 v))^(1/5) (Johnson 1985, eq. 11.24; the constant is
/// 2 * (5/4)^(2/5) * Integral_0^1 dx / sqrt(1 - x^(5/2)) = 2.8683).
inline double hertz_contact_time(double m_eff, double r_eff, double e_eff, double v) noexcept {
  return 2.8683 * std::pow(m_eff * m_eff / (r_eff * e_eff * e_eff * v), 0.2);
}
/// Hertz peak force at impact speed v: F_max = k delta_max^(3/2) with
/// delta_max = (15 m_eff v^2 / (16 E* sqrt(R)))^(2/5) (Johnson 1985, eq. 11.23). N.
inline double hertz_peak_force(double m_eff, double r_eff, double e_eff, double v) noexcept {
  const double dmax = std::pow(15 * m_eff * v * v / (16 * e_eff * std::sqrt(r_eff)), 0.4);
  return 4.0 / 3.0 * e_eff * std::sqrt(r_eff) * dmax * std::sqrt(dmax);
}

/// Factors that take a simulated contact (E/f, w f^(-2/5)) to the real material's
/// resistances at rest (src/dem/README.md, "Reduced stiffness"): F_C,real = F_C,sim f^(2/5),
/// a_real = a_sim f^(-1/5).
inline double resting_force_factor(double f) noexcept { return 1.0 / reduced_work_of_adhesion(1.0, f); }
inline double resting_radius_factor(double f) noexcept { return std::pow(f, -0.2); }

/// Age (s) after which a contact of the reduced-stiffness "jkr" law counts as resting:
/// twice the longer of the Hertz contact time at `speed` and the JKR time
/// sqrt(m_eff delta_C / F_C) of the simulated contact (E*, w simulated). A rebound ends
/// within about one of these; a captured sphere then moves on the scale r_p / U0,
/// hundreds of them later.
inline double resting_contact_age(double m_eff, double r_eff, double e_eff, double w,
                                  double speed) noexcept {
  double t = hertz_contact_time(m_eff, r_eff, e_eff, speed);
  if (w > 0) {
    const double f_c = jkr_pulloff_force(r_eff, w);
    const double d_c = jkr_pulloff_distance(jkr_zero_load_radius(r_eff, w, e_eff), r_eff);
    t = std::max(t, std::sqrt(m_eff * d_c / f_c));
  }
  return 2 * t;
}

// ---------------------------------------------------------------- normal damping
/// Normal dashpot coefficient eta_N = alpha sqrt(m_eff k_N) (kg/s), k_N = 2 E* a the
/// tangent stiffness (the Tsuji et al. 1992 form; Marshall 2009 uses the same with its
/// k_N). For Hertz contacts this makes the restitution independent of the impact speed;
/// alpha is tied to the restitution e by restitution_for_alpha below.
inline double damping_coefficient(double alpha, double m_eff, double k_n) noexcept {
  return alpha * std::sqrt(m_eff * k_n);
}

/// Coefficient of restitution of a Hertz head-on impact with the damping above, by
/// integrating its universal dimensionless form
///   X'' = -X^(3/2) - alpha sqrt(3/2) X^(1/4) X',  X(0) = 0, X'(0) = 1
/// (time and overlap scaled so that mass, stiffness and speed drop out) until X = 0 again:
/// e = -X'(end). RK4 with step h; the exit crossing is interpolated linearly.
/// Cost ~ 3/h force evaluations (h = 1e-3: ~1 ms).
inline double restitution_for_alpha(double alpha, double h = 1e-3) noexcept {
  const double c = alpha * std::sqrt(1.5);
  auto acc = [c](double x, double v) {
    if (x <= 0) return 0.0;
    return -x * std::sqrt(x) - c * std::sqrt(std::sqrt(x)) * v;
  };
  double x = 0, v = 1;
  for (int it = 0; it < 1000000; ++it) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (it > 0 && xn <= 0) {
      const double f = x / (x - xn);  // linear interpolation of the crossing
      return -(v + f * (vn - v));
    }
    x = xn;
    v = vn;
    if (v < 0 && x <= 0) return 0.0;
  }
  return 0.0;  // fully damped (never returns to X = 0)
}

/// Inverse of restitution_for_alpha by bisection on [0, 10]: alpha for restitution e in
/// (0, 1]. e(alpha) decreases monotonically; e = 1 gives 0.
inline double alpha_for_restitution(double e) noexcept {
  if (e >= 1) return 0.0;
  double lo = 0, hi = 10;
  for (int it = 0; it < 40 && hi - lo > 1e-9; ++it) {
    const double mid = 0.5 * (lo + hi);
    (restitution_for_alpha(mid, 2e-3) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// ---------------------------------------------------------------- tangential parts
/// Sliding stiffness k_T = 8 G* a (Mindlin; Marshall 2009). N/m.
inline double sliding_stiffness(double g_eff, double a) noexcept { return 8 * g_eff * a; }
/// Adhesion-aware Coulomb limit F_s,crit = mu_f |F_ne + 2 F_C| (Marshall 2009;
/// Thornton 1991). F_C = 0 gives the plain Coulomb limit. N.
inline double sliding_limit(double mu_f, double f_ne, double f_c) noexcept {
  return mu_f * std::fabs(f_ne + 2 * f_c);
}
/// Twisting stiffness k_Q = k_T a^2 / 2 (Marshall 2009). N m / rad.
inline double twisting_stiffness(double k_t, double a) noexcept { return 0.5 * k_t * a * a; }
/// Twisting limit M_t,crit = 3 pi a F_s,crit / 16 (Marshall 2009). N m.
inline double twisting_limit(double a, double f_s_crit) noexcept {
  return 3 * std::numbers::pi * a * f_s_crit / 16;
}
/// Rolling stiffness k_R = 4 F_C (a/a0)^(3/2) (Marshall 2009; Dominik & Tielens 1995):
/// the rolling torque is k_R times the rolling displacement xi_R (m); here from the root
/// s = sqrt(a/a0), 4 F_C s^3. Units N.
inline double rolling_stiffness_from_root(double f_c, double s) noexcept { return 4 * f_c * s * s * s; }
/// k_R(a) with s = sqrt(a/a0) (see rolling_stiffness_from_root). N.
inline double rolling_stiffness(double f_c, double a, double a0) noexcept {
  return rolling_stiffness_from_root(f_c, std::sqrt(a / a0));
}
/// Rolling limit M_r,crit = k_R xi_crit, xi_crit the critical rolling displacement (m)
/// (Marshall 2009; Heim et al. 1999 measured xi_crit of a few nm). N m.
inline double rolling_limit(double k_r, double xi_crit) noexcept { return k_r * xi_crit; }

/// One spring-dashpot-slider update, the shared mechanism of sliding, rolling and twisting
/// (Marshall 2009; Luding 2008). `spring` is the stored displacement (already rotated
/// into the current tangent plane), `rate` its time derivative; the returned
/// "force" f = -k spring - eta rate is capped at |f| <= limit, and when it is, the spring is
/// reset to the length that carries exactly the cap (so unloading starts from the limit).
/// Returns true when the limit is reached. Generic over Vec3 and double.
template <class V>
inline bool spring_dashpot_slider(V& spring, const V& rate, double k, double eta, double limit,
                                  double dt, V& force) noexcept {
  spring += rate * dt;
  force = -k * spring - eta * rate;
  double mag;
  if constexpr (std::is_same_v<V, double>) {
    mag = std::fabs(force);
    if (mag <= limit) return false;
  } else {
    // Most contacts are below their limit: compare squares and take the root only when
    // capping (the root's latency was the law's slowest line).
    const double mag2 = force.squaredNorm();
    if (limit >= 0 && mag2 <= limit * limit) return false;
    mag = std::sqrt(mag2);
  }
  force *= limit / mag;
  spring = -(force + eta * rate) / k;
  // Keep the spring no longer than the cap alone needs: a large dashpot term must not
  // store elastic energy that the slider already dissipated.
  double sl;
  if constexpr (std::is_same_v<V, double>) {
    sl = std::fabs(spring);
  } else {
    sl = spring.norm();
  }
  if (k * sl > limit) spring *= limit / (k * sl);
  return true;
}

}  // namespace pack::dem::kernel

#include "dem/impact.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>
#include <vector>

#include "core/errors.h"
#include "core/format.h"
#include "core/snapshot.h"
#include "dem/contact_kernels.h"
#include "dem/engine.h"

namespace pack::dem {

ImpactOutcome simulate_impact(const ImpactSetup& s) {
  if (!(s.radius > 0) || !(s.density > 0) || !(s.speed > 0) || !(s.angle >= 0 && s.angle < 0.5 * std::numbers::pi))
    throw InputError("impact: radius, density and speed must be > 0 and the angle in [0, 90) degrees");
  if (!(s.dt >= 0)) throw InputError("impact: the time step must be >= 0 (0: 1/200 of the contact time)");
  const bool adhesive = s.work_adhesion > 0;
  ParamMap rolling;
  rolling["theta_crit"] = s.theta_crit > 0 ? s.theta_crit : kDefaultThetaCrit;
  const bool roll = adhesive && s.theta_crit > 0, slide = s.mu_f > 0;
  const ContactModel m(
      make_part(Mechanism::Normal, adhesive ? "jkr" : "hertz", {{"w", s.work_adhesion}}),
      make_part(Mechanism::Damping, s.restitution < 1 ? "tsuji" : "none", {{"e", s.restitution}}),
      make_part(Mechanism::Sliding, slide ? "mindlin" : "none", {{"mu", s.mu_f}}),
      make_part(Mechanism::Rolling, roll ? "sds" : "none", rolling),
      make_part(Mechanism::Twisting, slide ? "marshall" : "none"));
  const Material mat{s.youngs_modulus, s.poisson, s.density};
  const double r = s.radius, mass = s.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  // The simulated contact of the pair (sphere on a fixed sphere: m_eff = m, R = r/2).
  const PairCoefficients c = m.resolve(mat, mat, s.reduction);
  const double r_eff = 0.5 * r;
  double t_ref = kernel::hertz_contact_time(mass, r_eff, c.e_eff, s.speed);
  if (adhesive) {
    const double fc = kernel::jkr_pulloff_force(r_eff, c.work_adhesion);
    const double dc = kernel::jkr_pulloff_distance(
        kernel::jkr_zero_load_radius(r_eff, c.work_adhesion, c.e_eff), r_eff);
    t_ref = std::max(t_ref, std::sqrt(mass * dc / fc));
  }
  EngineSettings es;
  es.periodic_xy = false;
  es.floor = false;
  es.gravity = Vec3::Zero();
  es.dt = s.dt > 0 ? s.dt : t_ref / 200;
  if (t_ref / es.dt < 2)
    throw InputError("impact: time step " + format_exact(es.dt) + " s is above half the contact time " +
                     format_exact(t_ref) + " s");
  es.reduction = s.reduction;
  if (s.similarity)
    es.reduction.resting_age = 0;
  else if (s.reduction.scale_adhesion && adhesive && s.reduction.resting_age == 0)
    es.reduction.resting_age =
        kernel::resting_contact_age(mass, r_eff, c.e_eff, c.work_adhesion, s.speed);
  Engine e(m, m, mat, mat, es);
  const Vec3 n0(std::cos(s.angle), std::sin(s.angle), 0);  // from the target to the sphere
  const Vec3 v_in(-s.speed, 0, 0);
  e.add_particle(Vec3::Zero(), Vec3::Zero(), r, Vec3::Zero(), /*fixed=*/true);
  e.add_particle(2 * r * n0 + Vec3(0.02 * r, 0, 0), v_in, r);
  ImpactOutcome out;
  bool touched = false;
  std::int64_t first = -1;
  Vec3 n_touch = n0;
  // 102 reference times after a touch (20400 steps at the default step).
  const std::int64_t limit = static_cast<std::int64_t>(std::llround(102 * t_ref / es.dt));
  for (std::int64_t it = 0; it < 40 * limit; ++it) {
    e.step();
    const Vec3 d = e.positions()[1] - e.positions()[0];
    out.max_overlap = std::max(out.max_overlap, (2 * r - d.norm()) / r);
    const bool in_contact = !e.contacts().empty();
    if (in_contact && !touched) {
      touched = true;
      first = e.steps();
      n_touch = d.normalized();
    }
    if (touched && !in_contact) {
      out.contact_time = static_cast<double>(e.steps() - first) * es.dt;
      break;
    }
    if (touched && e.steps() - first > limit) {
      out.captured = true;
      break;
    }
  }
  if (out.captured && s.follow_capture > 0) {
    const std::int64_t follow =
        static_cast<std::int64_t>(s.follow_capture * r / s.speed / es.dt) + 1;
    const double slow = 1e-3 * s.speed;
    for (std::int64_t it = 0; it < follow && !e.contacts().empty(); ++it) {
      e.step();
      if (it % 100 == 0 && e.velocities()[1].norm() < slow &&
          e.angular_velocities()[1].norm() * r < slow) {
        out.settle_time = static_cast<double>(e.steps() - first) * es.dt;
        break;
      }
    }
    const Vec3 d = e.positions()[1] - e.positions()[0];
    out.swept_angle = std::acos(std::clamp(d.normalized().dot(n_touch), -1.0, 1.0));
  }
  out.steps = e.steps();
  if (!touched) throw InternalError("impact: the spheres never touched");
  if (!out.captured) {
    const Vec3 v = e.velocities()[1];
    out.normal_restitution = v.dot(n0) / -v_in.dot(n0);
    const Vec3 t = v_in - v_in.dot(n0) * n0;
    if (t.norm() > 1e-12 * s.speed) {
      const Vec3 tu = t / t.norm();
      out.tangential_ratio = v.dot(tu) / v_in.dot(tu);
    }
    out.spin = e.angular_velocities()[1][2] * r / s.speed;
  }
  return out;
}

double outcome_difference(const ImpactOutcome& a, const ImpactOutcome& b) {
  if (a.captured != b.captured) return INFINITY;
  return std::max({std::fabs(a.normal_restitution - b.normal_restitution),
                   std::fabs(a.tangential_ratio - b.tangential_ratio), std::fabs(a.spin - b.spin)});
}

TimeStepError::TimeStepError(const ImpactSetup& material, double u0) {
  if (!(u0 > 0)) throw InputError("time-step error: U0 must be > 0");
  // A dense speed set and, below, a band of steps: the error jumps with where the
  // snap-off of the JKR neck falls between two steps, so a sparse set or a single step
  // can land on a lucky phase and miss the worst case.
  for (double a : kImpactAnglesDeg)
    for (int k = 0; k <= kTimeStepSpeeds; ++k) {
      ImpactSetup s = material;
      const double lo = std::begin(kImpactSpeedsU0)[0], hi = std::end(kImpactSpeedsU0)[-1];
      s.speed = lo * std::pow(hi / lo, static_cast<double>(k) / kTimeStepSpeeds) * u0;
      s.angle = a * std::numbers::pi / 180;
      s.dt = 0;
      set_.push_back(s);
      converged_.push_back(simulate_impact(s));
    }
}

double TimeStepError::operator()(double dt) const {
  if (!(dt > 0)) throw InputError("time-step error: the step must be > 0");
  double err = 0;
  for (double b : kTimeStepBand)
    for (std::size_t k = 0; k < set_.size(); ++k) {
      ImpactSetup s = set_[k];
      s.dt = b * dt;
      err = std::max(err, outcome_difference(simulate_impact(s), converged_[k]));
    }
  return err;
}

TimeStepChoice choose_time_step(const ImpactSetup& material, double u0, double rayleigh_time,
                                double dt_max, double tolerance) {
  if (!(rayleigh_time > 0) || !(dt_max > 0) || !(tolerance > 0))
    throw InputError("time-step rule: t_R, the largest step and the tolerance must be > 0");
  const TimeStepError error(material, u0);
  TimeStepChoice c;
  double last = INFINITY;
  for (double frac : kTimeStepLadder) {
    const double dt = std::min(frac * rayleigh_time, dt_max);
    if (dt >= last) continue;  // capped to a step already tried
    last = dt;
    const double err = error(dt);
    c = {dt, dt / rayleigh_time, err, err <= tolerance, c.tried + 1};
    if (c.met) break;
  }
  return c;
}

}  // namespace pack::dem

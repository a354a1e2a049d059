// The DEM's stored threshold flags against thresholds recomputed from the same snapshot's
// forces and torques: a small deposit run to rest through pack::dem::Deposition,
// analysed with ThresholdSource::Flags and with ThresholdSource::Recompute from the
// snapshot's own metadata (mu_f, w_sim, E_sim, nu, theta_crit: the simulated contact of a
// reduced-stiffness run, with which its forces were computed).
//
// What to expect (README "Force-balance counts"): a stored flag means "capped at the last
// step"; recompute evaluates the same caps with the DEM's kernels, with F_ne the elastic
// JKR force of the stored contact radius (the snapshot's normal force also carries the
// normal dashpot, eta v_n, which the DEM's caps leave out). So the two agree to round-off;
// at a tolerance of 1e-3 recompute also flags the few contacts resting within 1e-3 of
// their cap without having been capped.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "contacts/force_balance.h"
#include "dem/deposition.h"

using namespace pack;
using namespace pack::contacts;

namespace {

// 40 spheres, strongly damped, Ad = 8 with mu_f and theta_crit of 1e-5, stopped by a loose
// speed rule while the pile still creeps, so that most contacts sit at one of their caps
// (caps of resting contacts are the real material's, F_C f^(2/5) = 16 F_C,sim at f = 1000);
// at rest in about 1 s of CPU time.
const Snapshot& deposit_at_rest(dem::StopReason& reason) {
  static dem::StopReason r = dem::StopReason::Running;
  static const Snapshot s = [] {
    dem::DemConfig c;
    c.n = 40;
    c.ad = 8.0;
    c.mu_f = 1e-5;
    c.theta_crit = 1e-5;
    c.stiffness_reduction = 1000;  // simulated E and w differ from the real ones
    c.restitution = 0.1;
    c.side_radii = 8;
    c.height_radii = 8;
    c.check_every = 500;
    c.rest_speed = 1e-2;
    c.rest_energy = 1e-4;
    c.max_steps = 2000000;
    dem::Deposition run(c);
    r = run.run([](const dem::Deposition&) {});
    return run.snapshot();
  }();
  reason = r;
  return s;
}

constexpr std::uint32_t kBits[3] = {kContactSliding, kContactRolling, kContactTwisting};
constexpr const char* kNames[3] = {"sliding", "rolling", "twisting"};

struct Compare {
  std::size_t stored[3] = {0, 0, 0};
  std::size_t missed[3] = {0, 0, 0};  // stored, not recomputed
  std::size_t extra[3] = {0, 0, 0};   // recomputed, not stored
};

Compare compare(const ForceBalance& stored, const ForceBalance& re) {
  Compare c;
  for (std::size_t k = 0; k < stored.flags.size(); ++k)
    for (int b = 0; b < 3; ++b) {
      const bool st = stored.flags[k] & kBits[b], rc = re.flags[k] & kBits[b];
      c.stored[b] += st;
      c.missed[b] += st && !rc;
      c.extra[b] += !st && rc;
    }
  return c;
}

}  // namespace

TEST(ForceBalanceDem, StoredFlagsAgreeWithRecomputedThresholdsAtRest) {
  dem::StopReason reason;
  const Snapshot& s = deposit_at_rest(reason);
  ASSERT_EQ(reason, dem::StopReason::AtRest) << dem::stop_reason_name(reason);
  ASSERT_GT(s.contacts.size(), 60u);
  const std::size_t n = s.contacts.size();
  // The snapshot stores each contact's age (the caps of a young contact are the simulated
  // contact's, of a resting one the real material's): positive, at most the run's time.
  ASSERT_TRUE(s.has_contact_age);
  for (const Contact& ct : s.contacts) {
    EXPECT_GT(ct.age, 0.0);
    EXPECT_LE(ct.age, s.time);
  }
  ForceBalanceOptions flags_opt;
  flags_opt.thresholds = ThresholdSource::Flags;
  const ForceBalance stored = force_balance(s, flags_opt);
  ForceBalanceOptions re_opt;
  re_opt.thresholds = ThresholdSource::Recompute;  // every parameter from the metadata
  const ForceBalance re = force_balance(s, re_opt);
  ASSERT_TRUE(re.rolling_known && re.twisting_known && re.sliding_known) << re.note;
  EXPECT_EQ(re.n_radius_snapshot, n);
  EXPECT_EQ(re.n_fne_elastic, n);
  EXPECT_NE(re.limits.find("(metadata 'w_sim')"), std::string::npos) << re.limits;
  EXPECT_NE(re.limits.find("(metadata 'E_sim')"), std::string::npos) << re.limits;
  EXPECT_NE(re.limits.find("(metadata 'theta_crit')"), std::string::npos) << re.limits;

  const Compare c = compare(stored, re);
  for (int b = 0; b < 3; ++b) {
    // The deposit must exercise each cap, or the comparison says nothing.
    EXPECT_GT(c.stored[b], n / 5) << kNames[b];
    // Default tolerance 1e-3: every stored flag is recomputed...
    EXPECT_EQ(c.missed[b], 0u) << kNames[b];
    // ...and the contacts recompute adds (resting within 1e-3 of the cap) are few.
    EXPECT_LE(c.extra[b], std::max<std::size_t>(2, n / 20)) << kNames[b];
  }
  EXPECT_NEAR(re.frac_sliding, stored.frac_sliding, 0.05);
  EXPECT_NEAR(re.frac_rolling, stored.frac_rolling, 0.05);
  EXPECT_NEAR(re.frac_twisting, stored.frac_twisting, 0.05);

  // At a tolerance of 1e-12 only round-off separates the caps the DEM applied from the
  // recomputed ones: the same contacts, flag for flag.
  re_opt.threshold_tol = 1e-12;
  const Compare tight = compare(stored, force_balance(s, re_opt));
  for (int b = 0; b < 3; ++b) {
    EXPECT_EQ(tight.missed[b], 0u) << kNames[b];
    EXPECT_EQ(tight.extra[b], 0u) << kNames[b];
  }

  // The real material's values (what a user passes to get the real limits) are not those
  // of this run's forces: with them the caps, and so the flags, differ; the summary says
  // which values were used.
  ForceBalanceOptions real;
  real.thresholds = ThresholdSource::Recompute;
  real.work_of_adhesion = std::stod(s.metadata.at("w"));
  real.youngs_modulus = std::stod(s.metadata.at("E"));
  const ForceBalance rr = force_balance(s, real);
  const Compare cr = compare(stored, rr);
  EXPECT_GT(cr.missed[0] + cr.missed[1] + cr.missed[2] + cr.extra[0] + cr.extra[1] + cr.extra[2], 0u);
  EXPECT_NE(rr.limits.find("(--w)"), std::string::npos) << rr.limits;
  EXPECT_NE(rr.limits.find("(--youngs-modulus)"), std::string::npos) << rr.limits;
}

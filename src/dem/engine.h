// The DEM engine: particles, neighbour list (cell grid + Verlet skin), velocity-Verlet
// integration of translation and rotation, the pair loop of the contact model, gravity,
// periodic x and y, and an optional adhesive frictional floor at z = 0.
// Deterministic: the result of every step is bit-identical for any thread count, because
// each pair is computed by one thread into its own slot and the per-particle sums run in
// a fixed order (CSR row, then the transposed column, each in list order).
#pragma once
#include <cmath>
#include <cstdint>
#include <iosfwd>
#include <vector>

#include "core/errors.h"
#include "core/snapshot.h"
#include "core/spin_barrier.h"
#include "core/vec3.h"
#include "dem/contact_model.h"

namespace pack::dem {

/// Settings of the engine (SI units).
struct EngineSettings {
  double box_x = 1e-4;             // periodic length along x (m)
  double box_y = 1e-4;             // periodic length along y (m)
  bool periodic_xy = true;         // false: x and y are unbounded (two-body tests)
  bool floor = true;               // adhesive frictional floor at z = 0
  Vec3 gravity{0, 0, -9.81};       // (m/s^2)
  double dt = 1e-9;                // time step (s)
  StiffnessReduction reduction;    // real material -> simulated contact (contact_model.h)
  double skin = 0;                 // Verlet skin (m); 0: 0.1 x the largest radius
  int threads = 1;                 // OpenMP threads for the pair loop (results identical)
};

/// Per-contact history (one per neighbour-list entry and one per particle for the floor).
struct PairState {
  Vec3 xi_sliding = Vec3::Zero();  // tangential spring displacement (m)
  Vec3 xi_rolling = Vec3::Zero();  // rolling displacement (m)
  double phi_twist = 0;            // twisting angle (rad)
  double a = 0;                    // contact radius of the last step (m)
  double s = 0;                    // JKR root sqrt(a/a0) of the last step, the warm start
  double eta_jkr = 0;              // JKR normal dashpot over s: alpha sqrt(2 E* a0 m_eff)
                                   // (k_N = 2 E* a0 s^2), cached at formation (kg/s)
  double r_eff = 0, m_eff = 0;     // cached at formation: R (m), m_eff (kg)
  double a0 = 0, f_c = 0;          // cached JKR a0 (m), F_C (N)
  double inv_dc6 = 0;              // cached 1 / (6^(1/3) delta_C) (1/m): the law's scaled overlap
  double xi_crit = 0;              // critical rolling displacement of this pair (m)
  double age = 0;                  // time the contact's law has been integrated (s): its age,
                                   // less any time its spheres slept (resting caps depend on it)
  std::uint32_t flags = 0;         // ContactFlag bits of the last step
  // Whether the contact exists (the hysteresis) is not here but in the engine's touching
  // masks beside the states: most list entries do not touch, and the loops that only ask
  // that read a byte instead of this entry's cache lines.
};

/// Diagnostics of the state (read-only).
struct EnergyReport {
  double kinetic_translation = 0;  // J
  double kinetic_rotation = 0;     // J
  double max_speed = 0;            // max |v| (m/s)
  double max_surface_speed = 0;    // max |omega| r (m/s)
};

/// New cumulative shares `cut` (threads + 1 fractions from 0 to 1) from each thread's busy
/// seconds in the last window: halfway to shares proportional to the threads' speeds
/// (share / time), none below a tenth of an equal share. Unchanged if a time is not positive.
void rebalance_shares(std::vector<double>& cut, const std::vector<double>& busy_seconds);

class Engine {
 public:
  /// `particle_model` acts between particles, `wall_model` is mixed with it for the floor.
  /// Throws ModelError for a box too small for the cutoff (checked in add_particle).
  Engine(const ContactModel& particle_model, const ContactModel& wall_model,
         const Material& particle, const Material& wall, const EngineSettings& settings);

  /// Adds a sphere; `fixed` spheres never move (infinite mass). Returns its index.
  /// Throws InputError for a non-positive radius or non-finite values.
  std::size_t add_particle(const Vec3& x, const Vec3& v, double radius,
                           const Vec3& omega = Vec3::Zero(), bool fixed = false);
  /// One velocity-Verlet step (half kick, drift, forces, half kick).
  void step() { advance(1); }
  /// `steps` velocity-Verlet steps. With threads > 1 they run in one OpenMP region with
  /// two barriers per step (after the drift, after the pair and floor loops; SpinBarrier,
  /// a fifth of an OpenMP barrier's cost between distant cores); each thread
  /// integrates and sums the same particles (static schedule), so no barrier is needed
  /// between a particle's force sum and its next drift.
  void advance(std::int64_t steps);
  /// Throws NumericalError naming the particle if any position/velocity is not finite.
  void check_finite() const;

  std::size_t size() const { return x_.size(); }
  double time() const { return time_; }
  std::int64_t steps() const { return step_; }
  const EngineSettings& settings() const { return s_; }
  void set_gravity(const Vec3& g) { s_.gravity = g; }
  void set_threads(int t) { s_.threads = t < 1 ? 1 : t; }
  /// Each thread's share of the work is rebalanced from its timings every 64 steps (the
  /// numbers do not depend on it). For tests and benchmarks: fixed cumulative shares of
  /// the pair phase and of the particle phase (threads + 1 increasing fractions from 0 to
  /// 1; empty = equal shares), no rebalancing. Throws InputError for other vectors.
  void fix_thread_shares(std::vector<double> pair_cut, std::vector<double> particle_cut);
  /// Below this many particles the loops run on one thread (the result is the same;
  /// only the overhead differs). Default 256.
  void set_parallel_threshold(std::size_t n) { parallel_min_ = n; }
  const PairCoefficients& particle_coefficients() const { return pp_; }
  /// Particle pairs (not the floor) break at delta = -f delta_C instead of -delta_C (f in
  /// (0, 1]): the emulation of LAMMPS 2021's early JKR release in bench_dem_lammps.
  void set_release_overlap_fraction(double f) {
    if (!(f > 0 && f <= 1))
      throw InputError("release overlap fraction must be in (0, 1], found " + format_exact(f));
    pp_.release_overlap_fraction = f;
  }
  /// Contacts keep the simulated contact's resistances at every age (resting age 0, for
  /// particles and the floor): what the LAMMPS export runs, emulated in bench_dem_lammps.
  void keep_simulated_resistances() {
    pp_.resting_age = 0;
    pw_.resting_age = 0;
  }
  const PairCoefficients& wall_coefficients() const { return pw_; }

  const std::vector<Vec3>& positions() const { return x_; }
  const std::vector<Vec3>& velocities() const { return v_; }
  const std::vector<Vec3>& angular_velocities() const { return w_; }
  const std::vector<Vec3>& forces() const { return f_; }
  const std::vector<Vec3>& torques() const { return t_; }
  const std::vector<double>& radii() const { return r_; }
  double mass(std::size_t i) const { return m_[i]; }
  void set_velocity(std::size_t i, const Vec3& v) { v_[i] = v; }
  void set_angular_velocity(std::size_t i, const Vec3& w) { w_[i] = w; }
  /// A reflecting lid at height z (m; +inf: none): a sphere whose centre is above it while
  /// moving up has its vertical velocity reversed (as LAMMPS fix wall/reflect), so that a
  /// rebound from the pile cannot carry it away. Checked in every drift.
  void set_lid(double z) { lid_ = z; }
  double lid() const { return lid_; }
  /// External force added to particle i every step (N), e.g. a pull in a test.
  void set_external_force(std::size_t i, const Vec3& f);
  /// External torque added to particle i every step (N m).
  void set_external_torque(std::size_t i, const Vec3& t);
  /// Locks the rotation of particle i (infinite moment of inertia), e.g. for a pure
  /// sliding test.
  void lock_rotation(std::size_t i) { inv_i_[i] = 0; }

  /// Work-skipping for buried spheres at rest, meant to be called every K steps. A sphere
  /// moves if it was displaced by `displacement` or more since the previous call (or is new
  /// since then); speeds are no test, since a buried sphere rings elastically at ~1e-3 U0
  /// with an amplitude of ~1e-5 r_p after every landing. Let z_low be the lowest centre of
  /// a moving sphere. Every other mobile sphere with z < z_low - depth is frozen: v = omega
  /// = 0, it is not integrated, and pairs of two frozen spheres are not evaluated (their
  /// history and last forces are kept), so a frozen pile acts on its mobile neighbours like
  /// a rigid substrate. Frozen spheres with z >= z_low - depth are woken, so motion that
  /// comes within `depth` of the frozen region releases it. Deterministic (any thread
  /// count). Returns the number of frozen spheres.
  std::size_t update_frozen(double depth, double displacement);
  std::size_t frozen_count() const { return n_frozen_; }
  bool frozen(std::size_t i) const { return frozen_[i] != 0; }
  /// Freezes every mobile sphere i with mask[i] != 0 as it is: unlike update_frozen its
  /// velocities are kept, so that wake_all() resumes it exactly where it stopped (the
  /// sleeping pile of Deposition). Returns the number of frozen spheres.
  std::size_t freeze(const std::vector<std::uint8_t>& mask);
  /// Wakes every frozen sphere.
  void wake_all();

  /// Which spheres hang on the floor through contacts (1) and which do not (0). A pair
  /// flying after a rebound keeps its one contact, so "touches something" is not enough.
  std::vector<std::uint8_t> held_by_floor() const;
  /// Top of the pile: the highest z + r of a sphere held by the floor through contacts
  /// (m); 0 when none touches the floor. Spheres touching each other in flight are not the
  /// pile.
  double pile_top() const;
  EnergyReport energy() const;
  /// Kinetic energies of sphere i (J): (1/2) m v^2 and (1/2) (2/5 m r^2) omega^2.
  double translational_energy(std::size_t i) const { return 0.5 * m_[i] * v_[i].squaredNorm(); }
  double rotational_energy(std::size_t i) const {
    return 0.5 * (0.4 * m_[i] * r_[i] * r_[i]) * w_[i].squaredNorm();
  }
  /// The current contact list (forces and torques on i), recomputed from the stored
  /// history without changing it (src/README.md, "Contact models are sets of parts":
  /// diagnostics never update history).
  std::vector<Contact> contacts() const;
  /// Number of neighbour-list rebuilds so far (for benchmarks).
  std::int64_t rebuilds() const { return rebuilds_; }

  /// Binary checkpoint of the complete state; load() restores it so that the continued
  /// run is bit-identical. load() throws InputError on a bad or mismatched file.
  void save(std::ostream& out) const;
  void load(std::istream& in, const std::string& where);

 private:
  struct PairOut {
    Vec3 force;     // on i (j gets -force)
    Vec3 torque_i;  // on i
    Vec3 torque_j;  // on j
  };
  /// Rebuilds the neighbour list. Called by every thread of the enclosing parallel region
  /// (the rows are shared among them) or alone; the list is the same for any thread count.
  void build_neighbours();
  void bin_particles();  // the cell grid of the rebuild (one thread)
  void split_pair_rows();  // split_work_ and pair_split_ from the new list
  void finish_rebuild();  // swap in the new list, transposed index, references (one thread)
  /// The row of i (entries j > i inside the cutoff, increasing) appended to `row`.
  void neighbour_row(std::size_t i, std::vector<std::uint32_t>& row) const;
  /// True if a sphere just added as the last particle is so far from every other one that
  /// it can enter the list with an empty row, without a rebuild (engine.cpp says why).
  bool outside_every_cutoff(std::size_t last) const;
  bool needs_rebuild() const;
  void check_list() const;  // InternalError if a rebuild lost an active contact
  /// Forces at the current positions; then v += kick F/m, omega += kick T/I (0: none).
  void compute_forces(double kick);
  /// The steps of advance() on the threads of the enclosing region (`team`) or alone.
  void run_steps(std::int64_t steps, bool team);
  /// First half kick and drift of particle i; true if it moved more than half the skin
  /// since the last neighbour rebuild.
  bool drift(std::size_t i);
  /// Pair loop, floor loop, force sums and the closing half kick (kick 0: none).
  void forces_in_team(bool team, double kick);
  /// body(i) for every particle: on s_.threads OpenMP threads from parallel_min_
  /// particles on, else a plain loop (an OpenMP region costs futex calls even when it
  /// runs on one thread: 5 per step, ~20 % of a one-thread run).
  template <class F>
  void for_particles(F&& body) {
    if (s_.threads > 1 && x_.size() >= parallel_min_) {
#pragma omp parallel num_threads(s_.threads)
      for_particles_in_team(true, true, body);
    } else {
      for_particles_in_team(false, true, body);
    }
  }
  /// body(i) for the particles a step integrates: every particle, or live_ while some
  /// are frozen; shared among the threads of the enclosing region if `team` (no barrier).
  template <class F>
  void for_live_in_team(bool team, F&& body) {
    if (n_frozen_ == 0) return for_particles_in_team(team, /*wait=*/false, body);
    std::size_t k0 = 0, k1 = live_.size();
    if (team) share_block(live_.size(), particle_cut_, k0, k1);
    for (std::size_t k = k0; k < k1; ++k) body(static_cast<std::size_t>(live_[k]));
  }
  /// The calling thread's equal share [k0, k1) of n items.
  void equal_block(std::size_t n, std::size_t& k0, std::size_t& k1) const;
  /// body(i) for every particle, shared among the threads of the enclosing parallel
  /// region if `team` (with a barrier at the end if `wait`), else a plain loop.
  template <class F>
  void for_particles_in_team(bool team, bool wait, F&& body) {
    const std::int64_t n = static_cast<std::int64_t>(x_.size());
    if (!team) {
      for (std::int64_t i = 0; i < n; ++i) body(static_cast<std::size_t>(i));
    } else {
      std::size_t i0, i1;
      particle_block(i0, i1);
      for (std::size_t i = i0; i < i1; ++i) body(i);
      if (wait) {
#pragma omp barrier
      }
    }
  }
  /// The calling thread's pair rows and floor contacts: its block of split_pair_rows, or
  /// equal blocks while no split fits.
  void team_block(std::size_t& i0, std::size_t& i1) const;
  /// The calling thread's particles for the drift and the sums, whose cost is nearly the
  /// same per particle: blocks by the particle shares (equal to start, then following the
  /// threads' timings). (Using the pair blocks here left the thread with the
  /// light, young rows most of the particles; measured: 20 % of a two-thread step waiting.)
  void particle_block(std::size_t& i0, std::size_t& i1) const;
  void accumulate(std::size_t i);  // f_[i], t_[i] from the stored pair outputs
  void step_barrier();  // the calling thread waits for its team (step_barrier_)
  /// The calling thread's block [k0, k1) of n items under cumulative shares `cut`
  /// (equal blocks while `cut` is not sized for the team).
  void share_block(std::size_t n, const std::vector<double>& cut, std::size_t& k0,
                   std::size_t& k1) const;
  /// New shares from the last window's timings (one thread, between two barriers).
  void balance_shares();
  void place_pair_split();  // pair_split_ from split_work_ and pair_cut_
  void prepare_team();      // barrier, timings and shares for a region of s_.threads
  template <bool kAdh, bool kDamp, bool kSlide, bool kRoll, bool kTwist>
  void pair_loop(bool team);
  template <bool kAdh, bool kDamp, bool kSlide, bool kRoll, bool kTwist>
  void wall_loop(bool team);
  Vec3 min_image(const Vec3& d) const;
  void form_contact(PairState& st, double ri, double rj, double inv_mi, double inv_mj,
                    const PairCoefficients& c) const;

  EngineSettings s_;
  PairCoefficients pp_, pw_;
  double cutoff_extra_ = 0;  // largest delta_C + skin beyond r_i + r_j (m)
  double skin_ = 0;
  double r_max_ = 0;
  double density_ = 0;  // rho_p of the particles (kg/m^3)

  std::vector<Vec3> x_, v_, w_, f_, t_, fext_, text_;
  std::vector<double> r_, m_, inv_m_, inv_i_;
  std::vector<std::uint8_t> frozen_;  // 1: frozen by update_frozen()
  std::size_t n_frozen_ = 0;
  // While spheres are frozen the step visits only the others: live_ lists the particles
  // not frozen, live_rows_ the rows holding one of them (i or a j of its row), both
  // ascending. Rebuilt by update_live() at every freeze, wake, injection and rebuild.
  std::vector<std::uint32_t> live_, live_rows_;
  void update_live();
  std::vector<Vec3> x_check_;  // positions at the last update_frozen()
  // Neighbour list (CSR over i, entries j > i in increasing order).
  std::vector<std::uint32_t> row_start_, nbr_;
  std::vector<PairState> state_;
  std::vector<std::uint8_t> touching_;  // per list entry: 1 while its contact exists
  std::vector<PairOut> out_;
  std::vector<std::uint32_t> col_start_, col_entry_;  // transposed: entries with j == col
  std::vector<PairState> wall_state_;
  std::vector<std::uint8_t> wall_touching_;  // per sphere: 1 while its floor contact exists
  std::vector<PairOut> wall_out_;
  std::vector<Vec3> x_ref_;  // positions at the last rebuild
  // Work arrays of the rebuild, kept between rebuilds (no allocation per rebuild).
  struct Grid {
    bool all_pairs = true;
    int nx = 0, ny = 0, nz = 0;
    double cx = 0, cy = 0, cell = 0, zmin = 0;
  } grid_;
  std::vector<std::uint32_t> cell_of_, cell_start_, order_, new_start_, new_nbr_;
  std::vector<std::uint32_t> fill_;  // fill cursors of the counting sorts
  std::vector<double> split_work_;   // cumulative row work (split_pair_rows)
  std::vector<PairState> new_state_;
  std::vector<std::uint8_t> new_touching_;
  std::vector<std::vector<std::uint32_t>> rows_;  // per thread: its rows, concatenated
  std::vector<std::size_t> pair_split_;  // thread t's pair rows: [split[t], split[t + 1])
  // Each thread's share of the pair phase (in split_pair_rows' work units) and of the
  // particle phase (drift and sums, in particles), as cumulative fractions [0, ..., 1];
  // rebalanced from the threads' timings every kBalanceSteps steps (balance_shares).
  // Which thread does what changes no number: every entry and every particle's sum is
  // computed the same way by any thread.
  std::vector<double> pair_cut_, particle_cut_;
  struct alignas(64) PhaseTimes {  // one thread's busy seconds in the current window
    double pair = 0, particles = 0;
    double since = 0;  // when its particle phase began (after the pair phase's barrier)
  };
  static constexpr int kBalanceSteps = 64;  // steps per timing window (~1-3 ms at N = 1000)
  bool shares_fixed_ = false;  // fix_thread_shares: no rebalancing
  std::vector<PhaseTimes> phase_times_;
  bool lost_contact_ = false;  // a rebuild dropped an active contact (InternalError after)
  double lid_ = INFINITY;  // reflecting lid (m)
  bool rebuild_pending_ = true;
  std::vector<unsigned char> moved_far_;  // per thread: a particle left half the skin
  SpinBarrier step_barrier_;  // the two barriers of every step (reset before each region)
  bool forces_valid_ = false;
  bool has_fext_ = false;
  std::size_t parallel_min_ = 256;
  double time_ = 0;
  std::int64_t step_ = 0;
  std::int64_t rebuilds_ = 0;
};

}  // namespace pack::dem

// The paper's deposition protocol on top of the engine: spheres injected one by one at
// random horizontal positions from the plane z = H with downward speed U0, under gravity,
// periodic in x and y, onto an adhesive frictional floor; the stop rule; snapshots and
// checkpoints of the whole run.
//
// Injection rule: sphere k is due at time k * interval; at the first step at or after
// that time it is placed at (x, y, z_top + H) with x, y uniform in [0, L) from a
// counter-based hash of (seed, k, attempt), so no generator state exists; z_top is the
// top of the pile (the highest point of a sphere held by the floor through contacts;
// spheres touching each other in flight are not the pile; 0 before the first landing), so
// that the plane rises with a loose pile and every sphere falls H onto it. An attempt is refused if any sphere lies within
// r_k + r_j + delta_C (no overlap, not even inside the JKR tail); after insert_tries
// refused attempts the sphere waits for the next step (counted). A reflecting lid one
// diameter above the injection plane (never lowered) sends spheres that rebound off the
// pile back down: with a realistic restitution and the weak (scaled) gravity, a rebound
// at 0.2 m/s would otherwise fly centimetres high and take ~10^8 steps to come back.
//
// Stop rule (checked every check_every steps): all N injected AND max |v| < rest_speed U0
// AND max |omega| r < rest_speed U0 AND mean kinetic energy (translation + rotation)
// < rest_energy (1/2) m U0^2 -> "at rest" (speed rule); or, all N injected, every sphere
// held by the floor through contacts, none at a sliding or rolling limit, and the same
// touching pairs for rest_window -> "at rest" (network rule: what is left is elastic
// ringing about a final network, and spin about a contact normal slipping at the twisting
// limit, which moves no centre); otherwise max_steps -> "step limit",
// max_time -> "time limit", and "stalled" when a sphere has waited stall_time to be
// injected, or when, once all are in, the distance to rest (the largest of the three
// ratios above) has made no new low (1 % below the lowest so far) for stall_time.
//
// Sleeping pile (once all N are in, pile_sleep on): when the spheres held by the floor are
// at rest by the speed limits above, or by the network rule's (their network settled), with
// no contact at a sliding or rolling limit, and every other sphere is far above them, they are frozen as they
// are (Engine::freeze) until one of those comes within reach; src/dem/README.md, "The sleeping pile".
#pragma once
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/snapshot.h"
#include "dem/config.h"
#include "dem/engine.h"

namespace pack::dem {

enum class StopReason { Running, AtRest, StepLimit, TimeLimit, Stalled };

/// One injection as it happened: before step `step`, at `position`, radius `radius`.
struct Insertion {
  std::int64_t step = 0;
  Vec3 position = Vec3::Zero();
  double radius = 0;
};
const char* stop_reason_name(StopReason r) noexcept;

class Deposition {
 public:
  /// Derives everything from `config` (throws as derive() does) and sets up the scene.
  explicit Deposition(const DemConfig& config);
  /// Advances by at most `steps` steps; returns the stop reason (Running if none yet).
  StopReason advance(std::int64_t steps);
  /// Runs to the stop rule; `on_check` (if set) is called at every stop-rule check.
  template <class F>
  StopReason run(F&& on_check) {
    while (status_ == StopReason::Running) {
      advance(config_.check_every);
      on_check(*this);
    }
    return status_;
  }
  StopReason status() const { return status_; }
  /// Which rule found the run at rest: "speed", "network", or "" while not at rest.
  const char* rest_rule() const {
    return status_ != StopReason::AtRest ? "" : network_rest_ ? "network" : "speed";
  }
  std::int64_t inserted() const { return inserted_; }
  std::int64_t deferred_insertions() const { return deferred_; }
  /// Every injection of this run so far (for --emit-lammps replays and benchmarks).
  const std::vector<Insertion>& insertions() const { return log_; }
  const Engine& engine() const { return *engine_; }
  Engine& engine() { return *engine_; }
  const DemConfig& config() const { return config_; }
  const Derived& derived() const { return derived_; }

  /// The current state as a snapshot: positions, radii, velocities, angular velocities,
  /// the contact list, the box (periodic x y, open z from 0 to above H) and every input,
  /// derived value and the stop reason as metadata.
  Snapshot snapshot() const;

  /// Checkpoint of the complete run (engine + protocol counters); resume() continues it
  /// bit-identically. The config must match (checked by its metadata text), except the
  /// stop rule's limits (rest_speed, rest_energy, rest_window): with other ones the run
  /// continues under them, a run found at rest or stalled by the old ones is checked
  /// again, and the snapshot's `stop_rule_changed` records every such change.
  void save_checkpoint(const std::string& path) const;
  void resume(const std::string& path);
  /// What the last resume() changed in the stop rule ("rest_speed 0.001 -> 1e-06, ..."),
  /// "" if nothing.
  const std::string& stop_rule_change() const { return last_stop_rule_change_; }

 private:
  void try_insert();
  /// The largest of max|v|, max|omega| r (over rest_speed U0) and the mean kinetic energy
  /// (over rest_energy (1/2) m U0^2): below 1 means at rest.
  double distance_to_rest() const;
  /// The stop rule's limit on the mean kinetic energy per sphere, rest_energy (1/2) m U0^2 (J).
  double rest_energy_limit() const;
  void check_stall(double distance);
  /// The engine's contact list, made at most once per stop-rule check (on first use).
  struct CheckContacts {
    const Engine& engine;
    std::optional<std::vector<Contact>> list;
    const std::vector<Contact>& get() {
      if (!list) list = engine.contacts();
      return *list;
    }
  };
  /// Follows the contact network at a check once all spheres are in: whether a contact is
  /// at a sliding or rolling limit, whether every sphere is held by the floor, since when the touching pairs
  /// have been the same (none at a limit throughout).
  void track_network(CheckContacts& contacts);
  /// The same pairs, none at a limit, for rest_window (as of the last track_network).
  bool network_settled() const;
  /// The network rule: the network has settled and every sphere is held by the floor
  /// through contacts (src/dem/README.md, "The deposition protocol").
  bool network_at_rest() const;
  /// The sleeping pile (src/dem/README.md, "The sleeping pile"), at every check once all
  /// spheres are in: puts the spheres held by the floor to sleep when they are at rest by
  /// the speed rule's limits or their network has settled, and every other sphere is far
  /// above them; wakes them before one can reach them.
  void update_sleep(CheckContacts& contacts);
  /// The distance within which a sphere that has not landed wakes the pile (m).
  double sleep_reach() const;

  DemConfig config_;
  Derived derived_;
  std::unique_ptr<Engine> engine_;
  std::int64_t inserted_ = 0;
  std::int64_t deferred_ = 0;
  double waiting_since_ = -1;       // time the pending sphere first failed to fit (s), -1: none
  double best_distance_ = INFINITY; // lowest distance_to_rest() once all are in
  double best_time_ = 0;            // when it was reached (s)
  std::vector<Insertion> log_;
  StopReason status_ = StopReason::Running;
  std::uint64_t network_hash_ = 0;  // hash of the sorted contact pairs at the last check
  double network_since_ = -1;       // since when that network has held, still (s); -1: not
  bool network_rest_ = false;       // the run came to rest by the network rule
  bool network_quiet_ = false;      // last check: no sliding or rolling limit (not checkpointed:
  bool network_held_ = false;       //   recomputed at every check before use)
  std::vector<std::uint8_t> network_pile_;  // held_by_floor() of that check, when quiet
  std::int64_t sleeps_ = 0;         // times the pile fell asleep
  std::int64_t slept_steps_ = 0;    // steps during which it slept
  std::string stop_rule_changes_;   // every change of the stop rule's limits on resume
  std::string last_stop_rule_change_;  // the one made by this object's resume(), "" if none
};

}  // namespace pack::dem

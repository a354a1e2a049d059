#include "dem/deposition.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string_view>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/random.h"
#include "dem/contact_kernels.h"

namespace pack::dem {

const char* stop_reason_name(StopReason r) noexcept {
  switch (r) {
    case StopReason::Running: return "running";
    case StopReason::AtRest: return "at rest";
    case StopReason::StepLimit: return "step limit";
    case StopReason::TimeLimit: return "time limit";
    case StopReason::Stalled: return "stalled";
  }
  return "?";
}

Deposition::Deposition(const DemConfig& config) : config_(config), derived_(derive(config)) {
  ModelSet ms = make_models(config_, derived_);
  EngineSettings s;
  s.box_x = s.box_y = derived_.box_side;
  s.periodic_xy = true;
  s.floor = true;
  s.gravity = Vec3(0, 0, -derived_.gravity_sim);
  s.dt = derived_.dt;
  s.threads = config_.threads;
  s.reduction = ms.reduction;
  engine_ = std::make_unique<Engine>(ms.particle, ms.wall, ms.particle_material,
                                     ms.wall_material, s);
  if (!config_.thread_balance) engine_->fix_thread_shares({}, {});
}

void Deposition::try_insert() {
  while (inserted_ < config_.n &&
         engine_->time() + 0.5 * derived_.dt >= static_cast<double>(inserted_) * derived_.interval) {
    const std::uint64_t k = static_cast<std::uint64_t>(inserted_);
    double radius = derived_.r_p;
    if (config_.r_p_spread > 0)
      radius *= 1 + config_.r_p_spread * (2 * counter_uniform(config_.seed, k, 0xffff, 3) - 1);
    const double dc_max = derived_.delta_c_radii * derived_.r_p * (1 + config_.r_p_spread);
    const double z = engine_->pile_top() + derived_.height;
    // The lid rides one diameter above the injection plane: rebounds return to the pile.
    engine_->set_lid(std::max(engine_->lid() == INFINITY ? 0.0 : engine_->lid(), z + 2 * derived_.r_p));
    bool placed = false;
    for (int attempt = 0; attempt < config_.insert_tries && !placed; ++attempt) {
      const Vec3 x(derived_.box_side * counter_uniform(config_.seed, k, attempt, 0),
                   derived_.box_side * counter_uniform(config_.seed, k, attempt, 1), z);
      bool free = true;
      const auto& pos = engine_->positions();
      const auto& rad = engine_->radii();
      for (std::size_t j = 0; j < engine_->size() && free; ++j) {
        Vec3 d = pos[j] - x;
        d[0] -= derived_.box_side * std::nearbyint(d[0] / derived_.box_side);
        d[1] -= derived_.box_side * std::nearbyint(d[1] / derived_.box_side);
        const double lim = radius + rad[j] + dc_max;
        if (d.squaredNorm() < lim * lim) free = false;
      }
      if (free) {
        log_.push_back({engine_->steps(), x, radius});
        engine_->add_particle(x, Vec3(0, 0, -derived_.injection_speed), radius);
        placed = true;
      }
    }
    if (!placed) {
      ++deferred_;
      if (waiting_since_ < 0) waiting_since_ = engine_->time();
      return;  // wait one step
    }
    waiting_since_ = -1;
    ++inserted_;
  }
}

double Deposition::rest_energy_limit() const {
  const double m = config_.rho_p * 4.0 / 3.0 * std::numbers::pi * std::pow(derived_.r_p, 3);
  return config_.rest_energy * 0.5 * m * config_.u0 * config_.u0;
}

double Deposition::distance_to_rest() const {
  const EnergyReport e = engine_->energy();
  const double v_lim = config_.rest_speed * config_.u0;
  const double ke_lim = rest_energy_limit();
  const double mean_ke = (e.kinetic_translation + e.kinetic_rotation) /
                         static_cast<double>(std::max<std::size_t>(1, engine_->size()));
  return std::max({e.max_speed / v_lim, e.max_surface_speed / v_lim, mean_ke / ke_lim});
}

void Deposition::check_stall(double distance) {
  const double t = engine_->time();
  if (waiting_since_ >= 0 && t - waiting_since_ >= derived_.stall_time) {
    status_ = StopReason::Stalled;
    return;
  }
  if (inserted_ < config_.n) return;
  if (distance < 0.99 * best_distance_) {
    best_distance_ = distance;
    best_time_ = t;
  } else if (t - best_time_ >= derived_.stall_time) {
    status_ = StopReason::Stalled;
  }
}

namespace {
// The limits at which a contact moves the spheres' centres. A contact slipping at its
// twisting limit only turns a sphere about the contact normal: no centre moves and no
// contact changes (spin that turns a sphere against another contact meets that contact's
// rolling or sliding limit), so it does not keep a network from settling; at mu_f = 1e-4
// one such spinning sphere would hold a run for ~1e7 steps (src/dem/README.md).
constexpr std::uint32_t kAtLimit = kContactSliding | kContactRolling;
}  // namespace

void Deposition::track_network(CheckContacts& contacts) {
  network_quiet_ = network_held_ = false;
  if (derived_.rest_window <= 0) return;
  const std::vector<Contact>& cs = contacts.get();
  std::vector<std::pair<std::int64_t, std::int64_t>> pairs;
  pairs.reserve(cs.size());
  bool quiet = true;
  for (const Contact& c : cs) {
    if (c.flags & kAtLimit) quiet = false;
    pairs.emplace_back(c.i, c.j);
  }
  if (!quiet) {
    network_since_ = -1;
    return;
  }
  network_quiet_ = true;
  network_pile_ = engine_->held_by_floor();
  network_held_ = std::find(network_pile_.begin(), network_pile_.end(), 0) == network_pile_.end();
  // Whether every sphere is held does not enter the clock: a sphere becomes held (or stops
  // being held) only by a contact that forms (or breaks), which changes the hash anyway.
  std::sort(pairs.begin(), pairs.end());
  std::uint64_t h = pairs.size();
  for (const auto& [i, j] : pairs) {
    h = splitmix64(h) ^ static_cast<std::uint64_t>(i);
    h = splitmix64(h) ^ static_cast<std::uint64_t>(j + 1);
  }
  if (network_since_ < 0 || h != network_hash_) {
    network_hash_ = h;
    network_since_ = engine_->time();
  }
}

bool Deposition::network_settled() const {
  return network_quiet_ && network_since_ >= 0 &&
         engine_->time() - network_since_ >= derived_.rest_window;
}

bool Deposition::network_at_rest() const { return network_held_ && network_settled(); }

namespace {
// Steps of the engine's clock (time += dt per step, the same float recurrence) from `t`
// until `reached(t)` holds, at most `cap`.
template <class F>
std::int64_t steps_until(double t, double dt, std::int64_t cap, F&& reached) {
  std::int64_t k = 0;
  while (k < cap && !reached(t)) {
    t += dt;
    ++k;
  }
  return k;
}
}  // namespace

double Deposition::sleep_reach() const {
  // How far a sphere that has not landed can move towards the pile before the next check:
  // twice the fastest one's speed (a collision between two of them can add their speeds)
  // plus what gravity adds, doubled again as a margin.
  const Engine& e = *engine_;
  double v_max = 0;
  for (std::size_t i = 0; i < e.size(); ++i)
    if (!e.frozen(i)) v_max = std::max(v_max, e.velocities()[i].norm());
  const double t = static_cast<double>(config_.check_every) * derived_.dt;
  return 2 * (2 * v_max * t + derived_.gravity_sim * t * t);
}

void Deposition::update_sleep(CheckContacts& contacts) {
  if (!config_.pile_sleep || config_.freeze_depth > 0 || inserted_ < config_.n) return;
  Engine& e = *engine_;
  const std::size_t n = e.size();
  const auto& x = e.positions();
  const auto& r = e.radii();
  // Lowest point of a moving sphere above the highest point of the pile.
  auto clearance = [&](const std::vector<std::uint8_t>& pile) {
    double top = 0, low = INFINITY;
    for (std::size_t i = 0; i < n; ++i) {
      if (pile[i]) top = std::max(top, x[i][2] + r[i]);
      else low = std::min(low, x[i][2] - r[i]);
    }
    return low - top;
  };
  if (e.frozen_count() > 0) {  // asleep: wake before a moving sphere can reach the pile
    std::vector<std::uint8_t> pile(n);
    for (std::size_t i = 0; i < n; ++i) pile[i] = e.frozen(i) ? 1 : 0;
    if (clearance(pile) <= sleep_reach()) e.wake_all();
    return;
  }
  // No contact at a sliding or rolling limit (track_network ran at this check and then also
  // found the pile).
  if (!network_quiet_) return;
  const std::vector<std::uint8_t>& pile = network_pile_;
  std::size_t held = 0, moving = 0;
  double ke = 0;
  bool slow = true;
  const double v_lim = config_.rest_speed * config_.u0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!pile[i]) {
      ++moving;
      continue;
    }
    ++held;
    const Vec3& v = e.velocities()[i];
    const Vec3& w = e.angular_velocities()[i];
    if (v.norm() >= v_lim || w.norm() * r[i] >= v_lim) slow = false;
    ke += e.translational_energy(i) + e.rotational_energy(i);
  }
  if (moving == 0 || held == 0) return;
  // At rest by the speed rule's limits, or by the network rule's: the same touching pairs,
  // none at a limit, for rest_window (what is left is elastic ringing about the network).
  const bool at_rest = slow && ke / static_cast<double>(held) < rest_energy_limit();
  if (!at_rest && !network_settled()) return;
  // Twice the wake distance, so that a pile does not fall asleep just to be woken.
  if (clearance(pile) <= 2 * sleep_reach()) return;
  e.freeze(pile);
  ++sleeps_;
}

StopReason Deposition::advance(std::int64_t steps) {
  const double dt = derived_.dt;
  std::int64_t done = 0;
  while (done < steps && status_ == StopReason::Running) {
    try_insert();
    // The engine runs without interruption up to the next event: an injection falling
    // due (or every step while one waits for room), a stop-rule check, a limit.
    const std::int64_t st = engine_->steps();
    std::int64_t chunk = std::min(steps - done, config_.check_every - st % config_.check_every);
    if (config_.max_steps > 0) chunk = std::min(chunk, std::max<std::int64_t>(1, config_.max_steps - st));
    if (inserted_ < config_.n) {
      if (waiting_since_ >= 0) {
        chunk = 1;
      } else {
        const double due = static_cast<double>(inserted_) * derived_.interval;
        chunk = std::max<std::int64_t>(1, std::min(chunk, 1 + steps_until(engine_->time() + dt, dt, chunk,
                                                   [&](double t) { return t + 0.5 * dt >= due; })));
      }
    }
    if (config_.max_time > 0)
      chunk = std::max<std::int64_t>(1, std::min(chunk, 1 + steps_until(engine_->time() + dt, dt, chunk,
                                                 [&](double t) { return t >= config_.max_time; })));
    const bool asleep = config_.freeze_depth <= 0 && engine_->frozen_count() > 0;
    engine_->advance(chunk);
    done += chunk;
    if (asleep) slept_steps_ += chunk;
    const std::int64_t now = engine_->steps();
    if (now % config_.check_every == 0) {
      engine_->check_finite();
      if (config_.freeze_depth > 0)
        engine_->update_frozen(config_.freeze_depth * derived_.r_p, config_.freeze_displacement * derived_.r_p);
      // Listed once per check for both rules (freezing and waking change no contact).
      CheckContacts contacts{*engine_, std::nullopt};
      if (inserted_ >= config_.n) track_network(contacts);
      update_sleep(contacts);
      const double dist = distance_to_rest();
      if (inserted_ >= config_.n && dist < 1) {
        status_ = StopReason::AtRest;
      } else if (inserted_ >= config_.n && network_at_rest()) {
        status_ = StopReason::AtRest;
        network_rest_ = true;
      } else {
        check_stall(dist);
      }
    }
    if (status_ == StopReason::Running && config_.max_steps > 0 && now >= config_.max_steps)
      status_ = StopReason::StepLimit;
    if (status_ == StopReason::Running && config_.max_time > 0 && engine_->time() >= config_.max_time)
      status_ = StopReason::TimeLimit;
    // A run that ends leaves no sphere asleep (the snapshot and a resumed run see it whole).
    if (status_ != StopReason::Running && config_.freeze_depth <= 0) engine_->wake_all();
  }
  return status_;
}

Snapshot Deposition::snapshot() const {
  Snapshot s;
  const Engine& e = *engine_;
  const std::size_t n = e.size();
  double ztop = derived_.height + 2 * derived_.r_p;
  for (std::size_t i = 0; i < n; ++i) ztop = std::max(ztop, e.positions()[i][2] + 2 * e.radii()[i]);
  s.box.lo = {0, 0, 0};
  s.box.hi = {derived_.box_side, derived_.box_side, ztop};
  s.box.periodic = {true, true, false};
  for (std::size_t i = 0; i < n; ++i) {
    s.id.push_back(static_cast<std::int64_t>(i + 1));
    s.position.push_back(e.positions()[i]);
    s.radius.push_back(e.radii()[i]);
    s.type.push_back(1);
    s.velocity.push_back(e.velocities()[i]);
    s.angular_velocity.push_back(e.angular_velocities()[i]);
  }
  s.step = e.steps();
  s.time = e.time();
  s.has_contacts = true;
  s.contacts = e.contacts();
  s.has_contact_age = true;
  s.metadata = run_metadata(config_, derived_);
  s.set_meta("stop_reason", stop_reason_name(status_));
  if (status_ == StopReason::AtRest) s.set_meta("rest_rule", std::string(rest_rule()));
  s.set_meta("inserted", static_cast<double>(inserted_));
  s.set_meta("deferred_insertions", static_cast<double>(deferred_));
  s.set_meta("steps", static_cast<double>(e.steps()));
  s.set_meta("simulated_time", e.time());
  s.set_meta("frozen_at_end", static_cast<double>(e.frozen_count()));
  s.set_meta("pile_sleeps", static_cast<double>(sleeps_));
  s.set_meta("pile_sleep_steps", static_cast<double>(slept_steps_));
  if (!stop_rule_changes_.empty()) s.set_meta("stop_rule_changed", stop_rule_changes_);
  // The engine sets every ContactFlag itself, so analyses may trust the flags instead of
  // recomputing thresholds (and learn the rolling/twisting fractions).
  s.set_meta("contact_flags", std::string("present"));
  s.source = "dem-pack";
  return s;
}

namespace {
constexpr char kSleepTag[8] = {'p', 'i', 'l', 'e', 's', 'l', 'p', '1'};
constexpr char kStopRuleTag[8] = {'s', 't', 'o', 'p', 'r', 'u', 'l', '1'};

// The inputs that decide only when a run counts as at rest: a checkpoint resumes under
// other values of them (src/dem/README.md, "The deposition protocol").
constexpr std::string_view kStopRuleKeys[] = {"rest_speed", "rest_energy", "rest_window"};

bool is_stop_rule_key(const std::string& k) {
  return std::find(std::begin(kStopRuleKeys), std::end(kStopRuleKeys), k) != std::end(kStopRuleKeys);
}

std::map<std::string, std::string> signature_entries(const std::string& sig) {
  std::map<std::string, std::string> m;
  std::istringstream in(sig);
  for (std::string line; std::getline(in, line);) {
    const auto eq = line.find('=');
    if (eq != std::string::npos) m[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return m;
}

std::string config_signature(const DemConfig& c, const Derived& d) {
  std::string sig;
  // The step itself is compared (dt), not how it was chosen: a run of the fixed 0.1 t_R
  // resumes under --dt-rayleigh 0.1.
  for (const auto& [k, v] : run_metadata(c, d))
    if (k != "dt_rule" && k != "dt_error") sig += k + "=" + v + "\n";
  return sig;
}
}  // namespace

void Deposition::save_checkpoint(const std::string& path) const {
  AtomicFile f(path, true);
  std::ofstream& o = f.stream();
  const std::string sig = config_signature(config_, derived_);
  const std::uint64_t len = sig.size();
  o.write(reinterpret_cast<const char*>(&len), sizeof len);
  o.write(sig.data(), static_cast<std::streamsize>(len));
  o.write(reinterpret_cast<const char*>(&inserted_), sizeof inserted_);
  o.write(reinterpret_cast<const char*>(&deferred_), sizeof deferred_);
  const int st = static_cast<int>(status_);
  o.write(reinterpret_cast<const char*>(&st), sizeof st);
  o.write(reinterpret_cast<const char*>(&waiting_since_), sizeof waiting_since_);
  o.write(reinterpret_cast<const char*>(&best_distance_), sizeof best_distance_);
  o.write(reinterpret_cast<const char*>(&best_time_), sizeof best_time_);
  o.write(reinterpret_cast<const char*>(&network_hash_), sizeof network_hash_);
  o.write(reinterpret_cast<const char*>(&network_since_), sizeof network_since_);
  const std::uint8_t nr = network_rest_ ? 1 : 0;
  o.write(reinterpret_cast<const char*>(&nr), sizeof nr);
  engine_->save(o);
  // Trailer (absent in checkpoints written before the sleeping pile: counters 0).
  o.write(kSleepTag, sizeof kSleepTag);
  o.write(reinterpret_cast<const char*>(&sleeps_), sizeof sleeps_);
  o.write(reinterpret_cast<const char*>(&slept_steps_), sizeof slept_steps_);
  // Second trailer (absent before stop rules could change on resume): their history.
  o.write(kStopRuleTag, sizeof kStopRuleTag);
  const std::uint64_t hl = stop_rule_changes_.size();
  o.write(reinterpret_cast<const char*>(&hl), sizeof hl);
  o.write(stop_rule_changes_.data(), static_cast<std::streamsize>(hl));
  f.commit();
}

void Deposition::resume(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MissingInputError(path + ": cannot open checkpoint");
  std::uint64_t len = 0;
  in.read(reinterpret_cast<char*>(&len), sizeof len);
  if (!in || len > (1u << 24)) throw InputError(path + ": not a dem-pack checkpoint");
  std::string sig(len, '\0');
  in.read(sig.data(), static_cast<std::streamsize>(len));
  // Every input must match but the stop rule's limits. A checkpoint from before the
  // sleeping pile existed continues under this run's choice.
  const auto was = signature_entries(sig);
  auto now = signature_entries(config_signature(config_, derived_));
  if (!was.count("pile_sleep")) now.erase("pile_sleep");
  std::string changed, differ;
  for (const auto& [k, v] : now) {
    const auto it = was.find(k);
    const std::string old = it == was.end() ? "(absent)" : it->second;
    if (old == v) continue;
    if (is_stop_rule_key(k) && it != was.end())
      changed += (changed.empty() ? "" : ", ") + k + " " + old + " -> " + v;
    else
      differ += (differ.empty() ? "" : ", ") + k + " " + old + " (checkpoint) against " + v;
  }
  for (const auto& [k, v] : was)
    if (!now.count(k) && k != "pile_sleep") differ += (differ.empty() ? "" : ", ") + k + " only in the checkpoint";
  if (!differ.empty())
    throw InputError(path + ": checkpoint was written with different inputs: " + differ +
                     " (only --rest-speed, --rest-energy and --rest-window may change on resume)");
  in.read(reinterpret_cast<char*>(&inserted_), sizeof inserted_);
  in.read(reinterpret_cast<char*>(&deferred_), sizeof deferred_);
  int st = 0;
  in.read(reinterpret_cast<char*>(&st), sizeof st);
  in.read(reinterpret_cast<char*>(&waiting_since_), sizeof waiting_since_);
  in.read(reinterpret_cast<char*>(&best_distance_), sizeof best_distance_);
  in.read(reinterpret_cast<char*>(&best_time_), sizeof best_time_);
  in.read(reinterpret_cast<char*>(&network_hash_), sizeof network_hash_);
  in.read(reinterpret_cast<char*>(&network_since_), sizeof network_since_);
  std::uint8_t nr = 0;
  in.read(reinterpret_cast<char*>(&nr), sizeof nr);
  network_rest_ = nr != 0;
  if (!in) throw InputError(path + ": checkpoint truncated");
  if (st < 0 || st > static_cast<int>(StopReason::Stalled))
    throw InputError(path + ": checkpoint corrupt (stop reason)");
  status_ = static_cast<StopReason>(st);
  // A run stopped by a step or time limit continues under this run's limits.
  if (status_ == StopReason::StepLimit || status_ == StopReason::TimeLimit)
    status_ = StopReason::Running;
  engine_->load(in, path);
  char tag[sizeof kSleepTag] = {};
  sleeps_ = slept_steps_ = 0;
  if (in.read(tag, sizeof tag)) {
    if (std::memcmp(tag, kSleepTag, sizeof tag) != 0) throw InputError(path + ": checkpoint corrupt (trailer)");
    in.read(reinterpret_cast<char*>(&sleeps_), sizeof sleeps_);
    in.read(reinterpret_cast<char*>(&slept_steps_), sizeof slept_steps_);
    if (!in) throw InputError(path + ": checkpoint truncated (trailer)");
  }
  stop_rule_changes_.clear();
  if (in.read(tag, sizeof tag)) {
    if (std::memcmp(tag, kStopRuleTag, sizeof tag) != 0) throw InputError(path + ": checkpoint corrupt (trailer)");
    std::uint64_t hl = 0;
    in.read(reinterpret_cast<char*>(&hl), sizeof hl);
    if (!in || hl > (1u << 20)) throw InputError(path + ": checkpoint corrupt (stop-rule trailer)");
    stop_rule_changes_.resize(hl);
    in.read(stop_rule_changes_.data(), static_cast<std::streamsize>(hl));
    if (!in) throw InputError(path + ": checkpoint truncated (stop-rule trailer)");
  }
  if (!changed.empty()) {
    // The run goes on under the new rule from here: a packing found at rest (or stalled)
    // by the old limits is checked again, and the stall clock restarts, since distances
    // to rest under the old limits are not comparable with the new ones.
    const std::string at = "at step " + std::to_string(engine_->steps()) + ": " + changed;
    stop_rule_changes_ += (stop_rule_changes_.empty() ? "" : "; ") + at;
    last_stop_rule_change_ = changed;
    if (status_ == StopReason::AtRest || status_ == StopReason::Stalled) status_ = StopReason::Running;
    network_rest_ = false;
    best_distance_ = INFINITY;
    best_time_ = engine_->time();
  }
}

}  // namespace pack::dem

// A packing at one instant: particles, box, optional contact list, metadata.
// This is the one data model that readers fill, the DEM writes and analyses read.
#pragma once
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/box.h"
#include "core/format.h"  // format_exact: metadata numbers are stored as its text
#include "core/vec3.h"

namespace pack {

/// Bits of Contact::flags: which thresholds the contact has reached.
enum ContactFlag : std::uint32_t {
  kContactSliding = 1u << 0,   // |F_t| at the Coulomb limit mu_f |F_ne + 2 F_C|
  kContactRolling = 1u << 1,   // rolling torque at its limit
  kContactTwisting = 1u << 2,  // twisting torque at its limit
  kContactAdhesiveTail = 1u << 3,  // JKR contact held at negative overlap (delta < 0)
};

/// Index standing for the floor (wall) in Contact::j.
inline constexpr std::int64_t kWallIndex = -1;

/// One contact between particles i and j (indices into the Snapshot arrays, not ids),
/// or between i and the floor (j == kWallIndex). Forces and torques act on i;
/// j receives the opposite force. Units SI (N, N m, m).
struct Contact {
  std::int64_t i = 0;
  std::int64_t j = 0;
  Vec3 normal_force = Vec3::Zero();      // F_n on i, along the line of centres
  Vec3 tangential_force = Vec3::Zero();  // F_t on i (sliding resistance)
  Vec3 rolling_torque = Vec3::Zero();    // M_r on i
  Vec3 twisting_torque = Vec3::Zero();   // M_t on i
  double overlap = 0;                    // delta = R_i + R_j - r_ij (m), < 0 in the JKR tail
  double contact_radius = 0;             // a (m); 0 if the model has none
  std::uint32_t flags = 0;               // ContactFlag bits
  double age = 0;  // the contact's age (s; the DEM's: time its law was integrated), when Snapshot::has_contact_age
};

/// Particles (structure of arrays; all per-particle vectors have size() entries,
/// optional ones are empty when absent), box, contacts and metadata.
struct Snapshot {
  std::vector<std::int64_t> id;     // particle ids, unique
  std::vector<Vec3> position;       // centres (m), inside the box along open axes
  std::vector<double> radius;       // r (m), > 0
  std::vector<int> type;            // optional
  std::vector<Vec3> velocity;       // optional (m/s)
  std::vector<Vec3> angular_velocity;  // optional (rad/s)
  Box box;
  std::int64_t step = 0;            // timestep of this frame
  std::int64_t frame_index = 0;     // 0-based index of this frame in its file
  double time = 0;                  // simulated time (s)

  bool has_contacts = false;        // false: no contact list was stored (not "no contacts")
  std::vector<Contact> contacts;
  bool has_contact_age = false;     // Contact::age was stored (the DEM writes it; dumps may not)

  /// Key/values: mu_f, w, r_p, rho_p, U0, Ad, seed, protocol, program, ...
  std::map<std::string, std::string> metadata;
  /// Where this snapshot came from ("file.dump frame 3"), for messages.
  std::string source;

  std::size_t size() const { return position.size(); }

  /// Metadata value as a number, or nullopt if the key is absent.
  /// Throws InputError if present but not a finite number.
  std::optional<double> meta_double(const std::string& key) const;
  void set_meta(const std::string& key, double value);
  void set_meta(const std::string& key, const std::string& value) { metadata[key] = value; }

  /// Checks every invariant (sizes, finite values, radius > 0, unique ids, atoms inside
  /// the box along open axes, contact indices in range). Throws InputError naming
  /// `source` and the particle id. Periodic coordinates are wrapped, not rejected.
  void validate_and_wrap();
  /// Total particle volume sum (4/3) pi r^3 (m^3).
  double particle_volume() const;
};


}  // namespace pack

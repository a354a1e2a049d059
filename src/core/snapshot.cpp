#include "core/snapshot.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <unordered_map>

#include "core/errors.h"
#include "core/tolerances.h"

namespace pack {

std::optional<double> Snapshot::meta_double(const std::string& key) const {
  auto it = metadata.find(key);
  if (it == metadata.end()) return std::nullopt;
  const std::string& s = it->second;
  double v = 0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v))
    throw InputError(source + ": metadata '" + key + "' = '" + s +
                     "' is not a finite number");
  return v;
}

void Snapshot::set_meta(const std::string& key, double value) {
  metadata[key] = format_exact(value);
}

double Snapshot::particle_volume() const {
  double v = 0;
  for (double r : radius) v += r * r * r;
  return 4.0 / 3.0 * std::numbers::pi * v;
}

namespace {
std::string describe(const Snapshot& s, std::size_t k) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "particle id %lld at (%.17g, %.17g, %.17g)",
                static_cast<long long>(s.id[k]), s.position[k][0], s.position[k][1],
                s.position[k][2]);
  return buf;
}
}  // namespace

void Snapshot::validate_and_wrap() {
  const std::size_t n = position.size();
  const std::string& where = source.empty() ? std::string("snapshot") : source;
  auto size_check = [&](std::size_t m, const char* what, bool optional) {
    if (m == n || (optional && m == 0)) return;
    throw InputError(where + ": " + what + " has " + std::to_string(m) +
                     " entries, expected " + std::to_string(n));
  };
  size_check(id.size(), "id", false);
  size_check(radius.size(), "radius", false);
  size_check(type.size(), "type", true);
  size_check(velocity.size(), "velocity", true);
  size_check(angular_velocity.size(), "angular velocity", true);
  box.validate(where);

  std::unordered_map<std::int64_t, std::size_t> seen;
  seen.reserve(n);
  double rmin = INFINITY, rmax = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& p = position[k];
    if (!p.allFinite()) throw InputError(where + ": non-finite position for " + describe(*this, k));
    if (!std::isfinite(radius[k]) || !(radius[k] > 0))
      throw InputError(where + ": radius " + format_exact(radius[k]) + " of " +
                       describe(*this, k) + " is not a positive finite number");
    rmin = std::min(rmin, radius[k]);
    rmax = std::max(rmax, radius[k]);
    if (!velocity.empty() && !velocity[k].allFinite())
      throw InputError(where + ": non-finite velocity for " + describe(*this, k));
    if (!angular_velocity.empty() && !angular_velocity[k].allFinite())
      throw InputError(where + ": non-finite angular velocity for " + describe(*this, k));
    auto [it, fresh] = seen.emplace(id[k], k);
    if (!fresh)
      throw InputError(where + ": duplicate particle id " + std::to_string(id[k]) +
                       " (entries " + std::to_string(it->second) + " and " +
                       std::to_string(k) + ")");
    for (int a = 0; a < 3; ++a) {
      if (box.periodic[a]) continue;
      const double slack = tol::kBoxEdgeRelative * box.length(a);
      if (p[a] < box.lo[a] - slack || p[a] > box.hi[a] + slack) {
        static const char* kAxis[3] = {"x", "y", "z"};
        throw InputError(where + ": " + describe(*this, k) + " lies outside the non-periodic box along " +
                         kAxis[a] + " [" + format_exact(box.lo[a]) + ", " +
                         format_exact(box.hi[a]) + "]");
      }
    }
    position[k] = box.wrap(p);
  }
  if (n > 0 && rmax / rmin > tol::kMaxRadiusRatio)
    throw InputError(where + ": radii span " + format_exact(rmin) + " .. " + format_exact(rmax) +
                     ", a ratio above the supported 1e6");
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const Contact& ct = contacts[c];
    const auto in_range = [&](std::int64_t x) { return x >= 0 && x < static_cast<std::int64_t>(n); };
    if (!in_range(ct.i) || !(in_range(ct.j) || ct.j == kWallIndex) || ct.i == ct.j)
      throw InputError(where + ": contact " + std::to_string(c) + " refers to particles " +
                       std::to_string(ct.i) + ", " + std::to_string(ct.j) + " outside 0.." +
                       std::to_string(n) + " or to itself");
    if (!ct.normal_force.allFinite() || !ct.tangential_force.allFinite() ||
        !ct.rolling_torque.allFinite() || !ct.twisting_torque.allFinite() ||
        !std::isfinite(ct.overlap) || !std::isfinite(ct.contact_radius))
      throw InputError(where + ": contact " + std::to_string(c) + " has a non-finite value");
    if (has_contact_age && !(std::isfinite(ct.age) && ct.age >= 0))
      throw InputError(where + ": contact " + std::to_string(c) + " has age " + format_exact(ct.age) +
                       ", expected a finite number >= 0 (s)");
  }
}

}  // namespace pack

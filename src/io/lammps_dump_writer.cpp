// LAMMPS text dump and pair/local-style contact writers. Numbers are printed in the
// shortest form that reads back bit-identically (std::to_chars, at most 17 significant
// digits), so read -> write -> read is exact.
#include <charconv>
#include <cmath>
#include <cstring>
#include <set>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "io/detail.h"
#include "io/snapshot_io.h"

namespace pack::io {

namespace {

/// Appends text to a buffer that is handed to the stream in large blocks
/// (a 1e6-atom frame is ~100 MB: formatting, not the stream, must set the pace).
class LineBuffer {
 public:
  explicit LineBuffer(std::ofstream& out) : out_(out) { buf_.reserve(kFlushBytes + 4096); }
  ~LineBuffer() = default;
  void put(double v) {
    char tmp[32];
    auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    buf_.append(tmp, r.ptr);
  }
  void put(std::int64_t v) {
    char tmp[24];
    auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    buf_.append(tmp, r.ptr);
  }
  void put(const std::string& s) { buf_ += s; }
  void put(const char* s) { buf_ += s; }
  void sep() { buf_ += ' '; }
  void endl() {
    buf_ += '\n';
    if (buf_.size() >= kFlushBytes) flush();
  }
  void flush() {
    out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
  }

 private:
  static constexpr std::size_t kFlushBytes = 1u << 20;
  std::ofstream& out_;
  std::string buf_;
};


void check_extras(const std::string& path, const Snapshot& s, const std::vector<ExtraColumn>& extra,
                  const std::set<std::string>& reserved) {
  std::set<std::string> names;
  for (const auto& e : extra) {
    if (e.name.empty() || e.name.find_first_of(" \t\r\n") != std::string::npos)
      throw InputError(path + ": extra column name '" + e.name +
                       "' must be non-empty without blanks");
    if (reserved.count(e.name))
      throw InputError(path + ": extra column '" + e.name + "' clashes with a standard column");
    if (!names.insert(e.name).second)
      throw InputError(path + ": extra column '" + e.name + "' given twice");
    if (e.values.size() != s.size())
      throw InputError(path + ": extra column '" + e.name + "' has " +
                       std::to_string(e.values.size()) + " values for " +
                       std::to_string(s.size()) + " particles");
    for (std::size_t k = 0; k < e.values.size(); ++k)
      if (std::isnan(e.values[k]))  // +-inf is allowed (e.g. an unbounded cell's volume)
        throw InputError(path + ": extra column '" + e.name + "' is NaN for particle id " +
                         std::to_string(s.id[k]));
  }
}

void put_header(LineBuffer& b, const Snapshot& s, const char* count_item, std::size_t count) {
  auto it = s.metadata.find("units");
  if (it != s.metadata.end() && !it->second.empty()) {
    b.put("ITEM: UNITS");
    b.endl();
    b.put(it->second);
    b.endl();
  }
  // LAMMPS (dump_modify time yes) writes TIME before TIMESTEP; so do we, always, so that
  // the simulated time survives a round trip.
  b.put("ITEM: TIME");
  b.endl();
  b.put(s.time);
  b.endl();
  b.put("ITEM: TIMESTEP");
  b.endl();
  b.put(static_cast<std::int64_t>(s.step));
  b.endl();
  b.put(count_item);
  b.endl();
  b.put(static_cast<std::int64_t>(count));
  b.endl();
  b.put("ITEM: BOX BOUNDS ");
  b.put(s.box.boundary_string());
  b.endl();
  for (int a = 0; a < 3; ++a) {
    b.put(s.box.lo[a]);
    b.sep();
    b.put(s.box.hi[a]);
    b.endl();
  }
}

void put_vec(LineBuffer& b, const Vec3& v) {
  for (int a = 0; a < 3; ++a) {
    b.sep();
    b.put(v[a]);
  }
}

}  // namespace

namespace detail {

void check_sizes_for_write(const std::string& path, const Snapshot& s) {
  const std::size_t n = s.size();
  auto bad = [&](const char* what, std::size_t m) {
    throw InputError(path + ": cannot write: " + what + " has " + std::to_string(m) +
                     " entries for " + std::to_string(n) + " particles");
  };
  if (s.id.size() != n) bad("id", s.id.size());
  if (s.radius.size() != n) bad("radius", s.radius.size());
  if (!s.type.empty() && s.type.size() != n) bad("type", s.type.size());
  if (!s.velocity.empty() && s.velocity.size() != n) bad("velocity", s.velocity.size());
  if (!s.angular_velocity.empty() && s.angular_velocity.size() != n)
    bad("angular_velocity", s.angular_velocity.size());
}

}  // namespace detail

void write_lammps_dump(const std::string& path, const Snapshot& s,
                       const std::vector<ExtraColumn>& extra, bool overwrite) {
  detail::check_sizes_for_write(path, s);
  static const std::set<std::string> kReserved = {
      "id", "type", "x", "y", "z", "xu", "yu", "zu", "xs", "ys", "zs", "xsu", "ysu", "zsu",
      "radius", "diameter", "vx", "vy", "vz", "omegax", "omegay", "omegaz"};
  check_extras(path, s, extra, kReserved);
  AtomicFile file(path, overwrite);
  LineBuffer b(file.stream());
  put_header(b, s, "ITEM: NUMBER OF ATOMS", s.size());
  // The type column is written only when the snapshot has types, so that a snapshot
  // without them reads back without them.
  b.put("ITEM: ATOMS id");
  if (!s.type.empty()) b.put(" type");
  b.put(" x y z radius");
  if (!s.velocity.empty()) b.put(" vx vy vz");
  if (!s.angular_velocity.empty()) b.put(" omegax omegay omegaz");
  for (const auto& e : extra) b.put(" " + e.name);
  b.endl();
  for (std::size_t k = 0; k < s.size(); ++k) {
    b.put(s.id[k]);
    if (!s.type.empty()) {
      b.sep();
      b.put(static_cast<std::int64_t>(s.type[k]));
    }
    put_vec(b, s.position[k]);
    b.sep();
    b.put(s.radius[k]);
    if (!s.velocity.empty()) put_vec(b, s.velocity[k]);
    if (!s.angular_velocity.empty()) put_vec(b, s.angular_velocity[k]);
    for (const auto& e : extra) {
      b.sep();
      b.put(e.values[k]);
    }
    b.endl();
  }
  b.flush();
  file.commit();
}

void write_lammps_contacts(const std::string& path, const Snapshot& s, bool overwrite) {
  detail::check_sizes_for_write(path, s);
  if (!s.has_contacts)
    throw InputError(path + ": cannot write contacts: the snapshot has no contact list");
  bool wall = false;
  for (const auto& c : s.contacts) {
    const auto n = static_cast<std::int64_t>(s.size());
    if (c.i < 0 || c.i >= n || (c.j != kWallIndex && (c.j < 0 || c.j >= n)))
      throw InputError(path + ": contact between indices " + std::to_string(c.i) + " and " +
                       std::to_string(c.j) + " is out of range 0.." + std::to_string(n - 1));
    wall = wall || c.j == kWallIndex;
  }
  if (wall)
    for (auto id : s.id)
      if (id == 0)
        throw InputError(path + ": particle id 0 exists, so id2 = 0 cannot mark floor contacts");
  AtomicFile file(path, overwrite);
  LineBuffer b(file.stream());
  put_header(b, s, "ITEM: NUMBER OF ENTRIES", s.contacts.size());
  // fx fy fz is the total force on particle id1 (normal + tangential), as LAMMPS
  // compute pair/local prints it; the parts follow so that nothing is lost.
  b.put("ITEM: ENTRIES id1 id2 fx fy fz fnx fny fnz ftx fty ftz mrx mry mrz mtx mty mtz "
        "overlap contact_radius flags");
  if (s.has_contact_age) b.put(" age");
  b.endl();
  for (const auto& c : s.contacts) {
    b.put(s.id[static_cast<std::size_t>(c.i)]);
    b.sep();
    b.put(c.j == kWallIndex ? std::int64_t{0} : s.id[static_cast<std::size_t>(c.j)]);
    put_vec(b, c.normal_force + c.tangential_force);
    put_vec(b, c.normal_force);
    put_vec(b, c.tangential_force);
    put_vec(b, c.rolling_torque);
    put_vec(b, c.twisting_torque);
    b.sep();
    b.put(c.overlap);
    b.sep();
    b.put(c.contact_radius);
    b.sep();
    b.put(static_cast<std::int64_t>(c.flags));
    if (s.has_contact_age) {
      b.sep();
      b.put(c.age);
    }
    b.endl();
  }
  b.flush();
  file.commit();
}

}  // namespace pack::io

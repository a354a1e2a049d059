// Reader of pair/local-style contact dumps (the files write_lammps_contacts writes,
// or any LAMMPS "dump local" with columns named as below).
#include <charconv>
#include <cmath>
#include <iterator>
#include <map>
#include <unordered_map>

#include <Eigen/Geometry>  // Vec3::cross

#include "core/errors.h"
#include "io/detail.h"
#include "io/snapshot_io.h"
#include "io/text_source.h"

namespace pack::io {

namespace {

bool blank(char c) { return c == ' ' || c == '\t'; }

std::string_view strip(std::string_view s) {
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

void tokens(std::string_view s, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t k = 0;
  while (k < s.size()) {
    while (k < s.size() && blank(s[k])) ++k;
    if (k == s.size()) break;
    std::size_t e = k;
    while (e < s.size() && !blank(s[e])) ++e;
    out.push_back(s.substr(k, e - k));
    k = e;
  }
}

template <class T>
bool number(std::string_view t, T& v) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

// Column slots: 0 id1, 1 id2, 2..13 fn ft mr mt (x y z each), 14 overlap, 15 contact_radius,
// 16 flags, 17..19 fr (LAMMPS pair granular's rolling force), 20 mt (signed twisting torque),
// 21 age (s, optional). Other columns (fx fy fz, the total force) are ignored.
const char* const kNames[] = {"id1", "id2", "fnx", "fny", "fnz", "ftx", "fty", "ftz", "mrx", "mry", "mrz",
                              "mtx", "mty", "mtz", "overlap", "contact_radius", "flags", "frx", "fry", "frz",
                              "mt", "age"};
constexpr int kSlots = sizeof kNames / sizeof kNames[0];
constexpr int kFlagsSlot = 16, kFrSlot = 17, kMtSlot = 20, kAgeSlot = 21;

std::string quantity_list() {
  std::string l;
  for (const char* n : kNames) {
    if (!l.empty()) l += ' ';
    l += n;
  }
  return l;
}

}  // namespace

const std::vector<std::string>& contact_quantities() {
  static const std::vector<std::string> q(std::begin(kNames), std::end(kNames));
  return q;
}

ContactColumns parse_contact_columns(const std::string& text, const std::string& option) {
  ContactColumns m;
  std::map<std::string, std::string> by_column;
  std::size_t k = 0;
  while (k <= text.size()) {
    const std::size_t e = std::min(text.find(',', k), text.size());
    const std::string item = text.substr(k, e - k);
    k = e + 1;
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
      throw UsageError(option + ": '" + item + "' is not QUANTITY=COLUMN (e.g. id1=c_pp[1],id2=c_pp[2])");
    const std::string q = item.substr(0, eq), col = item.substr(eq + 1);
    bool known = false;
    for (const char* n : kNames) known = known || q == n;
    if (!known)
      throw UsageError(option + ": unknown quantity '" + q + "' (known: " + quantity_list() + ")");
    if (!m.emplace(q, col).second) throw InputError(option + ": quantity '" + q + "' given twice");
    auto [it, fresh] = by_column.emplace(col, q);
    if (!fresh)
      throw InputError(option + ": column '" + col + "' given for both '" + it->second + "' and '" + q + "'");
  }
  return m;
}

void read_lammps_contacts(const std::string& path, Snapshot& s, const ContactColumns& columns) {
  detail::TextSource src(path);
  auto here = [&] { return path + ":" + std::to_string(src.line_number()) + ": "; };
  std::unordered_map<std::int64_t, std::int64_t> index;
  index.reserve(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) index.emplace(s.id[k], static_cast<std::int64_t>(k));

  std::vector<std::int64_t> steps;
  std::vector<std::string_view> tok;
  std::string_view line;
  auto need = [&](const char* inside) {
    if (!src.next_line(line))
      throw InputError(here() + "truncated contact file: end of file " + inside);
    return strip(line);
  };
  for (;;) {
    do {
      if (!src.next_line(line)) {
        throw InputError(path + ": no contact frame with timestep " + std::to_string(s.step) +
                         " (the snapshot's); timesteps present: " + detail::describe_timesteps(steps));
      }
    } while (strip(line).empty());
    // Header: optional UNITS / TIME, then TIMESTEP, NUMBER OF ENTRIES, BOX BOUNDS, ENTRIES.
    std::int64_t step = 0, count = -1;
    bool have_step = false;
    std::vector<int> slot_of_column;
    for (;;) {
      std::string_view item = strip(line);
      if (item.substr(0, 5) != "ITEM:")
        throw InputError(here() + "expected an 'ITEM:' line of a contact (dump local) file, found " +
                         detail::quote_found(item));
      item = strip(item.substr(5));
      if (item == "TIMESTEP") {
        if (!number(need("after 'ITEM: TIMESTEP'"), step))
          throw InputError(here() + "TIMESTEP: expected an integer, found " + detail::quote_found(line));
        have_step = true;
      } else if (item == "TIME" || item == "UNITS") {
        need("inside the header");
      } else if (item == "NUMBER OF ENTRIES") {
        if (!number(need("after 'ITEM: NUMBER OF ENTRIES'"), count) || count < 0)
          throw InputError(here() + "NUMBER OF ENTRIES: expected a non-negative integer, found " +
                           detail::quote_found(line));
      } else if (item.substr(0, 10) == "BOX BOUNDS") {
        for (int a = 0; a < 3; ++a) need("inside BOX BOUNDS");
      } else if (item.substr(0, 7) == "ENTRIES") {
        if (!have_step || count < 0)
          throw InputError(here() + "'ITEM: ENTRIES' before 'ITEM: TIMESTEP' and 'ITEM: NUMBER OF ENTRIES'");
        tokens(item.substr(7), tok);
        std::string found;
        for (auto t : tok) {
          if (!found.empty()) found += ' ';
          found.append(t.data(), t.size());
          // A mapped quantity is found only under its mapped name; the others under their own.
          int slot = -1;
          for (int k = 0; k < kSlots; ++k) {
            auto m = columns.find(kNames[k]);
            if (m != columns.end() ? t == m->second : t == kNames[k]) slot = k;
          }
          slot_of_column.push_back(slot);
        }
        auto present = [&](int slot) {
          for (int sl : slot_of_column)
            if (sl == slot) return true;
          return false;
        };
        const std::string cols_text = found.empty() ? std::string("none") : found;
        for (const auto& [q, col] : columns) {
          int slot = 0;
          while (kNames[slot] != q) ++slot;
          if (!present(slot))
            throw InputError(here() + "--contact-columns maps " + q + " to column '" + col +
                             "', which this file does not have (columns: " + cols_text + ")");
        }
        for (int need_slot : {0, 1})
          if (!present(need_slot))
            throw InputError(here() + "column '" + kNames[need_slot] + "' missing (columns: " + cols_text +
                             "); a LAMMPS file names it e.g. c_pp[1]: map it with --contact-columns " +
                             kNames[need_slot] + "=COLUMN");
        if (present(kFrSlot) && present(8))
          throw InputError(here() + "both a rolling torque (mrx...) and a LAMMPS rolling force (frx...) "
                           "are given: choose one");
        if (present(kMtSlot) && present(11))
          throw InputError(here() + "both a twisting torque vector (mtx...) and its signed magnitude (mt) "
                           "are given: choose one");
        break;
      } else if (item.substr(0, 15) == "NUMBER OF ATOMS") {
        throw InputError(here() + "this is a per-atom dump ('ITEM: NUMBER OF ATOMS'); expected a contact "
                         "file with 'ITEM: NUMBER OF ENTRIES'");
      } else {
        throw InputError(here() + "unsupported header item " + detail::quote_found(strip(line)));
      }
      line = need("inside the header");
    }
    steps.push_back(step);
    const auto m = static_cast<std::uint64_t>(count);
    bool has_fr = false, has_mt = false, has_age = false;
    for (int sl : slot_of_column) {
      has_fr = has_fr || (sl >= kFrSlot && sl < kFrSlot + 3);
      has_mt = has_mt || sl == kMtSlot;
      has_age = has_age || sl == kAgeSlot;
    }
    std::vector<std::string> names;  // the file's column names, for messages
    {
      // Re-split the ENTRIES line is not kept; the mapping knows each slot's column name.
      for (std::size_t k = 0; k < slot_of_column.size(); ++k) {
        const int sl = slot_of_column[k];
        if (sl < 0) {
          names.emplace_back();
          continue;
        }
        auto mm = columns.find(kNames[sl]);
        names.push_back(mm != columns.end() ? mm->second : std::string(kNames[sl]));
      }
    }
    auto h_name = [&](std::size_t k) { return names[k]; };
    if (step != s.step) {
      bool at_item = false;
      const std::uint64_t got = src.skip_lines(m, true, &at_item);
      if (got < m)
        throw InputError(here() + "truncated contact frame (timestep " + std::to_string(step) +
                         "): NUMBER OF ENTRIES is " + std::to_string(m) + " but only " +
                         std::to_string(got) + " entry lines follow");
      continue;
    }
    std::vector<Contact> contacts(m);
    for (std::uint64_t c = 0; c < m; ++c) {
      if (!src.next_line(line) || strip(line).substr(0, 5) == "ITEM:")
        throw InputError(here() + "truncated contact frame (timestep " + std::to_string(step) +
                         "): NUMBER OF ENTRIES is " + std::to_string(m) + " but only " +
                         std::to_string(c) + " entry lines follow");
      tokens(line, tok);
      if (tok.size() != slot_of_column.size())
        throw InputError(here() + "expected " + std::to_string(slot_of_column.size()) + " fields, found " +
                         std::to_string(tok.size()));
      double v[kSlots] = {};
      std::int64_t ids[2] = {0, 0};
      std::uint32_t flags = 0;
      for (std::size_t k = 0; k < tok.size(); ++k) {
        const int sl = slot_of_column[k];
        if (sl < 0) continue;
        bool ok = true;
        if (sl < 2) {
          // LAMMPS prints integer-valued per-pair quantities (patom1/2) as integers; accept
          // "17.0" too, as some dump_modify formats write it, but nothing fractional.
          double d = 0;
          ok = number(tok[k], ids[sl]) ||
               (number(tok[k], d) && std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 9e15 &&
                (ids[sl] = static_cast<std::int64_t>(d), true));
        } else if (sl == kFlagsSlot) {
          ok = number(tok[k], flags);
        } else {
          ok = number(tok[k], v[sl]) && std::isfinite(v[sl]) && (sl != kAgeSlot || v[sl] >= 0);
        }
        if (!ok)
          throw InputError(here() + "column '" + h_name(k) + "'" +
                           (h_name(k) == kNames[sl] ? std::string() : " (" + std::string(kNames[sl]) + ")") +
                           ": expected a finite " +
                           (sl < 2 || sl == kFlagsSlot ? "integer" : sl == kAgeSlot ? "number >= 0 (s)" : "number") +
                           ", found " +
                           detail::quote_found(tok[k]));
      }
      Contact& ct = contacts[c];
      auto it = index.find(ids[0]);
      if (it == index.end())
        throw InputError(here() + "id1 = " + std::to_string(ids[0]) + " is not a particle of " +
                         (s.source.empty() ? std::string("the snapshot") : s.source));
      ct.i = it->second;
      if (ids[1] == 0) {
        ct.j = kWallIndex;
      } else {
        auto jt = index.find(ids[1]);
        if (jt == index.end())
          throw InputError(here() + "id2 = " + std::to_string(ids[1]) + " is not a particle of " +
                           (s.source.empty() ? std::string("the snapshot") : s.source));
        ct.j = jt->second;
      }
      if (ct.i == ct.j) throw InputError(here() + "particle id " + std::to_string(ids[0]) + " in contact with itself");
      ct.normal_force = Vec3(v[2], v[3], v[4]);
      ct.tangential_force = Vec3(v[5], v[6], v[7]);
      ct.rolling_torque = Vec3(v[8], v[9], v[10]);
      ct.twisting_torque = Vec3(v[11], v[12], v[13]);
      if (has_fr || has_mt) {
        // LAMMPS pair granular: torque on id1 = R n x F_r (rolling) and mt n (twisting), with
        // n the unit vector from id2 to id1 and R the reduced radius.
        const double ri = s.radius[ct.i];
        const bool wall = ct.j == kWallIndex;
        const double rj = wall ? 0.0 : s.radius[ct.j];
        const double r_eff = wall ? ri : ri * rj / (ri + rj);
        Vec3 n = wall ? Vec3(0, 0, 1) : Vec3(-s.box.min_image(s.position[ct.i], s.position[ct.j]));
        const double len = n.norm();
        if (!(len > 0))
          throw InputError(here() + "particles " + std::to_string(ids[0]) + " and " + std::to_string(ids[1]) +
                           " sit at the same point: no contact normal for the rolling/twisting torque");
        n /= len;
        if (has_fr) ct.rolling_torque = r_eff * n.cross(Vec3(v[kFrSlot], v[kFrSlot + 1], v[kFrSlot + 2]));
        if (has_mt) ct.twisting_torque = v[kMtSlot] * n;
      }
      ct.overlap = v[14];
      ct.contact_radius = v[15];
      ct.flags = flags;
      ct.age = v[kAgeSlot];
    }
    s.contacts = std::move(contacts);
    s.has_contacts = true;
    s.has_contact_age = has_age;
    return;
  }
}

}  // namespace pack::io

// Box and Snapshot: the library's one data model, with numpy views of its arrays.
// Arrays handed out are read-only views into the snapshot's storage (no copy); a snapshot
// is built from arrays once (one copy into the library's vectors, then validated), so
// every library call can take it as it is.
#include <cmath>

#include "common.h"
#include "core/box.h"
#include "core/snapshot.h"

namespace pack::python {
namespace {

std::array<double, 3> to_array3(const py::handle& obj, const std::string& what) {
  auto v = to_vector<double>(obj, what);
  if (v.size() != 3) throw InputError(what + ": expected 3 values (x, y, z), found " + std::to_string(v.size()));
  return {v[0], v[1], v[2]};
}

std::array<bool, 3> to_flags3(const py::handle& obj) {
  auto v = to_vector<std::int64_t>(obj, "periodic");
  if (v.size() != 3) throw InputError("periodic: expected 3 flags (x, y, z), found " + std::to_string(v.size()));
  return {v[0] != 0, v[1] != 0, v[2] != 0};
}

/// Fills the contact list of `s` from a dict of arrays (keys as Snapshot.contacts gives them).
void set_contacts(Snapshot& s, const py::dict& c) {
  static const std::vector<std::string> keys = {"i", "j", "normal_force", "tangential_force",
                                                "rolling_torque", "twisting_torque", "overlap",
                                                "contact_radius", "flags", "age"};
  for (const auto& item : c) {
    const auto key = py::str(item.first).cast<std::string>();
    check_word(key, keys, "contacts key");
  }
  if (!c.contains("i") || !c.contains("j")) throw InputError("contacts: expected arrays 'i' and 'j' (particle indices, -1 = floor)");
  const auto i = to_vector<std::int64_t>(c["i"], "contacts['i']");
  const auto j = to_vector<std::int64_t>(c["j"], "contacts['j']");
  const std::size_t m = i.size();
  auto sized = [&](const std::string& key, std::size_t got) {
    if (got != m)
      throw InputError("contacts['" + key + "']: expected " + std::to_string(m) + " entries (as 'i'), found " +
                       std::to_string(got));
  };
  sized("j", j.size());
  s.contacts.assign(m, Contact{});
  for (std::size_t k = 0; k < m; ++k) {
    s.contacts[k].i = i[k];
    s.contacts[k].j = j[k];
  }
  auto vec3 = [&](const char* key, Vec3 Contact::*field) {
    if (!c.contains(key)) return;
    auto v = to_vec3(c[key], std::string("contacts['") + key + "']");
    sized(key, v.size());
    for (std::size_t k = 0; k < m; ++k) s.contacts[k].*field = v[k];
  };
  vec3("normal_force", &Contact::normal_force);
  vec3("tangential_force", &Contact::tangential_force);
  vec3("rolling_torque", &Contact::rolling_torque);
  vec3("twisting_torque", &Contact::twisting_torque);
  auto scalar = [&](const char* key, double Contact::*field) {
    if (!c.contains(key)) return;
    auto v = to_vector<double>(c[key], std::string("contacts['") + key + "']");
    sized(key, v.size());
    for (std::size_t k = 0; k < m; ++k) s.contacts[k].*field = v[k];
  };
  scalar("overlap", &Contact::overlap);
  scalar("contact_radius", &Contact::contact_radius);
  scalar("age", &Contact::age);
  s.has_contact_age = c.contains("age");
  if (c.contains("flags")) {
    auto v = to_vector<std::int64_t>(c["flags"], "contacts['flags']");
    sized("flags", v.size());
    for (std::size_t k = 0; k < m; ++k) {
      if (v[k] < 0 || v[k] > 0xffffffffLL) throw InputError("contacts['flags']: expected unsigned 32-bit values");
      s.contacts[k].flags = static_cast<std::uint32_t>(v[k]);
    }
  }
  s.has_contacts = true;
}

py::dict contact_views(const py::object& self) {
  const auto& s = self.cast<const Snapshot&>();
  const auto& c = s.contacts;
  static const Contact none{};
  const Contact* first = c.empty() ? &none : c.data();  // view1 takes no element from it when empty
  const std::size_t n = c.size(), st = sizeof(Contact);
  py::dict d;
  d["i"] = view1(&first->i, n, st, self);
  d["j"] = view1(&first->j, n, st, self);
  d["normal_force"] = view3(&first->normal_force, n, st, self);
  d["tangential_force"] = view3(&first->tangential_force, n, st, self);
  d["rolling_torque"] = view3(&first->rolling_torque, n, st, self);
  d["twisting_torque"] = view3(&first->twisting_torque, n, st, self);
  d["overlap"] = view1(&first->overlap, n, st, self);
  d["contact_radius"] = view1(&first->contact_radius, n, st, self);
  d["flags"] = view1(&first->flags, n, st, self);
  if (s.has_contact_age) d["age"] = view1(&first->age, n, st, self);
  return d;
}

}  // namespace

void init_core(py::module_& m) {
  py::class_<Box>(m, "Box", "Orthogonal box [lo, hi) with a periodic flag per axis (length unit of the snapshot).")
      .def(py::init([](const py::object& lo, const py::object& hi, const py::object& periodic) {
             Box b;
             b.lo = to_array3(lo, "Box lo");
             b.hi = to_array3(hi, "Box hi");
             b.periodic = to_flags3(periodic);
             b.validate("Box");
             return b;
           }),
           py::arg("lo"), py::arg("hi"), py::arg("periodic") = py::make_tuple(true, true, true))
      .def_property_readonly("lo", [](const Box& b) { return py::make_tuple(b.lo[0], b.lo[1], b.lo[2]); })
      .def_property_readonly("hi", [](const Box& b) { return py::make_tuple(b.hi[0], b.hi[1], b.hi[2]); })
      .def_property_readonly("periodic",
                             [](const Box& b) { return py::make_tuple(b.periodic[0], b.periodic[1], b.periodic[2]); })
      .def_property_readonly("lengths", [](const Box& b) { return py::make_tuple(b.length(0), b.length(1), b.length(2)); })
      .def_property_readonly("volume", &Box::volume)
      .def("boundary_string", &Box::boundary_string, "LAMMPS-style flags, e.g. 'pp pp ff'.")
      .def("__repr__", [](const Box& b) {
        char buf[256];
        std::snprintf(buf, sizeof buf, "Box(lo=(%.17g, %.17g, %.17g), hi=(%.17g, %.17g, %.17g), periodic=(%s, %s, %s))",
                      b.lo[0], b.lo[1], b.lo[2], b.hi[0], b.hi[1], b.hi[2], b.periodic[0] ? "True" : "False",
                      b.periodic[1] ? "True" : "False", b.periodic[2] ? "True" : "False");
        return std::string(buf);
      });

  m.attr("CONTACT_SLIDING") = static_cast<std::uint32_t>(kContactSliding);
  m.attr("CONTACT_ROLLING") = static_cast<std::uint32_t>(kContactRolling);
  m.attr("CONTACT_TWISTING") = static_cast<std::uint32_t>(kContactTwisting);
  m.attr("CONTACT_ADHESIVE_TAIL") = static_cast<std::uint32_t>(kContactAdhesiveTail);
  m.attr("WALL_INDEX") = kWallIndex;

  py::class_<Snapshot, std::shared_ptr<Snapshot>>(
      m, "Snapshot",
      "A packing at one instant: particles (structure of arrays), box, optional contact list, metadata.\n"
      "Array attributes are read-only numpy views into the snapshot's own storage (no copy).")
      .def(py::init([](const py::object& positions, const py::object& radii, const Box& box, const py::object& ids,
                       const py::object& types, const py::object& velocities, const py::object& angular_velocities,
                       std::int64_t step, double time, const py::object& metadata, const py::object& contacts,
                       const std::string& source) {
             auto s = std::make_shared<Snapshot>();
             s->source = source;
             s->position = to_vec3(positions, "positions");
             s->radius = to_vector<double>(radii, "radii");
             s->box = box;
             if (ids.is_none()) {
               s->id.resize(s->position.size());
               for (std::size_t k = 0; k < s->id.size(); ++k) s->id[k] = static_cast<std::int64_t>(k + 1);
             } else {
               s->id = to_vector<std::int64_t>(ids, "ids");
             }
             if (!types.is_none()) s->type = to_vector<int>(types, "types");
             if (!velocities.is_none()) s->velocity = to_vec3(velocities, "velocities");
             if (!angular_velocities.is_none()) s->angular_velocity = to_vec3(angular_velocities, "angular_velocities");
             s->step = step;
             s->time = time;
             if (!metadata.is_none())
               for (const auto& item : metadata.cast<py::dict>()) {
                 const auto key = py::str(item.first).cast<std::string>();
                 if (py::isinstance<py::str>(item.second)) s->set_meta(key, item.second.cast<std::string>());
                 else s->set_meta(key, item.second.cast<double>());
               }
             if (!contacts.is_none()) set_contacts(*s, contacts.cast<py::dict>());
             s->validate_and_wrap();
             return s;
           }),
           py::arg("positions"), py::arg("radii"), py::arg("box"), py::kw_only(), py::arg("ids") = py::none(),
           py::arg("types") = py::none(), py::arg("velocities") = py::none(),
           py::arg("angular_velocities") = py::none(), py::arg("step") = 0, py::arg("time") = 0.0,
           py::arg("metadata") = py::none(), py::arg("contacts") = py::none(), py::arg("source") = "python arrays",
           "Builds a snapshot from arrays (copied once, then validated; coordinates along periodic axes are "
           "wrapped). positions (N, 3), radii (N,) in one length unit; ids default to 1..N; metadata values "
           "are numbers or strings (keys as in the H5MD parameters: mu_f, w, r_p, rho_p, U0, Ad, seed, ...); "
           "contacts a dict of arrays i, j (particle indices, -1 = floor) and optionally normal_force, "
           "tangential_force, rolling_torque, twisting_torque (M, 3), overlap, contact_radius, flags, optionally age (s). "
           "Raises InputError (a ValueError) naming the particle for bad data.")
      .def("__len__", &Snapshot::size)
      .def_property_readonly("n", &Snapshot::size)
      .def_property_readonly("positions", [](const py::object& self) { return view(self.cast<const Snapshot&>().position, self); },
                             "(N, 3) centres, read-only view")
      .def_property_readonly("radii", [](const py::object& self) { return view(self.cast<const Snapshot&>().radius, self); })
      .def_property_readonly("ids", [](const py::object& self) { return view(self.cast<const Snapshot&>().id, self); })
      .def_property_readonly("types", [](const py::object& self) -> py::object {
        const auto& s = self.cast<const Snapshot&>();
        if (s.type.empty()) return py::none();
        return view(s.type, self);
      }, "(N,) types, or None when the snapshot has none")
      .def_property_readonly("velocities", [](const py::object& self) -> py::object {
        const auto& s = self.cast<const Snapshot&>();
        if (s.velocity.empty()) return py::none();
        return view(s.velocity, self);
      })
      .def_property_readonly("angular_velocities", [](const py::object& self) -> py::object {
        const auto& s = self.cast<const Snapshot&>();
        if (s.angular_velocity.empty()) return py::none();
        return view(s.angular_velocity, self);
      })
      .def_property_readonly("box", [](const Snapshot& s) { return s.box; })
      .def_readwrite("step", &Snapshot::step)
      .def_readwrite("time", &Snapshot::time)
      .def_readonly("frame_index", &Snapshot::frame_index)
      .def_readonly("source", &Snapshot::source)
      .def_readonly("has_contacts", &Snapshot::has_contacts,
                    "True when a contact list was stored (False means 'no list', not 'no contacts')")
      .def_property_readonly("contacts", [](const py::object& self) -> py::object {
        if (!self.cast<const Snapshot&>().has_contacts) return py::none();
        return contact_views(self);
      }, "dict of read-only views: i, j (indices, -1 = floor), normal_force, tangential_force, rolling_torque, "
         "twisting_torque (M, 3; on i, SI), overlap, contact_radius, flags (CONTACT_* bits), age (s; only when stored); None without a list")
      .def_property_readonly("metadata", [](const Snapshot& s) { return s.metadata; },
                             "copy of the metadata as a dict of strings")
      .def("meta", &Snapshot::meta_double, py::arg("key"),
           "metadata value as a float, None if absent; InputError if present but not a finite number")
      .def("set_meta", [](Snapshot& s, const std::string& k, const py::object& v) {
             if (py::isinstance<py::str>(v)) s.set_meta(k, v.cast<std::string>());
             else s.set_meta(k, v.cast<double>());
           }, py::arg("key"), py::arg("value"))
      .def("particle_volume", &Snapshot::particle_volume, "sum of (4/3) pi r^3")
      .def("__repr__", [](const Snapshot& s) {
        return "<Snapshot " + std::to_string(s.size()) + " particles, step " + std::to_string(s.step) + ", " +
               s.box.boundary_string() + (s.has_contacts ? ", " + std::to_string(s.contacts.size()) + " contacts" : "") +
               ", from " + s.source + ">";
      });
  m.def("format_exact", &format_exact, py::arg("value"),
        "the shortest text that reads back to the same double (as the tools print numbers)");
}

}  // namespace pack::python

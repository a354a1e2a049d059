// H5MD 1.1 writer and reader over the HDF5 C API (no C++ bindings).
// Layout (every path, shape and attribute): src/io/README.md, "Snapshot file format (H5MD)".
// In short: /h5md (version, author, creator); /particles/all/box (dimension, boundary,
// edges, our lo); time-dependent elements {step, time, value} for position, velocity,
// angular_velocity, id, species, radius and extra columns; /contacts; /parameters.
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/version.h"
#include "io/detail.h"
#include "io/snapshot_io.h"

namespace pack::io {

namespace {

/// Owns an HDF5 identifier and closes it with the matching H5*close.
class Hid {
 public:
  using Closer = herr_t (*)(hid_t);
  Hid() = default;
  Hid(hid_t id, Closer c) : id_(id), close_(c) {}
  ~Hid() { reset(); }
  Hid(Hid&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Hid& operator=(Hid&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = -1;
    }
    return *this;
  }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = -1;
  }

 private:
  hid_t id_ = -1;
  Closer close_ = nullptr;
};

/// HDF5 prints its error stack to stderr by default; library code must not print
/// (src/README.md, "Errors"), so printing is off while one of our calls runs and restored after.
class SilenceHdf5 {
 public:
  SilenceHdf5() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~SilenceHdf5() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

constexpr const char* kAll = "/particles/all";

// ---------------------------------------------------------------- writing helpers

[[noreturn]] void write_fail(const std::string& path, const std::string& what) {
  throw OutputError(path + ": HDF5 write failed: " + what);
}

Hid make_group(const std::string& path, hid_t parent, const std::string& name) {
  hid_t g = H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) write_fail(path, "cannot create group '" + name + "'");
  return Hid(g, H5Gclose);
}

/// Fixed-length, null-terminated UTF-8 string type of `len` characters (+1 for the NUL).
Hid string_type(std::size_t len) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, std::max<std::size_t>(len, 1) + 1);
  H5Tset_strpad(t, H5T_STR_NULLTERM);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return Hid(t, H5Tclose);
}

void attr_string(const std::string& path, hid_t obj, const std::string& name, const std::string& value) {
  Hid t = string_type(value.size());
  Hid sp(H5Screate(H5S_SCALAR), H5Sclose);
  Hid a(H5Acreate2(obj, name.c_str(), t, sp, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid()) write_fail(path, "cannot create attribute '" + name + "'");
  std::vector<char> buf(value.size() + 1, '\0');
  std::memcpy(buf.data(), value.data(), value.size());
  if (H5Awrite(a, t, buf.data()) < 0) write_fail(path, "cannot write attribute '" + name + "'");
}

void attr_strings(const std::string& path, hid_t obj, const std::string& name,
                  const std::vector<std::string>& values) {
  std::size_t len = 0;
  for (auto& v : values) len = std::max(len, v.size());
  Hid t = string_type(len);
  const hsize_t dims[1] = {values.size()};
  Hid sp(H5Screate_simple(1, dims, nullptr), H5Sclose);
  Hid a(H5Acreate2(obj, name.c_str(), t, sp, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid()) write_fail(path, "cannot create attribute '" + name + "'");
  std::vector<char> buf(values.size() * (len + 1), '\0');
  for (std::size_t k = 0; k < values.size(); ++k)
    std::memcpy(buf.data() + k * (len + 1), values[k].data(), values[k].size());
  if (H5Awrite(a, t, buf.data()) < 0) write_fail(path, "cannot write attribute '" + name + "'");
}

template <class T>
void attr_numbers(const std::string& path, hid_t obj, const std::string& name, hid_t type,
                  const std::vector<T>& v, bool scalar) {
  const hsize_t dims[1] = {v.size()};
  Hid sp(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, dims, nullptr), H5Sclose);
  Hid a(H5Acreate2(obj, name.c_str(), type, sp, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid() || H5Awrite(a, type, v.data()) < 0)
    write_fail(path, "cannot write attribute '" + name + "'");
}

/// A dataset written in one go (time-independent data, contacts).
void write_dataset(const std::string& path, hid_t parent, const std::string& name, hid_t file_type,
                   hid_t mem_type, const std::vector<hsize_t>& dims, const void* data) {
  Hid sp(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  Hid d(H5Dcreate2(parent, name.c_str(), file_type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
        H5Dclose);
  if (!d.valid()) write_fail(path, "cannot create dataset '" + name + "'");
  hsize_t total = 1;
  for (auto x : dims) total *= x;
  if (total > 0 && H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    write_fail(path, "cannot write dataset '" + name + "'");
}

/// H5MD units module: a string attribute "unit" on a dataset (written only when the
/// snapshot is in SI units, see WriterCore::si).
void unit_attr(const std::string& path, hid_t parent, const std::string& dataset, const char* unit) {
  Hid d(H5Dopen2(parent, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) write_fail(path, "cannot open dataset '" + dataset + "'");
  attr_string(path, d, "unit", unit);
}

/// One time-dependent H5MD element under construction: `value` [T][frame dims...].
/// Datasets are chunked with an unlimited first dimension when the file is a
/// trajectory, contiguous [1][...] otherwise (fastest for one frame).
struct ElementWriter {
  std::string name;
  Hid value;
  hid_t mem_type = -1;
  std::vector<hsize_t> frame_dims;  // dims after the time axis
};

Hid create_value(const std::string& path, hid_t group, const char* name, hid_t file_type,
                 const std::vector<hsize_t>& frame_dims, bool extendible) {
  std::vector<hsize_t> dims{extendible ? 0u : 1u}, maxdims{extendible ? H5S_UNLIMITED : 1u};
  std::vector<hsize_t> chunk{1};
  for (auto d : frame_dims) {
    dims.push_back(d);
    maxdims.push_back(d);
    chunk.push_back(std::max<hsize_t>(d, 1));  // chunk dims must be > 0
  }
  Hid sp(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data()), H5Sclose);
  Hid dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (extendible) H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data());
  hid_t d = H5Dcreate2(group, name, file_type, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  if (d < 0) write_fail(path, std::string("cannot create dataset '") + name + "'");
  return Hid(d, H5Dclose);
}

/// Writes row `t` of an element dataset (extending it first if needed).
void write_row(const std::string& path, const std::string& what, hid_t dset, hid_t mem_type,
               const std::vector<hsize_t>& frame_dims, hsize_t t, const void* data) {
  std::vector<hsize_t> dims{t + 1}, start{t}, count{1};
  for (auto d : frame_dims) {
    dims.push_back(d);
    start.push_back(0);
    count.push_back(d);
  }
  Hid fsp(H5Dget_space(dset), H5Sclose);
  std::vector<hsize_t> cur(dims.size());
  H5Sget_simple_extent_dims(fsp, cur.data(), nullptr);
  if (cur[0] < t + 1) {
    if (H5Dset_extent(dset, dims.data()) < 0) write_fail(path, "cannot extend '" + what + "'");
    fsp = Hid(H5Dget_space(dset), H5Sclose);
  }
  hsize_t total = 1;
  for (auto d : frame_dims) total *= d;
  if (total == 0) return;
  H5Sselect_hyperslab(fsp, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Hid msp(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose);
  if (H5Dwrite(dset, mem_type, msp, fsp, H5P_DEFAULT, data) < 0)
    write_fail(path, "cannot write '" + what + "'");
}

void write_contacts(const std::string& path, hid_t parent, const std::string& name, const Snapshot& s,
                    bool si) {
  Hid g = make_group(path, parent, name);
  attr_numbers<int>(path, g, "present", H5T_NATIVE_INT, {1}, true);
  attr_numbers<std::int64_t>(path, g, "step", H5T_NATIVE_INT64, {s.step}, true);
  const std::size_t m = s.contacts.size();
  std::vector<std::int64_t> i(m), j(m);
  std::vector<double> fn(3 * m), ft(3 * m), mr(3 * m), mt(3 * m), ov(m), a(m);
  std::vector<std::uint32_t> fl(m);
  for (std::size_t c = 0; c < m; ++c) {
    const Contact& k = s.contacts[c];
    i[c] = k.i;
    j[c] = k.j;
    for (int d = 0; d < 3; ++d) {
      fn[3 * c + d] = k.normal_force[d];
      ft[3 * c + d] = k.tangential_force[d];
      mr[3 * c + d] = k.rolling_torque[d];
      mt[3 * c + d] = k.twisting_torque[d];
    }
    ov[c] = k.overlap;
    a[c] = k.contact_radius;
    fl[c] = k.flags;
  }
  const std::vector<hsize_t> d1{m}, d3{m, 3};
  write_dataset(path, g, "i", H5T_STD_I64LE, H5T_NATIVE_INT64, d1, i.data());
  write_dataset(path, g, "j", H5T_STD_I64LE, H5T_NATIVE_INT64, d1, j.data());
  write_dataset(path, g, "normal_force", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, d3, fn.data());
  write_dataset(path, g, "tangential_force", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, d3, ft.data());
  write_dataset(path, g, "rolling_torque", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, d3, mr.data());
  write_dataset(path, g, "twisting_torque", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, d3, mt.data());
  write_dataset(path, g, "overlap", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, d1, ov.data());
  write_dataset(path, g, "contact_radius", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, d1, a.data());
  write_dataset(path, g, "flags", H5T_STD_U32LE, H5T_NATIVE_UINT32, d1, fl.data());
  if (s.has_contact_age) {
    std::vector<double> age(m);
    for (std::size_t c = 0; c < m; ++c) age[c] = s.contacts[c].age;
    write_dataset(path, g, "age", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, d1, age.data());
    if (si) unit_attr(path, g, "age", "s");
  }
  if (si) {
    unit_attr(path, g, "normal_force", "N");
    unit_attr(path, g, "tangential_force", "N");
    unit_attr(path, g, "rolling_torque", "N m");
    unit_attr(path, g, "twisting_torque", "N m");
    unit_attr(path, g, "overlap", "m");
    unit_attr(path, g, "contact_radius", "m");
  }
}

const std::set<std::string>& standard_elements() {
  static const std::set<std::string> k = {"box", "position", "velocity", "angular_velocity",
                                          "id", "species", "radius", "image", "force", "mass",
                                          "charge"};
  return k;
}

void check_snapshot_for_write(const std::string& path, const Snapshot& s,
                              const std::vector<ExtraColumn>& extra) {
  detail::check_sizes_for_write(path, s);
  const std::size_t n = s.size();
  std::set<std::string> names;
  for (const auto& e : extra) {
    if (e.name.empty() || e.name.find('/') != std::string::npos || e.name == "." ||
        e.name.find_first_of(" \t\r\n") != std::string::npos)
      throw InputError(path + ": extra array name '" + e.name + "' must be non-empty without '/' or blanks");
    if (standard_elements().count(e.name))
      throw InputError(path + ": extra array '" + e.name + "' clashes with an H5MD element name");
    if (!names.insert(e.name).second) throw InputError(path + ": extra array '" + e.name + "' given twice");
    if (e.values.size() != n)
      throw InputError(path + ": cannot write: extra array '" + e.name + "' has " +
                       std::to_string(e.values.size()) + " entries for " + std::to_string(n) + " particles");
    for (std::size_t k = 0; k < n; ++k)
      if (std::isnan(e.values[k]))  // as for dumps: +-inf allowed, NaN never
        throw InputError(path + ": extra array '" + e.name + "' is NaN for particle id " +
                         std::to_string(s.id[k]));
  }
}

// ---------------------------------------------------------------- trajectory writer

/// The writer behind both write_h5md (one frame, contiguous) and H5mdTrajectoryWriter.
struct WriterCore {
  std::string path;
  AtomicFile file;
  bool trajectory;  // false: single-frame layout (contiguous, /contacts flat)
  Hid fid;
  std::vector<ElementWriter> elements;  // position first
  Hid step_ds, time_ds;
  std::size_t frames = 0;
  std::size_t n = 0;
  Box box;
  bool has_type = false, has_vel = false, has_omega = false;
  std::vector<std::string> extra_names;
  Hid contacts_group;  // /contacts for trajectories
  bool closed = false;
  bool si = true;  // write H5MD "unit" attributes

  WriterCore(const std::string& p, bool overwrite, bool traj)
      : path(p), file(p, overwrite), trajectory(traj) {}

  void open_file() {
    // The temp file is created by HDF5 itself; AtomicFile renames it on commit().
    hid_t f = H5Fcreate(file.temp_path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (f < 0) throw OutputError(path + ": cannot create HDF5 file '" + file.temp_path() + "'");
    fid = Hid(f, H5Fclose);
  }

  void write_static(const Snapshot& s) {
    // Snapshots are SI unless they say otherwise (e.g. read from an 'lj' LAMMPS dump).
    auto u = s.metadata.find("units");
    si = u == s.metadata.end() || u->second == "si";
    // /h5md: H5MD 1.1 root metadata.
    {
      Hid h5md = make_group(path, fid, "h5md");
      attr_numbers<int>(path, h5md, "version", H5T_NATIVE_INT, {1, 1}, false);
      Hid author = make_group(path, h5md, "author");
      auto it = s.metadata.find("author");
      attr_string(path, author, "name", it != s.metadata.end() ? it->second : std::string("unknown"));
      Hid creator = make_group(path, h5md, "creator");
      attr_string(path, creator, "name", PACK_PROGRAM_NAME);
      attr_string(path, creator, "version", PACK_VERSION);
    }
    Hid particles = make_group(path, fid, "particles");
    Hid all = make_group(path, particles, "all");
    {
      Hid boxg = make_group(path, all, "box");
      attr_numbers<int>(path, boxg, "dimension", H5T_NATIVE_INT, {3}, true);
      std::vector<std::string> b;
      for (int a = 0; a < 3; ++a) b.push_back(s.box.periodic[a] ? "periodic" : "none");
      attr_strings(path, boxg, "boundary", b);
      const double edges[3] = {s.box.length(0), s.box.length(1), s.box.length(2)};
      write_dataset(path, boxg, "edges", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {3}, edges);
      // Our extension: the lower corner, so that boxes not starting at 0 survive, and
      // the upper one, because lo + (hi - lo) need not round back to hi bit for bit.
      write_dataset(path, boxg, "lo", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {3}, s.box.lo.data());
      write_dataset(path, boxg, "hi", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {3}, s.box.hi.data());
      if (si)
        for (const char* d : {"edges", "lo", "hi"}) unit_attr(path, boxg, d, "m");
    }
    auto element = [&](const std::string& name, hid_t file_type, hid_t mem_type,
                       std::vector<hsize_t> frame_dims, const char* unit = nullptr) {
      Hid g = make_group(path, all, name);
      ElementWriter e;
      e.name = name;
      e.mem_type = mem_type;
      e.frame_dims = frame_dims;
      e.value = create_value(path, g, "value", file_type, frame_dims, trajectory);
      if (si && unit) attr_string(path, e.value, "unit", unit);
      if (elements.empty()) {
        // position owns step and time; the other elements hard-link to them (H5MD
        // allows shared step/time, and it keeps them consistent by construction).
        step_ds = create_value(path, g, "step", H5T_STD_I64LE, {}, trajectory);
        time_ds = create_value(path, g, "time", H5T_IEEE_F64LE, {}, trajectory);
        if (si) attr_string(path, time_ds, "unit", "s");
      } else {
        const std::string pos = std::string(kAll) + "/position/";
        if (H5Lcreate_hard(fid, (pos + "step").c_str(), g, "step", H5P_DEFAULT, H5P_DEFAULT) < 0 ||
            H5Lcreate_hard(fid, (pos + "time").c_str(), g, "time", H5P_DEFAULT, H5P_DEFAULT) < 0)
          write_fail(path, "cannot link step/time of '" + name + "'");
      }
      elements.push_back(std::move(e));
    };
    const hsize_t nn = n;
    element("position", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {nn, 3}, "m");
    element("id", H5T_STD_I64LE, H5T_NATIVE_INT64, {nn});
    element("radius", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {nn}, "m");
    if (has_type) element("species", H5T_STD_I32LE, H5T_NATIVE_INT, {nn});
    if (has_vel) element("velocity", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {nn, 3}, "m s-1");
    if (has_omega) element("angular_velocity", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {nn, 3}, "rad s-1");
    for (auto& e : extra_names) element(e, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {nn});

    Hid params = make_group(path, fid, "parameters");
    for (const auto& [k, v] : s.metadata) {
      if (k.empty() || k == ".") throw InputError(path + ": metadata key '" + k + "' is not a valid name");
      attr_string(path, params, k, v);
    }
    if (trajectory) contacts_group = make_group(path, fid, "contacts");
  }

  void append(const Snapshot& s, const std::vector<ExtraColumn>& extra) {
    if (closed) throw InternalError(path + ": append() after close()");
    check_snapshot_for_write(path, s, extra);
    if (frames == 0) {
      n = s.size();
      box = s.box;
      has_type = !s.type.empty();
      has_vel = !s.velocity.empty();
      has_omega = !s.angular_velocity.empty();
      for (auto& e : extra) extra_names.push_back(e.name);
      open_file();
      write_static(s);
    } else {
      const std::string f = path + ": frame " + std::to_string(frames) + " (step " +
                            std::to_string(s.step) + ") does not match the first frame: ";
      if (s.size() != n)
        throw InputError(f + std::to_string(s.size()) + " particles instead of " + std::to_string(n));
      if (s.box.lo != box.lo || s.box.hi != box.hi || s.box.periodic != box.periodic)
        throw InputError(f + "the box differs (a trajectory file has one fixed box)");
      if (has_type != !s.type.empty() || has_vel != !s.velocity.empty() ||
          has_omega != !s.angular_velocity.empty())
        throw InputError(f + "the set of optional arrays (type, velocity, angular velocity) differs");
      std::vector<std::string> names;
      for (auto& e : extra) names.push_back(e.name);
      if (names != extra_names) throw InputError(f + "the extra arrays differ");
    }
    const hsize_t t = frames;
    std::vector<double> buf;
    auto put_vec3 = [&](ElementWriter& e, const std::vector<Vec3>& v) {
      buf.resize(3 * n);
      for (std::size_t k = 0; k < n; ++k)
        for (int d = 0; d < 3; ++d) buf[3 * k + d] = v[k][d];
      write_row(path, e.name, e.value, e.mem_type, e.frame_dims, t, buf.data());
    };
    for (auto& e : elements) {
      if (e.name == "position") put_vec3(e, s.position);
      else if (e.name == "velocity") put_vec3(e, s.velocity);
      else if (e.name == "angular_velocity") put_vec3(e, s.angular_velocity);
      else if (e.name == "id") write_row(path, e.name, e.value, e.mem_type, e.frame_dims, t, s.id.data());
      else if (e.name == "radius") write_row(path, e.name, e.value, e.mem_type, e.frame_dims, t, s.radius.data());
      else if (e.name == "species") write_row(path, e.name, e.value, e.mem_type, e.frame_dims, t, s.type.data());
      else {
        for (auto& x : extra)
          if (x.name == e.name) write_row(path, e.name, e.value, e.mem_type, e.frame_dims, t, x.values.data());
      }
    }
    const std::int64_t step = s.step;
    write_row(path, "position/step", step_ds, H5T_NATIVE_INT64, {}, t, &step);
    write_row(path, "position/time", time_ds, H5T_NATIVE_DOUBLE, {}, t, &s.time);
    if (s.has_contacts) {
      if (trajectory) write_contacts(path, contacts_group, "frame_" + std::to_string(frames), s, si);
      else write_contacts(path, fid, "contacts", s, si);
    }
    ++frames;
  }

  void close() {
    if (closed) return;
    if (frames == 0) throw InputError(path + ": no frame was appended; nothing to write");
    elements.clear();
    step_ds.reset();
    time_ds.reset();
    contacts_group.reset();
    if (H5Fflush(fid, H5F_SCOPE_GLOBAL) < 0) write_fail(path, "flush failed (disk full?)");
    fid.reset();
    file.commit();
    closed = true;
  }
};

}  // namespace

struct H5mdTrajectoryWriter::Impl : WriterCore {
  using WriterCore::WriterCore;
};

H5mdTrajectoryWriter::H5mdTrajectoryWriter(const std::string& path, bool overwrite)
    : impl_(std::make_unique<Impl>(path, overwrite, true)) {}

H5mdTrajectoryWriter::H5mdTrajectoryWriter(H5mdTrajectoryWriter&&) noexcept = default;

// Members close in reverse order: HDF5 ids before the AtomicFile that removes the
// temporary file when close() was never reached.
H5mdTrajectoryWriter::~H5mdTrajectoryWriter() {
  SilenceHdf5 quiet;
  impl_.reset();
}

void H5mdTrajectoryWriter::append(const Snapshot& s, const std::vector<ExtraColumn>& extra) {
  if (!impl_) throw InternalError("H5mdTrajectoryWriter: append() on a moved-from writer");
  SilenceHdf5 quiet;
  impl_->append(s, extra);
}

std::size_t H5mdTrajectoryWriter::frames() const { return impl_ ? impl_->frames : 0; }

void H5mdTrajectoryWriter::close() {
  if (!impl_) throw InternalError("H5mdTrajectoryWriter: close() on a moved-from writer");
  SilenceHdf5 quiet;
  impl_->close();
}

void write_h5md(const std::string& path, const Snapshot& s, const std::vector<ExtraColumn>& extra,
                bool overwrite) {
  SilenceHdf5 quiet;
  WriterCore w(path, overwrite, false);
  w.append(s, extra);
  w.close();
}

// ---------------------------------------------------------------- reading

namespace {
struct H5Reader {
  std::string path;
  Hid fid;

  [[noreturn]] void fail(const std::string& what) const { throw InputError(path + ": " + what); }

  bool exists(const std::string& p) const {
    // H5Lexists needs every intermediate link to exist: check component by component.
    std::size_t pos = 1;
    while (true) {
      const std::size_t next = p.find('/', pos);
      const std::string part = p.substr(0, next);
      if (H5Lexists(fid, part.c_str(), H5P_DEFAULT) <= 0) return false;
      if (next == std::string::npos) return true;
      pos = next + 1;
    }
  }

  bool is_group(const std::string& p) const {
    if (!exists(p)) return false;
    Hid o(H5Oopen(fid, p.c_str(), H5P_DEFAULT), H5Oclose);
    return o.valid() && H5Iget_type(o) == H5I_GROUP;
  }

  bool is_dataset(const std::string& p) const {
    if (!exists(p)) return false;
    Hid o(H5Oopen(fid, p.c_str(), H5P_DEFAULT), H5Oclose);
    return o.valid() && H5Iget_type(o) == H5I_DATASET;
  }

  Hid open_dataset(const std::string& p) const {
    if (!is_dataset(p)) fail("dataset " + p + " missing");
    hid_t d = H5Dopen2(fid, p.c_str(), H5P_DEFAULT);
    if (d < 0) fail("cannot open dataset " + p);
    return Hid(d, H5Dclose);
  }

  std::vector<hsize_t> shape(hid_t d) const {
    Hid sp(H5Dget_space(d), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(sp);
    std::vector<hsize_t> dims(rank > 0 ? rank : 0);
    if (rank > 0) H5Sget_simple_extent_dims(sp, dims.data(), nullptr);
    return dims;
  }

  static std::string shape_str(const std::vector<hsize_t>& d) {
    if (d.empty()) return "[] (scalar)";
    std::string s;
    for (auto x : d) {
      s += '[';
      s += std::to_string(x);
      s += ']';
    }
    return s;
  }

  /// Reads all of dataset `p` converted to `mem_type`, checking its shape.
  template <class T>
  std::vector<T> read_all(const std::string& p, hid_t mem_type, const std::vector<hsize_t>& want) const {
    Hid d = open_dataset(p);
    const auto dims = shape(d);
    if (dims != want) fail("dataset " + p + " has shape " + shape_str(dims) + ", expected " + shape_str(want));
    std::size_t total = 1;
    for (auto x : dims) total *= x;
    std::vector<T> v(total);
    if (total > 0 && H5Dread(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
      fail("cannot read dataset " + p + " (type not convertible?)");
    return v;
  }

  /// Reads row `t` of a time-dependent value [T][frame...]; checks T and frame dims.
  template <class T>
  std::vector<T> read_row(const std::string& p, hid_t mem_type, hsize_t frames, hsize_t t,
                          const std::vector<hsize_t>& frame_dims) const {
    Hid d = open_dataset(p);
    const auto dims = shape(d);
    std::vector<hsize_t> want{frames};
    want.insert(want.end(), frame_dims.begin(), frame_dims.end());
    if (dims != want)
      fail("dataset " + p + " has shape " + shape_str(dims) + ", expected " + shape_str(want));
    std::vector<hsize_t> start(dims.size(), 0), count = want;
    start[0] = t;
    count[0] = 1;
    std::size_t total = 1;
    for (auto x : frame_dims) total *= x;
    std::vector<T> v(total);
    if (total == 0) return v;
    Hid fsp(H5Dget_space(d), H5Sclose);
    H5Sselect_hyperslab(fsp, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
    Hid msp(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose);
    if (H5Dread(d, mem_type, msp, fsp, H5P_DEFAULT, v.data()) < 0)
      fail("cannot read dataset " + p + " (type not convertible?)");
    return v;
  }

  /// A per-particle H5MD element: time-dependent group (value row t) or a plain
  /// time-independent dataset [N...].
  template <class T>
  std::vector<T> read_element(const std::string& p, hid_t mem_type, hsize_t frames, hsize_t t,
                              const std::vector<hsize_t>& frame_dims) const {
    if (is_group(p)) return read_row<T>(p + "/value", mem_type, frames, t, frame_dims);
    return read_all<T>(p, mem_type, frame_dims);
  }

  std::string read_string_attr(hid_t obj, const std::string& name, const std::string& where) const {
    Hid a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
    if (!a.valid()) fail("attribute '" + name + "' of " + where + " missing");
    Hid t(H5Aget_type(a), H5Tclose);
    return read_strings(a, t, name, where).at(0);
  }

  std::vector<std::string> read_strings(hid_t a, hid_t t, const std::string& name,
                                        const std::string& where) const {
    if (H5Tget_class(t) != H5T_STRING) fail("attribute '" + name + "' of " + where + " is not a string");
    Hid sp(H5Aget_space(a), H5Sclose);
    const hssize_t count = std::max<hssize_t>(H5Sget_simple_extent_npoints(sp), 1);
    std::vector<std::string> out;
    // The memory type copies the file type so that its character set matches (HDF5
    // does not convert between ASCII and UTF-8).
    if (H5Tis_variable_str(t) > 0) {
      Hid mt(H5Tcopy(t), H5Tclose);
      std::vector<char*> ptrs(count, nullptr);
      if (H5Aread(a, mt, ptrs.data()) < 0) fail("cannot read attribute '" + name + "' of " + where);
      for (auto* p : ptrs) out.emplace_back(p ? p : "");
      H5Dvlen_reclaim(mt, sp, H5P_DEFAULT, ptrs.data());
    } else {
      const std::size_t len = H5Tget_size(t);
      Hid mt(H5Tcopy(t), H5Tclose);
      std::vector<char> buf(len * count + 1, '\0');
      if (H5Aread(a, mt, buf.data()) < 0) fail("cannot read attribute '" + name + "' of " + where);
      for (hssize_t k = 0; k < count; ++k) {
        const char* s = buf.data() + k * len;
        out.emplace_back(s, strnlen(s, len));
      }
    }
    return out;
  }

  std::vector<std::string> attr_names(hid_t obj) const {
    std::vector<std::string> names;
    auto cb = [](hid_t, const char* name, const H5A_info_t*, void* op) -> herr_t {
      static_cast<std::vector<std::string>*>(op)->emplace_back(name);
      return 0;
    };
    hsize_t idx = 0;
    H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, &idx, cb, &names);
    return names;
  }

  std::vector<std::string> link_names(const std::string& group) const {
    Hid g(H5Gopen2(fid, group.c_str(), H5P_DEFAULT), H5Gclose);
    std::vector<std::string> names;
    if (!g.valid()) return names;
    H5G_info_t info;
    if (H5Gget_info(g, &info) < 0) return names;
    for (hsize_t k = 0; k < info.nlinks; ++k) {
      const ssize_t len = H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
      if (len < 0) continue;
      std::string s(static_cast<std::size_t>(len) + 1, '\0');
      H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, k, s.data(), s.size(), H5P_DEFAULT);
      s.resize(static_cast<std::size_t>(len));
      names.push_back(s);
    }
    return names;
  }

  void open() {
    if (H5Fis_hdf5(path.c_str()) <= 0) fail("not an HDF5 file");
    hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) fail("cannot open as HDF5 (corrupt or truncated file?)");
    fid = Hid(f, H5Fclose);
    if (!is_group("/h5md")) fail("not an H5MD file: group /h5md missing");
    Hid h(H5Gopen2(fid, "/h5md", H5P_DEFAULT), H5Gclose);
    if (H5Aexists(h, "version") <= 0) fail("not an H5MD file: attribute /h5md version missing");
    Hid a(H5Aopen(h, "version", H5P_DEFAULT), H5Aclose);
    int v[2] = {0, 0};
    Hid sp(H5Aget_space(a), H5Sclose);
    if (H5Sget_simple_extent_npoints(sp) != 2 || H5Aread(a, H5T_NATIVE_INT, v) < 0)
      fail("attribute /h5md version is not two integers");
    if (v[0] != 1) fail("H5MD version " + std::to_string(v[0]) + "." + std::to_string(v[1]) +
                        " is not supported (expected 1.x)");
    if (!is_group(kAll)) fail("group " + std::string(kAll) + " missing");
  }

  /// Number of frames T, from the position value [T][N][3].
  std::pair<hsize_t, hsize_t> frames_and_particles() const {
    const std::string p = std::string(kAll) + "/position/value";
    Hid d = open_dataset(p);
    const auto dims = shape(d);
    if (dims.size() != 3 || dims[2] != 3)
      fail("dataset " + p + " has shape " + shape_str(dims) + ", expected [T][N][3]");
    return {dims[0], dims[1]};
  }

  /// Steps of every frame: a [T] dataset, or (H5MD 1.1) a scalar step with optional
  /// attribute "offset" meaning step_k = offset + k * step.
  std::vector<std::int64_t> steps(hsize_t frames) const {
    const std::string p = std::string(kAll) + "/position/step";
    Hid d = open_dataset(p);
    const auto dims = shape(d);
    if (dims.empty()) {
      std::int64_t step = 0, offset = 0;
      if (H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &step) < 0) fail("cannot read " + p);
      if (H5Aexists(d, "offset") > 0) {
        Hid a(H5Aopen(d, "offset", H5P_DEFAULT), H5Aclose);
        H5Aread(a, H5T_NATIVE_INT64, &offset);
      }
      std::vector<std::int64_t> v(frames);
      for (hsize_t k = 0; k < frames; ++k) v[k] = offset + static_cast<std::int64_t>(k) * step;
      return v;
    }
    return read_all<std::int64_t>(p, H5T_NATIVE_INT64, {frames});
  }

  double time_of(hsize_t frames, hsize_t t) const {
    const std::string p = std::string(kAll) + "/position/time";
    if (!is_dataset(p)) return 0;  // H5MD 1.1: time is optional
    Hid d = open_dataset(p);
    if (shape(d).empty()) {
      double dt = 0, offset = 0;
      H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &dt);
      if (H5Aexists(d, "offset") > 0) {
        Hid a(H5Aopen(d, "offset", H5P_DEFAULT), H5Aclose);
        H5Aread(a, H5T_NATIVE_DOUBLE, &offset);
      }
      return offset + static_cast<double>(t) * dt;
    }
    return read_all<double>(p, H5T_NATIVE_DOUBLE, {frames})[t];
  }

  Box box(hsize_t frames, hsize_t t) const {
    const std::string g = std::string(kAll) + "/box";
    if (!is_group(g)) fail("group " + g + " missing");
    Hid bg(H5Gopen2(fid, g.c_str(), H5P_DEFAULT), H5Gclose);
    Box b;
    if (H5Aexists(bg, "boundary") <= 0) fail("attribute 'boundary' of " + g + " missing");
    Hid a(H5Aopen(bg, "boundary", H5P_DEFAULT), H5Aclose);
    Hid at(H5Aget_type(a), H5Tclose);
    const auto bnd = read_strings(a, at, "boundary", g);
    if (bnd.size() != 3) fail("attribute 'boundary' of " + g + " has " + std::to_string(bnd.size()) +
                              " entries, expected 3");
    for (int k = 0; k < 3; ++k) {
      if (bnd[k] == "periodic") b.periodic[k] = true;
      else if (bnd[k] == "none") b.periodic[k] = false;
      else fail("attribute 'boundary' of " + g + ": '" + bnd[k] + "' is neither 'periodic' nor 'none'");
    }
    std::vector<double> edges;
    if (is_group(g + "/edges")) edges = read_row<double>(g + "/edges/value", H5T_NATIVE_DOUBLE, frames, t, {3});
    else edges = read_all<double>(g + "/edges", H5T_NATIVE_DOUBLE, {3});
    std::vector<double> lo{0, 0, 0};  // H5MD itself has no origin: 0 unless our 'lo' is there
    if (is_dataset(g + "/lo")) lo = read_all<double>(g + "/lo", H5T_NATIVE_DOUBLE, {3});
    std::vector<double> hi;
    if (is_dataset(g + "/hi")) hi = read_all<double>(g + "/hi", H5T_NATIVE_DOUBLE, {3});
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = lo[k];
      b.hi[k] = hi.empty() ? lo[k] + edges[k] : hi[k];
    }
    return b;
  }

  void read_contacts(const std::string& g, Snapshot& s) const {
    Hid grp(H5Gopen2(fid, g.c_str(), H5P_DEFAULT), H5Gclose);
    int present = 0;
    if (H5Aexists(grp, "present") > 0) {
      Hid a(H5Aopen(grp, "present", H5P_DEFAULT), H5Aclose);
      H5Aread(a, H5T_NATIVE_INT, &present);
    }
    if (present != 1) fail("group " + g + " lacks attribute present = 1");
    Hid d = open_dataset(g + "/i");
    const auto dims = shape(d);
    if (dims.size() != 1) fail("dataset " + g + "/i has shape " + shape_str(dims) + ", expected [M]");
    const hsize_t m = dims[0];
    const auto i = read_all<std::int64_t>(g + "/i", H5T_NATIVE_INT64, {m});
    const auto j = read_all<std::int64_t>(g + "/j", H5T_NATIVE_INT64, {m});
    const auto fn = read_all<double>(g + "/normal_force", H5T_NATIVE_DOUBLE, {m, 3});
    const auto ft = read_all<double>(g + "/tangential_force", H5T_NATIVE_DOUBLE, {m, 3});
    const auto mr = read_all<double>(g + "/rolling_torque", H5T_NATIVE_DOUBLE, {m, 3});
    const auto mt = read_all<double>(g + "/twisting_torque", H5T_NATIVE_DOUBLE, {m, 3});
    const auto ov = read_all<double>(g + "/overlap", H5T_NATIVE_DOUBLE, {m});
    const auto a = read_all<double>(g + "/contact_radius", H5T_NATIVE_DOUBLE, {m});
    const auto fl = read_all<std::uint32_t>(g + "/flags", H5T_NATIVE_UINT32, {m});
    // Optional (older files and other writers have none).
    const bool has_age = H5Lexists(grp, "age", H5P_DEFAULT) > 0;
    const auto age = has_age ? read_all<double>(g + "/age", H5T_NATIVE_DOUBLE, {m}) : std::vector<double>{};
    s.has_contacts = true;
    s.has_contact_age = has_age;
    s.contacts.resize(m);
    for (hsize_t c = 0; c < m; ++c) {
      Contact& k = s.contacts[c];
      k.i = i[c];
      k.j = j[c];
      k.normal_force = Vec3(fn[3 * c], fn[3 * c + 1], fn[3 * c + 2]);
      k.tangential_force = Vec3(ft[3 * c], ft[3 * c + 1], ft[3 * c + 2]);
      k.rolling_torque = Vec3(mr[3 * c], mr[3 * c + 1], mr[3 * c + 2]);
      k.twisting_torque = Vec3(mt[3 * c], mt[3 * c + 1], mt[3 * c + 2]);
      k.overlap = ov[c];
      k.contact_radius = a[c];
      k.flags = fl[c];
      if (has_age) k.age = age[c];
    }
  }

  void read_parameters(Snapshot& s) const {
    if (!is_group("/parameters")) return;
    Hid g(H5Gopen2(fid, "/parameters", H5P_DEFAULT), H5Gclose);
    for (const auto& name : attr_names(g)) {
      Hid a(H5Aopen(g, name.c_str(), H5P_DEFAULT), H5Aclose);
      Hid t(H5Aget_type(a), H5Tclose);
      const H5T_class_t cls = H5Tget_class(t);
      Hid sp(H5Aget_space(a), H5Sclose);
      if (cls == H5T_STRING) {
        s.metadata[name] = read_strings(a, t, name, "/parameters").at(0);
      } else if ((cls == H5T_FLOAT || cls == H5T_INTEGER) && H5Sget_simple_extent_npoints(sp) == 1) {
        // Numeric parameters written by other programs: kept as exact text.
        if (cls == H5T_INTEGER) {
          std::int64_t v = 0;
          H5Aread(a, H5T_NATIVE_INT64, &v);
          s.metadata[name] = std::to_string(v);
        } else {
          double v = 0;
          H5Aread(a, H5T_NATIVE_DOUBLE, &v);
          s.metadata[name] = format_exact(v);
        }
      }
    }
  }

  Snapshot frame(hsize_t frames, hsize_t n, hsize_t t, const std::vector<std::int64_t>& steps,
                 std::vector<ExtraColumn>* extras) const {
    Snapshot s;
    s.source = path + " frame " + std::to_string(t);
    s.frame_index = static_cast<std::int64_t>(t);
    s.step = steps[t];
    s.time = time_of(frames, t);
    s.box = box(frames, t);
    const std::string all = kAll;
    const auto pos = read_row<double>(all + "/position/value", H5T_NATIVE_DOUBLE, frames, t, {n, 3});
    s.position.resize(n);
    for (hsize_t k = 0; k < n; ++k) s.position[k] = Vec3(pos[3 * k], pos[3 * k + 1], pos[3 * k + 2]);
    if (!exists(all + "/radius")) fail("element " + all + "/radius missing (dataset " + all + "/radius/value)");
    s.radius = read_element<double>(all + "/radius", H5T_NATIVE_DOUBLE, frames, t, {n});
    if (exists(all + "/id")) {
      s.id = read_element<std::int64_t>(all + "/id", H5T_NATIVE_INT64, frames, t, {n});
    } else {
      // H5MD makes id optional; particles are then numbered 1..N in file order.
      s.id.resize(n);
      for (hsize_t k = 0; k < n; ++k) s.id[k] = static_cast<std::int64_t>(k) + 1;
    }
    if (exists(all + "/species")) s.type = read_element<int>(all + "/species", H5T_NATIVE_INT, frames, t, {n});
    auto vec3 = [&](const std::string& name, std::vector<Vec3>& out) {
      if (!exists(all + "/" + name)) return;
      const auto v = read_element<double>(all + "/" + name, H5T_NATIVE_DOUBLE, frames, t, {n, 3});
      out.resize(n);
      for (hsize_t k = 0; k < n; ++k) out[k] = Vec3(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
    };
    vec3("velocity", s.velocity);
    vec3("angular_velocity", s.angular_velocity);
    if (extras) {
      extras->clear();
      for (const auto& name : link_names(all)) {
        if (standard_elements().count(name)) continue;
        const std::string g = all + "/" + name;
        if (!is_group(g) || !is_dataset(g + "/value")) continue;
        Hid d = open_dataset(g + "/value");
        const auto dims = shape(d);
        if (dims.size() != 2 || dims[0] != frames || dims[1] != n) continue;  // not per-particle scalar
        extras->push_back(ExtraColumn{name, read_row<double>(g + "/value", H5T_NATIVE_DOUBLE, frames, t, {n})});
      }
    }
    const std::string per_frame = "/contacts/frame_" + std::to_string(t);
    if (is_group(per_frame)) read_contacts(per_frame, s);
    else if (frames == 1 && is_dataset("/contacts/i")) read_contacts("/contacts", s);
    read_parameters(s);
    s.validate_and_wrap();
    return s;
  }
};

}  // namespace

namespace detail {

std::vector<std::int64_t> h5md_timesteps(const std::string& path) {
  SilenceHdf5 quiet;
  H5Reader r{path, {}};
  r.open();
  return r.steps(r.frames_and_particles().first);
}

std::vector<Snapshot> read_h5md_frames(const std::string& path, const FrameSelection& sel,
                                       std::vector<std::vector<ExtraColumn>>* extras) {
  SilenceHdf5 quiet;
  H5Reader r{path, {}};
  r.open();
  const auto [frames, n] = r.frames_and_particles();
  const auto steps = r.steps(frames);
  std::vector<Snapshot> out;
  for (std::size_t t : resolve_selection(path, sel, steps)) {
    std::vector<ExtraColumn> ex;
    out.push_back(r.frame(frames, n, t, steps, extras ? &ex : nullptr));
    if (extras) extras->push_back(std::move(ex));
  }
  return out;
}

}  // namespace detail
}  // namespace pack::io

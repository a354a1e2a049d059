// H5MD writer and reader: layout as H5MD 1.1 prescribes (checked with the HDF5 C API
// directly, as another H5MD reader would see it), bit-exact round trip of every field,
// "no contact list" vs "zero contacts", trajectories, missing datasets.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstring>
#include <filesystem>

#include "io/snapshot_io.h"
#include "io_test_util.h"

using pack::Snapshot;
using pack::Vec3;
using pack::io::ExtraColumn;
using pack::io::FrameSelection;
using namespace iotest;

namespace {

std::vector<hsize_t> dims_of(hid_t file, const char* path) {
  hid_t d = H5Dopen2(file, path, H5P_DEFAULT);
  EXPECT_GE(d, 0) << path;
  if (d < 0) return {};
  hid_t sp = H5Dget_space(d);
  const int rank = H5Sget_simple_extent_ndims(sp);
  std::vector<hsize_t> dims(rank > 0 ? rank : 0);
  if (rank > 0) H5Sget_simple_extent_dims(sp, dims.data(), nullptr);
  H5Sclose(sp);
  H5Dclose(d);
  return dims;
}

std::string string_attr(hid_t obj, const char* name, std::size_t index = 0) {
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  EXPECT_GE(a, 0) << name;
  hid_t t = H5Aget_type(a);
  hid_t sp = H5Aget_space(a);
  const std::size_t len = H5Tget_size(t);
  const hssize_t n = std::max<hssize_t>(H5Sget_simple_extent_npoints(sp), 1);
  std::vector<char> buf(len * n + 1, 0);
  H5Aread(a, t, buf.data());
  H5Sclose(sp);
  H5Tclose(t);
  H5Aclose(a);
  return std::string(buf.data() + index * len, strnlen(buf.data() + index * len, len));
}

void delete_link(const std::string& file, const char* path) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  ASSERT_GE(H5Ldelete(f, path, H5P_DEFAULT), 0) << path;
  H5Fclose(f);
}

void expect_same_contacts(const Snapshot& a, const Snapshot& b) {
  ASSERT_EQ(a.has_contacts, b.has_contacts);
  ASSERT_EQ(a.has_contact_age, b.has_contact_age);
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t c = 0; c < a.contacts.size(); ++c) {
    const auto &x = a.contacts[c], &y = b.contacts[c];
    EXPECT_EQ(x.i, y.i);
    EXPECT_EQ(x.j, y.j);
    EXPECT_TRUE(same_vec(x.normal_force, y.normal_force));
    EXPECT_TRUE(same_vec(x.tangential_force, y.tangential_force));
    EXPECT_TRUE(same_vec(x.rolling_torque, y.rolling_torque));
    EXPECT_TRUE(same_vec(x.twisting_torque, y.twisting_torque));
    EXPECT_TRUE(same_bits(x.overlap, y.overlap));
    EXPECT_TRUE(same_bits(x.contact_radius, y.contact_radius));
    EXPECT_EQ(x.flags, y.flags);
    if (a.has_contact_age) EXPECT_TRUE(same_bits(x.age, y.age));
  }
}

}  // namespace

TEST(H5md, RoundTripIsBitExactForEveryField) {
  const Snapshot a = random_snapshot(1000, 11, true);
  std::vector<ExtraColumn> extra{{"volume", {}}, {"omega_s", {}}};
  for (std::size_t k = 0; k < a.size(); ++k) {
    extra[0].values.push_back(a.radius[k] * 1.7);
    extra[1].values.push_back(k == 5 ? INFINITY : -1.0 / (k + 3));
  }
  const std::string p = scratch("rt.h5");
  pack::io::write_h5md(p, a, extra);
  EXPECT_EQ(pack::io::detect_format(p), pack::io::FileFormat::H5md);
  std::vector<ExtraColumn> back;
  const Snapshot b = pack::io::read_snapshot_with_extras(p, back);
  expect_same_particles(a, b);
  expect_same_contacts(a, b);
  EXPECT_EQ(a.metadata, b.metadata);
  EXPECT_EQ(b.source, p + " frame 0");
  ASSERT_EQ(back.size(), 2u);
  // Extras come back sorted by name (HDF5 link order): omega_s, volume.
  EXPECT_EQ(back[0].name, "omega_s");
  EXPECT_EQ(back[1].name, "volume");
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_TRUE(same_bits(back[0].values[k], extra[1].values[k]));
    EXPECT_TRUE(same_bits(back[1].values[k], extra[0].values[k]));
  }
  // Without extras requested, the plain reader gives the same snapshot.
  expect_same_particles(a, pack::io::read_snapshot(p));
}

TEST(H5md, LayoutFollowsH5md11) {
  Snapshot s = random_snapshot(5, 12, true);
  s.metadata["author"] = "Test Author";
  const std::string p = scratch("layout.h5");
  pack::io::write_h5md(p, s, {{"volume", std::vector<double>(5, 1.0)}});
  hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  hid_t h5md = H5Gopen2(f, "/h5md", H5P_DEFAULT);
  ASSERT_GE(h5md, 0);
  {
    hid_t a = H5Aopen(h5md, "version", H5P_DEFAULT);
    int v[2] = {0, 0};
    H5Aread(a, H5T_NATIVE_INT, v);
    EXPECT_EQ(v[0], 1);
    EXPECT_EQ(v[1], 1);
    H5Aclose(a);
  }
  hid_t author = H5Gopen2(f, "/h5md/author", H5P_DEFAULT);
  EXPECT_EQ(string_attr(author, "name"), "Test Author");
  hid_t creator = H5Gopen2(f, "/h5md/creator", H5P_DEFAULT);
  EXPECT_EQ(string_attr(creator, "name"), "adhesive-packing");
  EXPECT_FALSE(string_attr(creator, "version").empty());
  hid_t box = H5Gopen2(f, "/particles/all/box", H5P_DEFAULT);
  ASSERT_GE(box, 0);
  {
    hid_t a = H5Aopen(box, "dimension", H5P_DEFAULT);
    int dim = 0;
    H5Aread(a, H5T_NATIVE_INT, &dim);
    EXPECT_EQ(dim, 3);
    H5Aclose(a);
  }
  EXPECT_EQ(string_attr(box, "boundary", 0), "periodic");
  EXPECT_EQ(string_attr(box, "boundary", 1), "none");
  EXPECT_EQ(string_attr(box, "boundary", 2), "periodic");
  {
    double edges[3];
    hid_t d = H5Dopen2(f, "/particles/all/box/edges", H5P_DEFAULT);
    H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, edges);
    H5Dclose(d);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(edges[k], s.box.hi[k] - s.box.lo[k]);
  }
  using V = std::vector<hsize_t>;
  EXPECT_EQ(dims_of(f, "/particles/all/position/value"), (V{1, 5, 3}));
  EXPECT_EQ(dims_of(f, "/particles/all/position/step"), (V{1}));
  EXPECT_EQ(dims_of(f, "/particles/all/position/time"), (V{1}));
  EXPECT_EQ(dims_of(f, "/particles/all/velocity/value"), (V{1, 5, 3}));
  EXPECT_EQ(dims_of(f, "/particles/all/angular_velocity/value"), (V{1, 5, 3}));
  EXPECT_EQ(dims_of(f, "/particles/all/species/value"), (V{1, 5}));
  EXPECT_EQ(dims_of(f, "/particles/all/id/value"), (V{1, 5}));
  EXPECT_EQ(dims_of(f, "/particles/all/radius/value"), (V{1, 5}));
  EXPECT_EQ(dims_of(f, "/particles/all/radius/step"), (V{1}));  // hard link to position/step
  EXPECT_EQ(dims_of(f, "/particles/all/volume/value"), (V{1, 5}));
  EXPECT_EQ(dims_of(f, "/particles/all/box/lo"), (V{3}));
  EXPECT_EQ(dims_of(f, "/contacts/i"), (V{2}));
  EXPECT_EQ(dims_of(f, "/contacts/normal_force"), (V{2, 3}));
  EXPECT_EQ(dims_of(f, "/contacts/flags"), (V{2}));
  {
    std::int64_t step = 0;
    hid_t d = H5Dopen2(f, "/particles/all/position/step", H5P_DEFAULT);
    H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &step);
    H5Dclose(d);
    EXPECT_EQ(step, s.step);
    hid_t c = H5Gopen2(f, "/contacts", H5P_DEFAULT);
    hid_t a = H5Aopen(c, "present", H5P_DEFAULT);
    int present = 0;
    H5Aread(a, H5T_NATIVE_INT, &present);
    EXPECT_EQ(present, 1);
    H5Aclose(a);
    H5Gclose(c);
  }
  {
    // H5MD units module: SI snapshot (no "units" metadata) gets unit attributes.
    hid_t d = H5Dopen2(f, "/particles/all/position/value", H5P_DEFAULT);
    EXPECT_EQ(string_attr(d, "unit"), "m");
    H5Dclose(d);
    d = H5Dopen2(f, "/particles/all/velocity/value", H5P_DEFAULT);
    EXPECT_EQ(string_attr(d, "unit"), "m s-1");
    H5Dclose(d);
    d = H5Dopen2(f, "/particles/all/position/time", H5P_DEFAULT);
    EXPECT_EQ(string_attr(d, "unit"), "s");
    H5Dclose(d);
    d = H5Dopen2(f, "/contacts/rolling_torque", H5P_DEFAULT);
    EXPECT_EQ(string_attr(d, "unit"), "N m");
    H5Dclose(d);
  }
  hid_t params = H5Gopen2(f, "/parameters", H5P_DEFAULT);
  EXPECT_EQ(string_attr(params, "mu_f"), "0.1");
  EXPECT_EQ(string_attr(params, "protocol"), "ballistic deposition, U0 = 0.5 m/s");
  H5Gclose(params);
  H5Gclose(box);
  H5Gclose(creator);
  H5Gclose(author);
  H5Gclose(h5md);
  H5Fclose(f);
}

TEST(H5md, NoUnitAttributesForNonSiSnapshots) {
  Snapshot s = random_snapshot(3, 19, false);
  s.metadata["units"] = "lj";  // e.g. converted from an lj LAMMPS dump
  const std::string p = scratch("lj.h5");
  pack::io::write_h5md(p, s);
  hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t d = H5Dopen2(f, "/particles/all/position/value", H5P_DEFAULT);
  EXPECT_EQ(H5Aexists(d, "unit"), 0);
  H5Dclose(d);
  H5Fclose(f);
  EXPECT_EQ(pack::io::read_snapshot(p).metadata.at("units"), "lj");
}

TEST(H5md, NoContactListDiffersFromZeroContacts) {
  Snapshot none = random_snapshot(6, 13, false);
  const std::string p = scratch("none.h5");
  pack::io::write_h5md(p, none);
  const Snapshot a = pack::io::read_snapshot(p);
  EXPECT_FALSE(a.has_contacts);
  Snapshot zero = none;
  zero.has_contacts = true;
  const std::string q = scratch("zero.h5");
  pack::io::write_h5md(q, zero);
  const Snapshot b = pack::io::read_snapshot(q);
  EXPECT_TRUE(b.has_contacts);
  EXPECT_TRUE(b.contacts.empty());
}

TEST(H5md, OptionalArraysAbsentStayAbsent) {
  Snapshot s = random_snapshot(6, 14, false);
  s.type.clear();
  s.velocity.clear();
  s.angular_velocity.clear();
  s.metadata.clear();
  const std::string p = scratch("minimal.h5");
  pack::io::write_h5md(p, s);
  const Snapshot b = pack::io::read_snapshot(p);
  expect_same_particles(s, b);
  EXPECT_TRUE(b.type.empty());
  EXPECT_TRUE(b.velocity.empty());
  EXPECT_TRUE(b.metadata.empty());
  // A contact list without ages (another writer's, or an older file) reads back without.
  Snapshot c = random_snapshot(6, 15, true);
  c.has_contact_age = false;
  pack::io::write_h5md(p, c, {}, true);
  const Snapshot d = pack::io::read_snapshot(p);
  ASSERT_TRUE(d.has_contacts);
  EXPECT_FALSE(d.has_contact_age);
}

TEST(H5md, MissingDatasetIsNamed) {
  const Snapshot s = random_snapshot(6, 15, true);
  const std::string p = scratch("broken.h5");
  pack::io::write_h5md(p, s);
  delete_link(p, "/particles/all/radius/value");
  EXPECT_CONTAINS(message_of([&] { pack::io::read_snapshot(p); }),
                  "broken.h5: dataset /particles/all/radius/value missing");
  pack::io::write_h5md(p, s, {}, true);
  delete_link(p, "/particles/all/position/value");
  EXPECT_CONTAINS(message_of([&] { pack::io::read_snapshot(p); }),
                  "broken.h5: dataset /particles/all/position/value missing");
  pack::io::write_h5md(p, s, {}, true);
  delete_link(p, "/contacts/overlap");
  EXPECT_CONTAINS(message_of([&] { pack::io::read_snapshot(p); }),
                  "broken.h5: dataset /contacts/overlap missing");
  pack::io::write_h5md(p, s, {}, true);
  delete_link(p, "/particles/all/box/edges");
  EXPECT_CONTAINS(message_of([&] { pack::io::read_snapshot(p); }),
                  "broken.h5: dataset /particles/all/box/edges missing");
  pack::io::write_h5md(p, s, {}, true);
  delete_link(p, "/h5md");
  EXPECT_CONTAINS(message_of([&] { pack::io::read_snapshot(p); }),
                  "broken.h5: not an H5MD file: group /h5md missing");
}

TEST(H5md, CorruptFileAndInvalidContentAreInputErrors) {
  const Snapshot s = random_snapshot(200, 16, true);
  const std::string p = scratch("cut.h5");
  pack::io::write_h5md(p, s);
  const std::string bytes = read_text(p);
  const std::string cut = write_text("cut_half.h5", bytes.substr(0, bytes.size() / 2));
  const std::string m = message_of([&] { pack::io::read_snapshot(cut); });
  EXPECT_CONTAINS(m, "cut_half.h5: ");
  // A particle outside the non-periodic y range is refused with its id and position.
  Snapshot out = random_snapshot(3, 17, false);
  out.position[1][1] = out.box.hi[1] + 1;
  const std::string q = scratch("outside.h5");
  pack::io::write_h5md(q, out);
  EXPECT_CONTAINS(message_of([&] { pack::io::read_snapshot(q); }),
                  "outside.h5 frame 0: particle id 10 at");
  FrameSelection ts;
  ts.timestep = 5;
  EXPECT_CONTAINS(message_of([&] { pack::io::read_snapshot(p, ts); }),
                  "no frame with timestep 5; timesteps present: 123456789012 (1 frame)");
}

TEST(H5md, WriteIsAtomicAndRespectsOverwrite) {
  const Snapshot s = random_snapshot(4, 18, false);
  const std::string p = write_text("exists.h5", "old");
  EXPECT_CONTAINS(message_of<pack::OutputError>([&] { pack::io::write_h5md(p, s); }), "exists");
  EXPECT_EQ(read_text(p), "old");
  // A refused write (bad extra name) leaves no file and no temporary behind.
  const std::string q = scratch("never.h5");
  EXPECT_CONTAINS(message_of([&] { pack::io::write_h5md(q, s, {{"a/b", std::vector<double>(4)}}); }),
                  "extra array name 'a/b'");
  EXPECT_CONTAINS(message_of([&] { pack::io::write_h5md(q, s, {{"phi", {0.5, NAN, 1, 1}}}); }),
                  "extra array 'phi' is NaN for particle id 10");
  EXPECT_FALSE(std::filesystem::exists(q));
  for (const auto& e : std::filesystem::directory_iterator(scratch_dir()))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

TEST(H5mdTrajectory, FramesAppendAndReadBackBySelection) {
  const std::string p = scratch("traj.h5");
  std::vector<Snapshot> frames;
  {
    pack::io::H5mdTrajectoryWriter w(p);
    for (int f = 0; f < 3; ++f) {
      Snapshot s = random_snapshot(50, 100 + f, f != 1);  // frame 1 has no contact list
      s.step = 1000 * f;
      s.time = 0.25 * f;
      std::vector<ExtraColumn> extra{{"volume", std::vector<double>(50, 0.5 * f)}};
      w.append(s, extra);
      frames.push_back(s);
    }
    EXPECT_EQ(w.frames(), 3u);
    EXPECT_FALSE(std::filesystem::exists(p));  // appears only on close()
    pack::io::H5mdTrajectoryWriter moved(std::move(w));  // movable, e.g. into an optional
    EXPECT_EQ(moved.frames(), 3u);
    moved.close();
  }
  EXPECT_EQ(pack::io::list_timesteps(p), (std::vector<std::int64_t>{0, 1000, 2000}));
  FrameSelection all;
  all.all = true;
  const auto v = pack::io::read_snapshots(p, all);
  ASSERT_EQ(v.size(), 3u);
  for (int f = 0; f < 3; ++f) {
    expect_same_particles(frames[f], v[f]);
    expect_same_contacts(frames[f], v[f]);
  }
  FrameSelection ix;
  ix.index = -2;
  EXPECT_EQ(pack::io::read_snapshot(p, ix).step, 1000);
  FrameSelection ts;
  ts.timestep = 2000;
  std::vector<ExtraColumn> extra;
  const Snapshot last = pack::io::read_snapshot_with_extras(p, extra, ts);
  EXPECT_EQ(last.time, 0.5);
  ASSERT_EQ(extra.size(), 1u);
  EXPECT_EQ(extra[0].values[7], 1.0);
  hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_EQ(dims_of(f, "/particles/all/position/value"), (std::vector<hsize_t>{3, 50, 3}));
  H5Fclose(f);
}

TEST(H5mdTrajectory, MismatchedFrameIsRefusedAndUnclosedWriterLeavesNothing) {
  const std::string p = scratch("bad_traj.h5");
  {
    pack::io::H5mdTrajectoryWriter w(p);
    w.append(random_snapshot(10, 1, false));
    EXPECT_CONTAINS(message_of([&] { w.append(random_snapshot(11, 2, false)); }),
                    "frame 1 (step 123456789012) does not match the first frame: 11 particles instead of 10");
    Snapshot moved = random_snapshot(10, 3, false);
    moved.box.hi[0] += 1;
    EXPECT_CONTAINS(message_of([&] { w.append(moved); }), "the box differs");
    // No close(): an exception path; the file must not appear.
  }
  EXPECT_FALSE(std::filesystem::exists(p));
  for (const auto& e : std::filesystem::directory_iterator(scratch_dir()))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

TEST(H5md, DumpToH5mdToDumpKeepsEverything) {
  // Cross-format round trip: dump -> snapshot -> H5MD -> snapshot -> dump: same bytes.
  const Snapshot a = pack::io::read_snapshot(data("two_frames.lmp"));
  const std::string h = scratch("x.h5");
  pack::io::write_h5md(h, a);
  const Snapshot b = pack::io::read_snapshot(h);
  expect_same_particles(a, b);
  const std::string d1 = scratch("a.dump"), d2 = scratch("b.dump");
  pack::io::write_lammps_dump(d1, a);
  pack::io::write_lammps_dump(d2, b);
  EXPECT_EQ(read_text(d1), read_text(d2));
}

TEST(H5md, EmptySnapshotAndSlashInMetadataKeyRoundTrip) {
  Snapshot s;
  s.box.hi = {1, 2, 3};
  s.has_contacts = true;
  s.metadata["model/normal"] = "jkr";  // registry-style keys contain '/'
  s.metadata["note"] = "";
  const std::string p = scratch("empty.h5");
  pack::io::write_h5md(p, s);
  const Snapshot b = pack::io::read_snapshot(p);
  EXPECT_EQ(b.size(), 0u);
  EXPECT_TRUE(b.has_contacts);
  EXPECT_EQ(b.metadata, s.metadata);
  EXPECT_EQ(b.box.hi, s.box.hi);
  const std::string d = scratch("empty.dump");
  pack::io::write_lammps_dump(d, s);
  EXPECT_EQ(pack::io::read_snapshot(d).size(), 0u);
}

namespace {

/// Writes an H5MD file the way another program might: float32 positions, variable-length
/// boundary strings, no lo/hi, time-independent radius [N], no id, scalar step with an
/// offset, no time, a numeric /parameters attribute.
void write_foreign_h5md(const std::string& path, int frames, int n) {
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hid_t h5md = H5Gcreate2(f, "/h5md", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  {
    const hsize_t two = 2;
    hid_t sp = H5Screate_simple(1, &two, nullptr);
    hid_t a = H5Acreate2(h5md, "version", H5T_STD_I32LE, sp, H5P_DEFAULT, H5P_DEFAULT);
    const int v[2] = {1, 0};
    H5Awrite(a, H5T_NATIVE_INT, v);
    H5Aclose(a);
    H5Sclose(sp);
  }
  hid_t particles = H5Gcreate2(f, "/particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  hid_t all = H5Gcreate2(particles, "all", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  hid_t box = H5Gcreate2(all, "box", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  {
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    const hsize_t three = 3;
    hid_t sp = H5Screate_simple(1, &three, nullptr);
    hid_t a = H5Acreate2(box, "boundary", t, sp, H5P_DEFAULT, H5P_DEFAULT);
    const char* b[3] = {"periodic", "periodic", "none"};
    H5Awrite(a, t, b);
    H5Aclose(a);
    hid_t d = H5Dcreate2(box, "edges", H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const double e[3] = {8, 8, 16};
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, e);
    H5Dclose(d);
    H5Sclose(sp);
    H5Tclose(t);
  }
  hid_t pos = H5Gcreate2(all, "position", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  {
    const hsize_t dims[3] = {static_cast<hsize_t>(frames), static_cast<hsize_t>(n), 3};
    hid_t sp = H5Screate_simple(3, dims, nullptr);
    hid_t d = H5Dcreate2(pos, "value", H5T_IEEE_F32LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    std::vector<float> v(frames * n * 3);
    for (int t = 0; t < frames; ++t)
      for (int k = 0; k < n; ++k)
        for (int a = 0; a < 3; ++a) v[(t * n + k) * 3 + a] = 0.5f * k + 0.25f * t + a;
    H5Dwrite(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Dclose(d);
    H5Sclose(sp);
    hid_t ssp = H5Screate(H5S_SCALAR);
    hid_t st = H5Dcreate2(pos, "step", H5T_STD_I32LE, ssp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const int step = 50;
    H5Dwrite(st, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, &step);
    hid_t off = H5Acreate2(st, "offset", H5T_STD_I32LE, ssp, H5P_DEFAULT, H5P_DEFAULT);
    const int offset = 1000;
    H5Awrite(off, H5T_NATIVE_INT, &offset);
    H5Aclose(off);
    H5Dclose(st);
    H5Sclose(ssp);
  }
  {
    const hsize_t nn = static_cast<hsize_t>(n);
    hid_t sp = H5Screate_simple(1, &nn, nullptr);
    hid_t d = H5Dcreate2(all, "radius", H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    std::vector<double> r(n, 0.25);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, r.data());
    H5Dclose(d);
    H5Sclose(sp);
  }
  hid_t params = H5Gcreate2(f, "/parameters", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  {
    hid_t ssp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(params, "dt", H5T_IEEE_F64LE, ssp, H5P_DEFAULT, H5P_DEFAULT);
    const double dt = 0.1;
    H5Awrite(a, H5T_NATIVE_DOUBLE, &dt);
    H5Aclose(a);
    H5Sclose(ssp);
  }
  H5Gclose(params);
  H5Gclose(pos);
  H5Gclose(box);
  H5Gclose(all);
  H5Gclose(particles);
  H5Gclose(h5md);
  H5Fclose(f);
}

}  // namespace

TEST(H5md, ReadsFilesOfOtherH5mdWriters) {
  const std::string p = scratch("foreign.h5");
  write_foreign_h5md(p, 3, 10);
  EXPECT_EQ(pack::io::list_timesteps(p), (std::vector<std::int64_t>{1000, 1050, 1100}));
  FrameSelection ts;
  ts.timestep = 1050;
  const Snapshot s = pack::io::read_snapshot(p, ts);
  ASSERT_EQ(s.size(), 10u);
  EXPECT_EQ(s.box.lo, (std::array<double, 3>{0, 0, 0}));  // no lo: H5MD origin 0
  EXPECT_EQ(s.box.hi, (std::array<double, 3>{8, 8, 16}));
  EXPECT_EQ(s.box.periodic, (std::array<bool, 3>{true, true, false}));
  EXPECT_EQ(s.id[0], 1);  // no id element: 1..N
  EXPECT_EQ(s.id[9], 10);
  EXPECT_EQ(s.position[3], Vec3(1.75, 2.75, 3.75));  // float32 values exact in double
  EXPECT_EQ(s.radius[4], 0.25);                       // time-independent [N] dataset
  EXPECT_EQ(s.time, 0.0);
  EXPECT_FALSE(s.has_contacts);
  EXPECT_EQ(s.metadata.at("dt"), "0.1");
  EXPECT_TRUE(s.type.empty());
}

// LAMMPS dump and contact writers: read -> write -> read is bit-exact, extra columns,
// atomic output, refusals.
#include <gtest/gtest.h>

#include <sstream>

#include "io/snapshot_io.h"
#include "io_test_util.h"

using pack::Snapshot;
using pack::Vec3;
using pack::io::ExtraColumn;
using namespace iotest;

TEST(DumpWriter, ReadWriteReadIsBitExact) {
  // Hand-made file -> write -> read: every field survives.
  const Snapshot a = pack::io::read_snapshot(data("two_frames.lmp"));
  const std::string p = scratch("rt.dump");
  pack::io::write_lammps_dump(p, a);
  const Snapshot b = pack::io::read_snapshot(p);
  expect_same_particles(a, b);
  // Awkward doubles (denormal, -0.0, 1e300, random mantissas) and extra columns.
  const Snapshot r = random_snapshot(500, 1, false);
  std::vector<ExtraColumn> extra{{"volume", {}}, {"c_omega_s", {}}};
  for (std::size_t k = 0; k < r.size(); ++k) {
    extra[0].values.push_back(r.radius[k] * 3.3);
    extra[1].values.push_back(k == 3 ? INFINITY : 1.0 / (k + 1));
  }
  const std::string q = scratch("random.dump");
  pack::io::write_lammps_dump(q, r, extra);
  std::vector<ExtraColumn> back;
  const Snapshot c = pack::io::read_snapshot_with_extras(q, back);
  expect_same_particles(r, c);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].name, "volume");
  EXPECT_EQ(back[1].name, "c_omega_s");
  for (std::size_t k = 0; k < r.size(); ++k) {
    EXPECT_TRUE(same_bits(back[0].values[k], extra[0].values[k]));
    EXPECT_TRUE(same_bits(back[1].values[k], extra[1].values[k]));
  }
  // Writing what was read gives the same bytes again (a fixed point).
  const std::string q2 = scratch("random2.dump");
  pack::io::write_lammps_dump(q2, c, back);
  EXPECT_EQ(read_text(q), read_text(q2));
}

TEST(DumpWriter, HeaderLayoutAndOptionalColumns) {
  Snapshot s;
  s.box.lo = {0, 0, 0};
  s.box.hi = {4, 4, 8};
  s.box.periodic = {true, true, false};
  s.id = {1, 2};
  s.position = {Vec3(0.5, 1, 1), Vec3(2, 2, 0.1)};
  s.radius = {0.5, 0.25};
  s.step = 7;
  s.time = 0.5;
  const std::string p = scratch("plain.dump");
  pack::io::write_lammps_dump(p, s);
  EXPECT_EQ(read_text(p),
            "ITEM: TIME\n0.5\nITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n2\n"
            "ITEM: BOX BOUNDS pp pp ff\n0 4\n0 4\n0 8\n"
            "ITEM: ATOMS id x y z radius\n1 0.5 1 1 0.5\n2 2 2 0.1 0.25\n");
  const Snapshot b = pack::io::read_snapshot(p);
  EXPECT_TRUE(b.type.empty());  // no type column written, none read back
  EXPECT_EQ(b.time, 0.5);
}

TEST(DumpWriter, OutputIsAtomicAndNeverOverwritesSilently) {
  const Snapshot r = random_snapshot(10, 2, false);
  const std::string p = write_text("exists.dump", "keep me\n");
  const std::string m = message_of<pack::OutputError>([&] { pack::io::write_lammps_dump(p, r); });
  EXPECT_CONTAINS(m, "exists.dump: exists");
  EXPECT_EQ(read_text(p), "keep me\n");
  pack::io::write_lammps_dump(p, r, {}, /*overwrite=*/true);
  EXPECT_EQ(pack::io::read_snapshot(p).size(), 10u);
  // A refused write leaves neither the target nor a temporary file behind.
  std::vector<ExtraColumn> bad{{"v", std::vector<double>(10, NAN)}};
  const std::string q = scratch("never.dump");
  EXPECT_CONTAINS(message_of([&] { pack::io::write_lammps_dump(q, r, bad); }),
                  "extra column 'v' is NaN for particle id 7");
  EXPECT_FALSE(std::filesystem::exists(q));
  for (const auto& e : std::filesystem::directory_iterator(scratch_dir()))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

TEST(DumpWriter, RefusesBadExtraColumns) {
  const Snapshot r = random_snapshot(4, 3, false);
  const std::string q = scratch("x.dump");
  EXPECT_CONTAINS(message_of([&] { pack::io::write_lammps_dump(q, r, {{"radius", std::vector<double>(4)}}); }),
                  "extra column 'radius' clashes with a standard column");
  EXPECT_CONTAINS(message_of([&] { pack::io::write_lammps_dump(q, r, {{"a b", std::vector<double>(4)}}); }),
                  "extra column name 'a b' must be non-empty without blanks");
  EXPECT_CONTAINS(message_of([&] { pack::io::write_lammps_dump(q, r, {{"v", std::vector<double>(3)}}); }),
                  "extra column 'v' has 3 values for 4 particles");
}

TEST(ContactWriter, PairLocalLayoutWithIdsAndFloorAsZero) {
  const Snapshot r = random_snapshot(8, 4, true);
  ASSERT_EQ(r.contacts.size(), 4u);
  const std::string p = scratch("contacts.dump");
  pack::io::write_lammps_contacts(p, r);
  std::istringstream in(read_text(p));
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 11u + 4u);
  EXPECT_EQ(lines[2], "ITEM: TIMESTEP");
  EXPECT_EQ(lines[3], "123456789012");
  EXPECT_EQ(lines[4], "ITEM: NUMBER OF ENTRIES");
  EXPECT_EQ(lines[5], "4");
  EXPECT_EQ(lines[6], "ITEM: BOX BOUNDS pp ff pp");
  EXPECT_EQ(lines[10].substr(0, 27), "ITEM: ENTRIES id1 id2 fx fy");
  for (std::size_t c = 0; c < 4; ++c) {
    std::istringstream row(lines[11 + c]);
    long long id1, id2;
    double v[17];
    unsigned flags;
    row >> id1 >> id2;
    for (double& x : v) row >> x;
    row >> flags;
    ASSERT_FALSE(row.fail()) << lines[11 + c];
    const pack::Contact& k = r.contacts[c];
    EXPECT_EQ(id1, r.id[k.i]);
    EXPECT_EQ(id2, k.j == pack::kWallIndex ? 0 : r.id[k.j]);
    for (int d = 0; d < 3; ++d) {
      EXPECT_EQ(v[d], k.normal_force[d] + k.tangential_force[d]);  // fx fy fz: total on id1
      EXPECT_EQ(v[3 + d], k.normal_force[d]);
      EXPECT_EQ(v[6 + d], k.tangential_force[d]);
      EXPECT_EQ(v[9 + d], k.rolling_torque[d]);
      EXPECT_EQ(v[12 + d], k.twisting_torque[d]);
    }
    EXPECT_EQ(v[15], k.overlap);
    EXPECT_EQ(v[16], k.contact_radius);
    EXPECT_EQ(flags, k.flags);
  }
}

TEST(ContactWriter, RefusesSnapshotWithoutContactList) {
  const Snapshot r = random_snapshot(4, 5, false);
  EXPECT_CONTAINS(message_of([&] { pack::io::write_lammps_contacts(scratch("c.dump"), r); }),
                  "the snapshot has no contact list");
  Snapshot z = random_snapshot(4, 5, true);
  z.id[1] = 0;  // id 0 would be confused with the floor
  EXPECT_CONTAINS(message_of([&] { pack::io::write_lammps_contacts(scratch("c.dump"), z); }),
                  "particle id 0 exists");
}

TEST(ContactReader, WriteThenReadIsBitExact) {
  const Snapshot r = random_snapshot(30, 6, true);
  const std::string p = scratch("contacts.dump");
  pack::io::write_lammps_contacts(p, r);
  Snapshot back = r;
  back.contacts.clear();
  back.has_contacts = false;
  pack::io::read_lammps_contacts(p, back);
  ASSERT_TRUE(back.has_contacts);
  ASSERT_EQ(back.contacts.size(), r.contacts.size());
  for (std::size_t c = 0; c < r.contacts.size(); ++c) {
    const auto &x = r.contacts[c], &y = back.contacts[c];
    EXPECT_EQ(x.i, y.i);
    EXPECT_EQ(x.j, y.j);  // including kWallIndex from id2 = 0
    EXPECT_TRUE(same_vec(x.normal_force, y.normal_force));
    EXPECT_TRUE(same_vec(x.tangential_force, y.tangential_force));
    EXPECT_TRUE(same_vec(x.rolling_torque, y.rolling_torque));
    EXPECT_TRUE(same_vec(x.twisting_torque, y.twisting_torque));
    EXPECT_TRUE(same_bits(x.overlap, y.overlap));
    EXPECT_TRUE(same_bits(x.contact_radius, y.contact_radius));
    EXPECT_EQ(x.flags, y.flags);
    EXPECT_TRUE(same_bits(x.age, y.age));
  }
  EXPECT_TRUE(back.has_contact_age);
  // Without ages the column is not written, and none are read.
  Snapshot no_age = r;
  no_age.has_contact_age = false;
  const std::string pa = scratch("contacts_noage.dump");
  pack::io::write_lammps_contacts(pa, no_age);
  Snapshot back2 = r;
  back2.has_contacts = false;
  back2.has_contact_age = false;
  pack::io::read_lammps_contacts(pa, back2);
  EXPECT_FALSE(back2.has_contact_age);
  // Zero contacts read back as an (empty) contact list.
  Snapshot none = r;
  none.contacts.clear();
  const std::string q = scratch("zero.dump");
  pack::io::write_lammps_contacts(q, none);
  Snapshot b2 = r;
  b2.has_contacts = false;
  pack::io::read_lammps_contacts(q, b2);
  EXPECT_TRUE(b2.has_contacts);
  EXPECT_TRUE(b2.contacts.empty());
}

TEST(ContactReader, BadContactFilesNameTheLine) {
  Snapshot r = random_snapshot(4, 7, false);
  r.step = 5;
  auto contacts = [](const std::string& cols, const std::vector<std::string>& rows, long step = 5) {
    std::string s = "ITEM: TIMESTEP\n" + std::to_string(step) + "\nITEM: NUMBER OF ENTRIES\n" +
                    std::to_string(rows.size()) + "\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\nITEM: ENTRIES " +
                    cols + "\n";
    for (auto& x : rows) s += x + "\n";
    return s;
  };
  // Ids of random_snapshot are 7, 10, 13, 16.
  std::string p = write_text("c1.dump", contacts("id1 id2 fnx fny fnz", {"7 10 1 2 3", "7 99 1 2 3"}));
  EXPECT_CONTAINS(message_of([&] { pack::io::read_lammps_contacts(p, r); }),
                  "c1.dump:11: id2 = 99 is not a particle of random");
  p = write_text("c2.dump", contacts("id1 fnx", {"7 1"}));
  EXPECT_CONTAINS(message_of([&] { pack::io::read_lammps_contacts(p, r); }),
                  "c2.dump:9: column 'id2' missing (columns: id1 fnx)");
  p = write_text("c3.dump", contacts("id1 id2 overlap", {"7 10 nan"}));
  EXPECT_CONTAINS(message_of([&] { pack::io::read_lammps_contacts(p, r); }),
                  "c3.dump:10: column 'overlap': expected a finite number, found 'nan'");
  p = write_text("c3b.dump", contacts("id1 id2 age", {"7 10 -1e-9"}));
  EXPECT_CONTAINS(message_of([&] { pack::io::read_lammps_contacts(p, r); }),
                  "c3b.dump:10: column 'age': expected a finite number >= 0 (s), found '-1e-9'");
  p = write_text("c4.dump", contacts("id1 id2", {"7 10"}, 0) + contacts("id1 id2", {"7 10"}, 1));
  EXPECT_CONTAINS(message_of([&] { pack::io::read_lammps_contacts(p, r); }),
                  "c4.dump: no contact frame with timestep 5 (the snapshot's); timesteps present: 0, 1 (2 frames)");
  p = write_text("c5.dump", contacts("id1 id2", {"7 7"}));
  EXPECT_CONTAINS(message_of([&] { pack::io::read_lammps_contacts(p, r); }),
                  "c5.dump:10: particle id 7 in contact with itself");
  EXPECT_CONTAINS(message_of([&] { pack::io::read_lammps_contacts(data("two_frames.lmp"), r); }),
                  "two_frames.lmp:5: this is a per-atom dump");
  EXPECT_FALSE(r.has_contacts);  // nothing attached by a failed read
}

// Cross-check against the peer that defines the format: LAMMPS itself (`lmp`, Debian
// package lammps, installed by .ci/install-deps). LAMMPS writes dumps of one system in
// three coordinate forms (x, xs + diameter + gzip, xu) that we must read identically,
// and LAMMPS's read_dump must accept the dumps we write, giving back the same numbers.
// Skipped (not failed) when lmp is not on PATH.
#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <random>

#include "io/snapshot_io.h"
#include "io_test_util.h"

using pack::Snapshot;
using pack::Vec3;
using pack::io::FrameSelection;
using namespace iotest;

namespace {

bool have_lmp() { return std::system("command -v lmp >/dev/null 2>&1") == 0; }

/// Runs LAMMPS on `input` inside `dir`; returns its exit status.
int run_lmp(const std::string& dir, const std::string& input) {
  write_text("in.lmp", input);
  const std::string cmd = "cd '" + dir + "' && lmp -in in.lmp -log none -screen none >lmp.out 2>&1";
  return std::system(cmd.c_str());
}

std::map<std::int64_t, std::size_t> index_by_id(const Snapshot& s) {
  std::map<std::int64_t, std::size_t> m;
  for (std::size_t k = 0; k < s.size(); ++k) m[s.id[k]] = k;
  return m;
}

}  // namespace

TEST(LammpsPeer, ReadsLammpsDumpsInEveryCoordinateForm) {
  if (!have_lmp()) GTEST_SKIP() << "lmp not installed";
  const std::string dir = scratch_dir();
  ASSERT_EQ(run_lmp(dir, R"(units lj
atom_style sphere
boundary p p f
region box block 0 4 -1 3 0 5
create_box 2 box
lattice sc 1.0
region inner block 0 4 -1 3 0.5 4.5
create_atoms 1 region inner
set type 1 diameter 0.8
set group all type/fraction 2 0.5 777
velocity all create 1.0 4928459
set group all omega 0.1 -0.2 0.3
fix 1 all nve/sphere
dump a all custom 1 a.dump id type x y z radius vx vy vz omegax omegay omegaz
dump_modify a time yes units yes format float %.17g
dump b all custom 1 b.dump.gz id xs ys zs diameter
dump_modify b format float %.17g
dump c all custom 1 c.dump id xu yu zu radius
dump_modify c format float %.17g
run 2
)"), 0) << read_text(dir + "/lmp.out");
  FrameSelection all;
  all.all = true;
  const auto a = pack::io::read_snapshots(dir + "/a.dump", all);
  const auto b = pack::io::read_snapshots(dir + "/b.dump.gz", all);
  const auto c = pack::io::read_snapshots(dir + "/c.dump", all);
  EXPECT_EQ(pack::io::detect_format(dir + "/b.dump.gz"), pack::io::FileFormat::LammpsDumpGzip);
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 3u);
  ASSERT_EQ(c.size(), 3u);
  for (std::size_t f = 0; f < 3; ++f) {
    EXPECT_EQ(a[f].step, static_cast<std::int64_t>(f));
    EXPECT_EQ(a[f].time, 0.005 * f);  // lj default timestep 0.005, as LAMMPS prints it
    EXPECT_EQ(a[f].metadata.at("units"), "lj");
    // 4 x 4 x 4 simple-cubic sites, kept off the fixed z walls: LAMMPS lets atoms drift
    // slightly past an 'f' wall between reneighborings, which our reader refuses.
    ASSERT_EQ(a[f].size(), 64u);
    EXPECT_EQ(a[f].box.periodic, (std::array<bool, 3>{true, true, false}));
    EXPECT_EQ(a[f].box.lo[1], -1.0);
    EXPECT_EQ(a[f].angular_velocity.size(), 64u);
    const auto ib = index_by_id(b[f]);
    const auto ic = index_by_id(c[f]);
    for (std::size_t k = 0; k < a[f].size(); ++k) {
      const std::size_t kb = ib.at(a[f].id[k]), kc = ic.at(a[f].id[k]);
      // Scaled coordinates go through x = lo + xs L twice (LAMMPS and us): a few ulps.
      for (int d = 0; d < 3; ++d) {
        EXPECT_NEAR(b[f].position[kb][d], a[f].position[k][d], 1e-14) << "id " << a[f].id[k];
        EXPECT_NEAR(c[f].position[kc][d], a[f].position[k][d], 1e-14) << "id " << a[f].id[k];
      }
      EXPECT_EQ(b[f].radius[kb], a[f].radius[k]);  // diameter / 2 is exact
      EXPECT_EQ(c[f].radius[kc], a[f].radius[k]);
    }
  }
  // The two types and two radii LAMMPS was told to assign.
  std::map<int, int> types;
  for (int t : a[0].type) ++types[t];
  EXPECT_EQ(types.size(), 2u);
  EXPECT_EQ(a[0].radius[0], 0.4);
}

TEST(LammpsPeer, LammpsReadsTheDumpsWeWrite) {
  if (!have_lmp()) GTEST_SKIP() << "lmp not installed";
  const std::string dir = scratch_dir();
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  Snapshot s;
  s.box.lo = {0, -1, 0};
  s.box.hi = {4, 3, 5};
  s.box.periodic = {true, true, false};
  s.step = 7;
  s.time = 0.5;
  s.metadata["units"] = "lj";
  for (int k = 0; k < 40; ++k) {
    s.id.push_back(k + 1);
    s.type.push_back(1 + k % 2);
    s.position.emplace_back(4 * u(rng), -1 + 4 * u(rng), 5 * u(rng));
    s.radius.push_back(0.5);
    s.velocity.emplace_back(u(rng) - 0.5, u(rng) - 0.5, (u(rng) - 0.5) / 3);
  }
  s.validate_and_wrap();
  pack::io::write_lammps_dump(dir + "/ours.dump", s);
  ASSERT_EQ(run_lmp(dir, R"(units lj
atom_style sphere
boundary p p f
region box block 0 1 0 1 0 1
create_box 2 box
read_dump ours.dump 7 x y z vx vy vz box yes add keep
dump a all custom 1 back.dump id type x y z radius vx vy vz
dump_modify a format float %.17g
run 0
)"), 0) << read_text(dir + "/lmp.out");
  const Snapshot back = pack::io::read_snapshot(dir + "/back.dump");
  ASSERT_EQ(back.size(), s.size());
  EXPECT_EQ(back.step, 7);
  for (int d = 0; d < 3; ++d) {
    EXPECT_EQ(back.box.lo[d], s.box.lo[d]);
    EXPECT_EQ(back.box.hi[d], s.box.hi[d]);
  }
  const auto ib = index_by_id(back);
  for (std::size_t k = 0; k < s.size(); ++k) {
    const std::size_t j = ib.at(s.id[k]);
    EXPECT_EQ(back.type[j], s.type[k]);
    EXPECT_TRUE(same_vec(back.position[j], s.position[k])) << "id " << s.id[k];
    EXPECT_TRUE(same_vec(back.velocity[j], s.velocity[k])) << "id " << s.id[k];
  }
}

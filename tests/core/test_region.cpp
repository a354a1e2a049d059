#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/region.h"

using namespace pack;

namespace {
// A column of 10 spheres of radius 1 stacked along z in an open-z box [0,20).
Snapshot column() {
  Snapshot s;
  s.box.hi = {4, 4, 20};
  s.box.periodic = {true, true, false};
  for (int k = 0; k < 10; ++k) {
    s.id.push_back(k + 1);
    s.position.emplace_back(2, 2, 1 + 2 * k);
    s.radius.push_back(1);
  }
  return s;
}
}  // namespace

TEST(Region, WholeBoxByDefault) {
  Snapshot s = column();
  Region r = resolve_region(s, {});
  EXPECT_EQ(r.count, 10u);
  EXPECT_DOUBLE_EQ(r.volume, 4 * 4 * 20);
}

TEST(Region, BulkRuleExcludesLayersAtFloorAndTop) {
  Snapshot s = column();
  RegionSpec spec;
  spec.bulk_radii = 3;  // floor at z=0, top surface at z=20: keep centres in [3, 17)
  Region r = resolve_region(s, spec);
  EXPECT_DOUBLE_EQ(r.z_lo, 3);
  EXPECT_DOUBLE_EQ(r.z_hi, 17);
  EXPECT_EQ(r.count, 7u);  // centres 3,5,...,15
  EXPECT_DOUBLE_EQ(r.volume, 4 * 4 * 14);
}

TEST(Region, ExplicitRangeAndErrors) {
  Snapshot s = column();
  RegionSpec spec;
  parse_z_range("4:", "--region", spec);
  Region r = resolve_region(s, spec);
  EXPECT_EQ(r.count, 8u);
  EXPECT_THROW(parse_z_range("4", "--region", spec), InputError);
  EXPECT_THROW(parse_z_range("a:3", "--region", spec), InputError);
  RegionSpec empty;
  parse_z_range("10:10", "--region", empty);
  EXPECT_THROW(resolve_region(s, empty), InputError);
  RegionSpec none;
  parse_z_range("2.1:2.5", "--region", none);
  try {
    resolve_region(s, none);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("contains no particle"), std::string::npos);
  }
}

#include <gtest/gtest.h>

#include "core/box.h"
#include "core/errors.h"

using pack::Box;
using pack::Vec3;

TEST(Box, WrapIsHalfOpenAlongPeriodicAxesOnly) {
  Box b;
  b.lo = {0, 0, 0};
  b.hi = {2, 2, 2};
  b.periodic = {true, true, false};
  Vec3 w = b.wrap(Vec3(2.0, -0.5, 2.5));
  EXPECT_EQ(w[0], 0.0);  // hi maps to lo: [lo, hi)
  EXPECT_EQ(w[1], 1.5);
  EXPECT_EQ(w[2], 2.5);  // open axis untouched
  // A tiny negative number must not wrap onto hi itself.
  Vec3 t = b.wrap(Vec3(-1e-300, 0, 0));
  EXPECT_LT(t[0], 2.0);
  EXPECT_GE(t[0], 0.0);
}

TEST(Box, MinimumImage) {
  Box b;
  b.hi = {10, 10, 10};
  b.periodic = {true, false, true};
  Vec3 d = b.min_image(Vec3(1, 1, 1), Vec3(9, 9, 9));
  EXPECT_DOUBLE_EQ(d[0], -2);
  EXPECT_DOUBLE_EQ(d[1], 8);
  EXPECT_DOUBLE_EQ(d[2], -2);
  EXPECT_EQ(b.boundary_string(), "pp ff pp");
}

TEST(Box, RejectsEmptyAxis) {
  Box b;
  b.hi = {1, 0, 1};
  EXPECT_THROW(b.validate("test"), pack::InputError);
}

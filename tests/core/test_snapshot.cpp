#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"
#include "core/snapshot.h"

using pack::Snapshot;
using pack::Vec3;

namespace {
Snapshot two_particles() {
  Snapshot s;
  s.source = "mem";
  s.box.hi = {4, 4, 4};
  s.box.periodic = {true, true, false};
  s.id = {1, 2};
  s.position = {Vec3(1, 1, 1), Vec3(5, 2, 2)};
  s.radius = {0.5, 0.5};
  return s;
}
std::string message_of(Snapshot s) {
  try {
    s.validate_and_wrap();
  } catch (const pack::InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Snapshot, ValidWrapsPeriodicCoordinates) {
  Snapshot s = two_particles();
  s.validate_and_wrap();
  EXPECT_DOUBLE_EQ(s.position[1][0], 1.0);
}

TEST(Snapshot, RejectsDuplicateIds) {
  Snapshot s = two_particles();
  s.id[1] = 1;
  EXPECT_NE(message_of(s).find("duplicate particle id 1"), std::string::npos);
}

TEST(Snapshot, RejectsNonPositiveRadius) {
  Snapshot s = two_particles();
  s.radius[0] = 0;
  EXPECT_NE(message_of(s).find("not a positive finite number"), std::string::npos);
  s.radius[0] = -1;
  EXPECT_NE(message_of(s).find("particle id 1"), std::string::npos);
}

TEST(Snapshot, RejectsNaNPosition) {
  Snapshot s = two_particles();
  s.position[0][2] = NAN;
  EXPECT_NE(message_of(s).find("non-finite position"), std::string::npos);
}

TEST(Snapshot, RejectsAtomOutsideOpenAxis) {
  Snapshot s = two_particles();
  s.position[0][2] = 4.5;
  EXPECT_NE(message_of(s).find("outside the non-periodic box along z"), std::string::npos);
}

TEST(Snapshot, MetadataRoundTripsExactly) {
  Snapshot s;
  s.set_meta("mu_f", 0.1);
  EXPECT_EQ(*s.meta_double("mu_f"), 0.1);
  s.set_meta("bad", std::string("abc"));
  EXPECT_THROW(s.meta_double("bad"), pack::InputError);
  EXPECT_FALSE(s.meta_double("absent").has_value());
}

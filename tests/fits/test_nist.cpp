// NIST StRD Misra1a (tests/data/fits/README.md): certified values to >= 4 correct digits
// from both certified starting points, scored as in ceres-solver's examples/nist.cc.
#include <gtest/gtest.h>

#include <cmath>

#include "fits/models.h"
#include "io/csv.h"

using namespace pack;
using namespace pack::fits;

namespace {
constexpr double kB1 = 2.3894212918E+02, kB2 = 5.5015643181E-04;
constexpr double kSd1 = 2.7070075241E+00, kSd2 = 7.2668688436E-06;
constexpr double kRss = 1.2455138894E-01;

XYPoints misra() {
  auto t = io::read_csv(std::string(PACK_TEST_DATA) + "/fits/misra1a.csv");
  XYPoints p;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    p.x.push_back(t.number(r, *t.column("x")));
    p.y.push_back(t.number(r, *t.column("y")));
  }
  return p;
}

double lre(double v, double cert) { return -std::log10(std::abs(v - cert) / std::abs(cert)); }

void check(double b1, double b2) {
  const XYPoints p = misra();
  ASSERT_EQ(p.size(), 14u);
  FitResult r = fit_saturation_law(p, b1, b2, FitOptions{});
  ASSERT_TRUE(r.converged) << r.termination;
  ASSERT_TRUE(r.usable);
  EXPECT_GE(lre(r.value("b1"), kB1), 4.0) << r.value("b1");
  EXPECT_GE(lre(r.value("b2"), kB2), 4.0) << r.value("b2");
  // Unweighted: the covariance is scaled by chi2_reduced = RSS / 12, as NIST does.
  EXPECT_GE(lre(r.param("b1").std_error, kSd1), 4.0) << r.param("b1").std_error;
  EXPECT_GE(lre(r.param("b2").std_error, kSd2), 4.0) << r.param("b2").std_error;
  EXPECT_GE(lre(r.chi2, kRss), 4.0) << r.chi2;
  EXPECT_EQ(r.dof(), 12);
}
}  // namespace

TEST(NistMisra1a, FromStart1) { check(500.0, 1e-4); }
TEST(NistMisra1a, FromStart2) { check(250.0, 5e-4); }

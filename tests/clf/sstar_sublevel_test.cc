// Issue 11 item 2: the Sstar enclosure contains docs/theory.md 2.3's S* = sup{|x| : L(x) <= Lhat}
// even when {L <= Lhat} has parts far from B_S that the radius search from S does not reach, and
// is never printed when that cannot be proven (docs/theory.md 2.3.1). On main each of these
// problems printed Sstar in [1, 1.0005] with S* = 3.0024, 100.005 or infinity.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "bounds/certify.h"
#include "bounds/quantities.h"
#include "clf/problem_file.h"

namespace fbv::bounds {
namespace {

/// A 1-D or 2-D problem x' = u, U = [-1, 1]^n, with the CLF `clf` (a problem-file expression).
std::unique_ptr<Problem> Make(const std::string& clf, int n) {
  const std::string text =
      n == 1 ? "name: far-sublevel\nstate: [x]\ninput: [u]\ninput_box: [[-1, 1]]\ndynamics: [u]\n"
               "clf:\n  expression: " + clf + "\n"
             : "name: far-sublevel-2d\nstate: [x, y]\ninput: [u, v]\ninput_box: [[-1, 1], [-1, 1]]\n"
               "dynamics: [u, v]\nclf:\n  expression: " + clf + "\n";
  return clf::LoadProblemText(text, "far_sublevel.yaml");
}

Quantities Compute(const Problem& p) {
  QuantityOptions o;
  o.S = Interval(1.0);
  o.s = Exact(2, 5);
  o.ehat = o.qhat = Exact(1, 20);
  o.tol = 1e-3;
  o.budget_seconds = 20.0;
  const Quantities q = ComputeQuantities(p, o);
  std::printf("Sstar [%.10g, %.10g] (%s), Lhat [%.10g, %.10g]\n", q.Sstar.enclosure.lower(),
              q.Sstar.enclosure.upper(), q.Sstar.stop.c_str(), q.Lhat.enclosure.lower(),
              q.Lhat.enclosure.upper());
  for (const std::string& s : q.problems) std::printf("  problem: %s\n", s.c_str());
  return q;
}

/// The largest root beyond `lo` of g(x) = x^2 - depth exp(-((x - c) / w)^2) - level, where g
/// increases on [lo, hi] (long double bisection: an independent reference of S*).
long double Root(long double depth, long double c, long double w, long double level, long double lo, long double hi) {
  const auto g = [&](long double x) { return x * x - depth * std::exp(-((x - c) / w) * ((x - c) / w)) - level; };
  for (int it = 0; it < 200; ++it) {
    const long double mid = 0.5L * (lo + hi);
    (g(mid) <= 0 ? lo : hi) = mid;
  }
  return lo;
}

// The issue's example: {L <= 1} = [-1, 1] plus a narrow well around x = 3 that reaches 3.0024.
TEST(SstarSublevelTest, FarWellOfTheIssueIsInsideTheEnclosure) {
  const auto p = Make("x^2 - 8.5*exp(-((x - 3)/0.01)^2)", 1);
  const Quantities q = Compute(*p);
  ASSERT_TRUE(q.Lhat.ok());
  // Lhat = 1 - 8.5 exp(-40000) (at x = +-1); S* lies between the roots at Lhat's two ends.
  const double s_lo = static_cast<double>(Root(8.5L, 3, 0.01L, q.Lhat.enclosure.lower(), 3, 3.1L));
  const double s_hi = static_cast<double>(Root(8.5L, 3, 0.01L, q.Lhat.enclosure.upper(), 3, 3.1L));
  EXPECT_NEAR(s_hi, 3.0024, 1e-4);
  ASSERT_TRUE(q.Sstar.ok()) << "the far well is found and enclosed";
  EXPECT_LE(q.Sstar.enclosure.lower(), s_lo);
  EXPECT_GE(q.Sstar.enclosure.upper(), s_hi);
  EXPECT_LT(q.Sstar.enclosure.upper(), s_hi * (1 + 2e-3));
  // Lhatstar = sup over B_Sstar of L, about 3.0024^2 - 8.5 exp(-0.058) = 9.0144 - 8.02 ... >= 8.98.
  ASSERT_TRUE(q.Lhatstar.ok());
  EXPECT_GE(q.Lhatstar.enclosure.upper(), 8.98);
}

// A well beyond the outer search radius 64 S: only the exterior proof sees it.
TEST(SstarSublevelTest, WellBeyondTheOuterSearchRadiusIsFound) {
  const auto p = Make("x^2 - 10000*exp(-(x - 100)^2)", 1);
  const Quantities q = Compute(*p);
  ASSERT_TRUE(q.Lhat.ok());
  const double s_lo = static_cast<double>(Root(10000, 100, 1, q.Lhat.enclosure.lower(), 100, 101));
  const double s_hi = static_cast<double>(Root(10000, 100, 1, q.Lhat.enclosure.upper(), 100, 101));
  EXPECT_GT(s_hi, 100.0);
  ASSERT_TRUE(q.Sstar.ok());
  EXPECT_LE(q.Sstar.enclosure.lower(), s_lo);
  EXPECT_GE(q.Sstar.enclosure.upper(), s_hi);
}

// A narrow well between the radii that the search from S samples (shells of width 0.1 at
// R = 1, 1.25, 1.5625, ...): at 1.2, just past the first refuted shell.
TEST(SstarSublevelTest, WellBetweenSampledShellsIsFound) {
  const auto p = Make("x^2 - 0.6*exp(-((x - 1.2)/0.002)^2)", 1);
  const Quantities q = Compute(*p);
  ASSERT_TRUE(q.Lhat.ok());
  const double s_lo = static_cast<double>(Root(0.6L, 1.2L, 0.002L, q.Lhat.enclosure.lower(), 1.2L, 1.21L));
  const double s_hi = static_cast<double>(Root(0.6L, 1.2L, 0.002L, q.Lhat.enclosure.upper(), 1.2L, 1.21L));
  EXPECT_GT(s_hi, 1.2);
  ASSERT_TRUE(q.Sstar.ok());
  EXPECT_LE(q.Sstar.enclosure.lower(), s_lo);
  EXPECT_GE(q.Sstar.enclosure.upper(), s_hi);
}

// The 2-D version: a small disc of {L <= 1} around (3, 0); its farthest point lies on the x axis
// (L depends on |x| and |x - c| only), so S* is the 1-D root.
TEST(SstarSublevelTest, FarDiscIn2dIsInsideTheEnclosure) {
  const auto p = Make("x^2 + y^2 - 8.5*exp(-((x - 3)^2 + y^2)/0.0001)", 2);
  const Quantities q = Compute(*p);
  ASSERT_TRUE(q.Lhat.ok());
  const double s_hi = static_cast<double>(Root(8.5L, 3, 0.01L, q.Lhat.enclosure.upper(), 3, 3.1L));
  const double s_lo = static_cast<double>(Root(8.5L, 3, 0.01L, q.Lhat.enclosure.lower(), 3, 3.1L));
  if (q.Sstar.ok()) {
    EXPECT_LE(q.Sstar.enclosure.lower(), s_lo);
    EXPECT_GE(q.Sstar.enclosure.upper(), s_hi);
  } else {
    EXPECT_FALSE(q.problems.empty());
  }
  EXPECT_FALSE(q.Sstar.ok() && q.Sstar.enclosure.upper() < 3.0);
}

// L = x^2 exp(-(x/80)^2) is not proper: {L <= 1} is unbounded (L < 1 for |x| > 290), S* = infinity,
// and no finite Sstar may be printed.
TEST(SstarSublevelTest, UnboundedSublevelSetIsNeverEnclosed) {
  const auto p = Make("x^2*exp(-(x/80)^2)", 1);
  const Quantities q = Compute(*p);
  ASSERT_TRUE(q.Lhat.ok());
  EXPECT_FALSE(q.Sstar.ok()) << "[" << q.Sstar.enclosure.lower() << ", " << q.Sstar.enclosure.upper() << "]";
  bool named = false;
  for (const std::string& s : q.problems) named = named || s.rfind("Sstar", 0) == 0;
  EXPECT_TRUE(named);
}

// A proper L whose natural interval extension is unbounded below on half-lines (the cross term
// 2 x y): the exterior is not proven, so Sstar is INCONCLUSIVE with the reason, not certified.
TEST(SstarSublevelTest, UnprovenExteriorIsInconclusiveWithItsReason) {
  const auto p = Make("(x - y)^2 + 2*x*y", 2);
  const Quantities q = Compute(*p);
  ASSERT_TRUE(q.Lhat.ok());
  EXPECT_FALSE(q.Sstar.ok());
  bool named = false;
  for (const std::string& s : q.problems) named = named || s.find("not proven on |x| >=") != std::string::npos;
  EXPECT_TRUE(named);
}

// The same L written so that intervals see it: Sstar = 1 exactly, enclosed.
TEST(SstarSublevelTest, ProvenExteriorGivesTheExactRadius) {
  const auto p = Make("x^2 + y^2", 2);
  const Quantities q = Compute(*p);
  ASSERT_TRUE(q.Sstar.ok());
  EXPECT_LE(q.Sstar.enclosure.lower(), 1.0);
  EXPECT_GE(q.Sstar.enclosure.upper(), 1.0);
  EXPECT_LT(q.Sstar.enclosure.upper(), 1.0 + 2e-3);
}

// The certificate does not need S* (docs/theory.md 2.3.2): with the exterior unproven, it stands on
// Sreach, the first proven shell, which for this connected sublevel set {x^2 + y^2 <= 1} is 1 up to
// the tolerance; Sstar is then informational and never decides the verdict. On the Sstar-only
// construction this problem (like every quadratic CLF with a cross term) was INCONCLUSIVE.
TEST(SstarSublevelTest, UnprovenExteriorCertifiesOnTheReachableRadius) {
  const auto p = Make("(x - y)^2 + 2*x*y", 2);
  const Quantities q = Compute(*p);
  ASSERT_FALSE(q.Sstar.ok());
  EXPECT_TRUE(q.Sstar.informational);
  ASSERT_TRUE(q.Sreach.ok());
  EXPECT_FALSE(q.Sreach.informational);
  EXPECT_GE(q.Sreach.enclosure.lower(), 1.0);
  EXPECT_LT(q.Sreach.enclosure.upper(), 1.0 + 2e-3);
  EXPECT_EQ(q.Rstar, q.Sreach.enclosure.upper());
  // The shell property, by independent double sampling: L > Lhat.hi on R <= |x| <= R + shell.
  for (int k = 0; k < 720; ++k) {
    const double r = q.Rstar + q.shell * (k % 7) / 6.0, t = k * 0.00872664625997164788;
    const double x = r * std::cos(t), y = r * std::sin(t);
    EXPECT_GT((x - y) * (x - y) + 2 * x * y, q.Lhat.enclosure.upper() * (1 - 1e-12));
  }
  ASSERT_TRUE(q.Lhatstar.ok());
  EXPECT_GE(q.Lhatstar.enclosure.upper(), q.Rstar * q.Rstar * (1 - 1e-12));  // sup over B_Rstar of |x|^2
  CertifyOptions co;
  co.method = "obc";
  co.S = Interval(1.0);
  co.s = Exact(2, 5);
  co.max_boxes = 200000;
  co.budget_seconds = std::numeric_limits<double>::infinity();
  const CertifyResult r = Certify(*p, co);
  EXPECT_EQ(r.certificate.verdict, Verdict::kCertified) << r.certificate.reason;
  EXPECT_TRUE(r.quantities.Sstar.informational);
}

// When Sstar is enclosed the certificate uses it (the paper's construction) and Sreach is
// informational.
TEST(SstarSublevelTest, EnclosedSstarIsTheRadiusOfTheCertificate) {
  const auto p = Make("x^2 + y^2", 2);
  const Quantities q = Compute(*p);
  ASSERT_TRUE(q.Sstar.ok());
  EXPECT_FALSE(q.Sstar.informational);
  EXPECT_TRUE(q.Sreach.informational);
  EXPECT_EQ(q.Rstar, q.Sstar.enclosure.upper());
}

}  // namespace
}  // namespace fbv::bounds

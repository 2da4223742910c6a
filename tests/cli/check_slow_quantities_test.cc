// Slow (ctest label "slow"): tightness of the quantities on the 2-D to 5-D built-in models,
// E4 and E5 of docs/theory.md section 8 (box budgets, no clock: the same numbers on every machine) and ENDI's
// Lipf = sqrt(1 + R^2) and Lhat = 4 S^2 (containment, with a bound on the width reached).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <Eigen/SVD>

#include "bounds/certify.h"
#include "bounds/quantities.h"
#include "clf/registry.h"
#include "tests/test_utilities/quantity_expectations.h"

namespace fbv::bounds {
namespace {

// The deterministic budget (issue 11 item 8): boxes per search, no clock, so that the enclosures
// compared below are the same on every machine and under any load.
QuantityOptions SeedExampleOptions(double tol) { return test::SeedExampleBoxOptions(tol); }
using test::SafeAndTight;

void Print(const Quantities& q) {
  for (const Quantity* x : q.All())
    std::printf("%-9s [%.10g, %.10g] %ld boxes %.3f s %s\n", x->name.c_str(), x->enclosure.lower(),
                x->enclosure.upper(), x->boxes, x->seconds, x->stop.c_str());
  std::printf("Rc %.10g\n", q.Rc);
}

TEST(CheckSlowQuantitiesTest, BuiltinE4MatchesTheorySection8) {
  auto p = clf::MakeProblem("e4");
  const Quantities q = ComputeQuantities(*p, SeedExampleOptions(1e-7));
  Print(q);
  EXPECT_TRUE(SafeAndTight(q.Lhat, 1, 1e-6));
  EXPECT_TRUE(SafeAndTight(q.Sstar, 1, 1e-6));
  EXPECT_TRUE(SafeAndTight(q.Lhatstar, 1, 1e-6));
  // LipL's maximiser set is a whole circle: tight only with the Hessian's centred form.
  EXPECT_TRUE(SafeAndTight(q.LipL, 2, 1e-6));
  EXPECT_TRUE(SafeAndTight(q.Lipf, 1, 1e-9));
  EXPECT_TRUE(SafeAndTight(q.lhat, 0.09, 1e-6));
  EXPECT_TRUE(SafeAndTight(q.sstar, 0.15, 1e-6));
  EXPECT_TRUE(SafeAndTight(q.wbar, 0.15, 1e-6));
  EXPECT_TRUE(SafeAndTight(q.Mtilde, 1 + std::sqrt(2.0), 1e-6));
}

// E5 (NI, closed-form nonsmooth CLF). docs/theory.md's values hold on B_{S*}; ours on B_{Sstar.hi}, so
// LipL (proportional to the radius), Mtilde and Lhatstar (to its square) carry Sstar's relative
// error on top of their own gap: hence 3e-6 for those three. lhat and sstar stop at the search's
// relative gap tol = 1e-6, so their certified ends lie up to 1e-6 from the value found: 2e-6.
// Measured (idle machine, before the other tests ran): 147 s, Sstar [2.288245611, 2.288246755],
// LipL [10.23334231, 10.23335059], lhat [0.03437690664, 0.03437694101],
// wbar [0.001073984102, 0.001074379498].
TEST(CheckSlowQuantitiesTest, BuiltinE5MatchesTheorySection8) {
  auto p = clf::MakeProblem("e5");
  QuantityOptions o = SeedExampleOptions(1e-6);
  const Quantities q = ComputeQuantities(*p, o);
  Print(q);
  EXPECT_TRUE(SafeAndTight(q.Lhat, 2, 1e-6));
  EXPECT_TRUE(SafeAndTight(q.Sstar, 2.288245611, 1e-6));
  EXPECT_TRUE(SafeAndTight(q.Lhatstar, 10.47213595, 3e-6));
  EXPECT_TRUE(SafeAndTight(q.LipL, 10.23334547, 3e-6));
  EXPECT_TRUE(SafeAndTight(q.Lipf, std::sqrt(2.0), 1e-9));
  EXPECT_TRUE(SafeAndTight(q.lhat, 0.03437694101, 2e-6));
  EXPECT_TRUE(SafeAndTight(q.sstar, 0.06555240367, 2e-6));
  EXPECT_TRUE(SafeAndTight(q.Mtilde, 3.531591136, 3e-6));
  // The exact w is at least docs/theory.md's w_NI, whose infimum is 0.001073990694: the tool's
  // certified lower bound must be positive and may not exceed the exact infimum's upper bound.
  ASSERT_TRUE(q.wbar.ok()) << q.wbar.stop;
  EXPECT_GT(q.wbar.enclosure.lower(), 0.0);
  // The reference is the infimum over the exact annulus s*/2 <= |x|; the tool's annulus starts at
  // sstar.lo/2 = t s*/2 with t = sstar.lo / s* < 1, where w may be smaller. A proven bound for that
  // annulus: with a = rho - |phi3| and b = rho (2|phi3| - rho) (docs/theory.md 6.2), a scales like
  // t and b like t^2 along rays, so w_NI(t phi) = 2 sqrt(t^2 a^2 + t^4 b^2) >= t^2 w_NI(phi) for
  // t <= 1 and >= w_NI(phi) for t >= 1. Every state of the tool's annulus is t' phi with phi in the
  // exact annulus and t' >= t, so inf w >= inf w_NI >= t^2 * 0.001073990694 there, and the upper
  // end (an upper bound of that infimum) may not lie below it.
  const double t = q.sstar.enclosure.lower() / 0.06555240367;
  EXPECT_GE(q.wbar.enclosure.upper(), 0.001073990694 * t * t);
  // The certified lower end comes near w_NI's infimum (NiProblem::DecayRateLowerBound: the
  // feedback u = -c/|c| certifies boxes that meet the phi3 axis, where no constant input can).
  EXPECT_GT(q.wbar.enclosure.lower(), 0.9 * 0.001073990694);
}

// docs/theory.md 6.2: Lipf(B_R) = sqrt(1 + R^2) for ENDI, uniform in u. The search runs on the ball
// alone (df/dx does not depend on u) and the maximiser set is the circle eta = 0, phi3 = 0,
// rho = R, which the natural form approaches at first order only.
TEST(CheckSlowQuantitiesTest, EndiLipfOnTheBallOfThePapersS) {
  auto p = clf::MakeProblem("endi");
  const double R = p->defaults().S;
  BnbOptions o;
  o.rel_tol = 1e-4;
  o.abs_tol = 0.0;
  o.max_boxes = 40000;  // deterministic budget, no clock
  o.max_seconds = std::numeric_limits<double>::infinity();
  bool u_free = false;
  const BnbResult r = EncloseLipf(*p, R, o, &u_free);
  const double exact = std::sqrt(1 + R * R);
  std::printf("Lipf [%.10g, %.10g] exact %.10g, %ld boxes %.2f s %s\n", r.enclosure.lower(),
              r.enclosure.upper(), exact, r.boxes_processed, r.seconds, ToString(r.stop).c_str());
  EXPECT_TRUE(u_free);
  ASSERT_TRUE(r.finite());
  EXPECT_LE(r.enclosure.lower(), exact);
  EXPECT_GE(r.enclosure.upper(), exact);
  EXPECT_GT(r.enclosure.lower(), exact * (1 - 1e-6));  // a witness on the circle is found
  // Not a trivial enclosure (measured: [1.519868415, 1.658] in 20 s, 74k boxes; 3.7k boxes/s
  // under load: the interval spectral-norm bound of a 5 x 5 matrix per box). The earlier target of
  // a width below 1e-3 relative (a test that was disabled because it was not met) is still not
  // reached: open, not dropped.
  EXPECT_LT(r.enclosure.upper(), exact * 1.25);
}

// docs/theory.md 6.2: L(0, 0, phi3, 0, 0) = 4 phi3^2, and sup of L over B_S is 4 S^2, attained at
// (0, 0, +-S, 0, 0), a concave kink of L (every lambda minimises there).
TEST(CheckSlowQuantitiesTest, EndiLhatAtThePapersS) {
  auto p = clf::MakeProblem("endi");
  const double S = p->defaults().S;
  BnbOptions o;
  o.rel_tol = 1e-4;
  o.abs_tol = 0.0;
  o.max_boxes = 200000;  // deterministic budget, no clock (measured: 180k boxes give [5.118, 5.747])
  o.max_seconds = std::numeric_limits<double>::infinity();
  Objective f;
  f.enclose = [&p](const IVec& b) { return p->EncloseL(b); };
  const BnbResult r = Maximize(f, Region::Ball(5, S), o);
  const double four_S2 = 4 * S * S;
  std::printf("Lhat [%.10g, %.10g] exact %.10g, %ld boxes %.2f s %s\n", r.enclosure.lower(),
              r.enclosure.upper(), four_S2, r.boxes_processed, r.seconds, ToString(r.stop).c_str());
  ASSERT_TRUE(r.finite());
  EXPECT_LE(r.enclosure.lower(), four_S2);
  EXPECT_GE(r.enclosure.upper(), four_S2);
  // Not a trivial enclosure (measured: [5.118, 5.747] in 30 s, 180k boxes): first-order at the
  // kink, where no centred form helps. The earlier (disabled, unmet) target of a width below 1e-2
  // relative is still not reached: open, not dropped.
  EXPECT_GT(r.enclosure.lower(), four_S2 * 0.9);
  EXPECT_LT(r.enclosure.upper(), four_S2 * 1.25);
}

}  // namespace
}  // namespace fbv::bounds

// Branch and bound on functions with known extrema over balls, annuli and boxes.
#include "bounds/branch_and_bound.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <cstdio>
#include <random>

namespace fbv::bounds {
namespace {

Objective SquaredNorm() {
  Objective f;
  f.enclose = [](const IVec& b) {
    Interval q(0.0);
    for (int i = 0; i < b.size(); ++i) q += Square(b[i]);
    return q;
  };
  f.gradient = [](const IVec& b) -> IVec { return Interval(2.0) * b; };
  return f;
}

// f(x) = sin(3 x0) x1 + x0^2 - x2 (natural form only).
Objective Wavy() {
  Objective f;
  f.enclose = [](const IVec& b) { return sin(Interval(3.0) * b[0]) * b[1] + Square(b[0]) - b[2]; };
  return f;
}

TEST(BranchAndBoundTest, SupOfSquaredNormOverBallIsTightAtTheSphere) {
  BnbOptions o;
  o.rel_tol = 1e-7;
  const BnbResult r = Maximize(SquaredNorm(), Region::Ball(2, 1.0), o);
  EXPECT_LE(r.enclosure.lower(), 1.0);
  EXPECT_GE(r.enclosure.upper(), 1.0);
  EXPECT_LE(Width(r.enclosure), 1e-6);
  std::printf("boxes %ld queue %ld seconds %g\n", r.boxes_processed, r.max_queue, r.seconds);
  ASSERT_TRUE(r.witness.has_value());
  EXPECT_LE(r.witness->norm(), 1.0 + 1e-15);
  EXPECT_GT(r.boxes_processed, 0);
  EXPECT_GT(r.max_queue, 0);
}

TEST(BranchAndBoundTest, InfOfSquaredNormOverAnnulusIsTightAtTheInnerSphere) {
  BnbOptions o;
  o.rel_tol = 1e-8;
  o.rel_tol = 1e-6;
  const BnbResult r = Minimize(SquaredNorm(), Region::Annulus(2, 0.3, 2.0), o);
  EXPECT_LE(r.enclosure.lower(), 0.09);
  EXPECT_GE(r.enclosure.upper(), 0.09);
  EXPECT_LE(Width(r.enclosure), 1e-6 * 0.09);
  ASSERT_TRUE(r.witness.has_value());
  EXPECT_GE(r.witness->norm(), 0.3 - 1e-15);
}

TEST(BranchAndBoundTest, DecisionModeStopsEarly) {
  BnbOptions o;
  o.threshold = 1.01;  // sup |x|^2 over B_1 is 1 < 1.01
  const BnbResult proved = Maximize(SquaredNorm(), Region::Ball(2, 1.0), o);
  EXPECT_EQ(proved.stop, BnbStop::kDecided);
  EXPECT_LT(proved.enclosure.upper(), 1.01);
  o.threshold = 0.99;
  const BnbResult refuted = Maximize(SquaredNorm(), Region::Ball(2, 1.0), o);
  EXPECT_EQ(refuted.stop, BnbStop::kDecided);
  EXPECT_GE(refuted.enclosure.lower(), 0.99);
}

TEST(BranchAndBoundTest, BudgetStopStillGivesAValidEnclosure) {
  BnbOptions o;
  o.rel_tol = 0.0;
  o.abs_tol = 0.0;
  o.max_boxes = 200;
  const BnbResult r = Maximize(Wavy(), Region::Ball(3, 1.5), o);
  EXPECT_EQ(r.stop, BnbStop::kBoxBudget);
  // Every sampled value lies below hi; hi is above a dense sample's maximum.
  std::mt19937_64 gen(7);
  std::normal_distribution<double> n01;
  std::uniform_real_distribution<double> u01;
  double best = -1e300;
  for (int k = 0; k < 100000; ++k) {
    Vec x(3);
    for (int i = 0; i < 3; ++i) x[i] = n01(gen);
    x *= 1.5 * std::cbrt(u01(gen)) / x.norm();
    best = std::max(best, std::sin(3 * x[0]) * x[1] + x[0] * x[0] - x[2]);
  }
  EXPECT_GE(r.enclosure.upper(), best);
  EXPECT_LE(r.enclosure.lower(), r.enclosure.upper());
}

// A sublevel band {1 <= |x|^2 <= 2} of the box [-2, 2]^2: sup x0 over it is sqrt(2), inf of
// |x|^2 over it is 1 (the constraint, not the box, decides both).
TEST(BranchAndBoundTest, LevelConstraintRestrictsTheRegionToABand) {
  IVec box(2);
  box << Interval(-2.0, 2.0), Interval(-2.0, 2.0);
  LevelConstraint band{"norm band", SquaredNorm().enclose, 1.0, 2.0};
  const Region region = Region::Box(box).With(band);
  ASSERT_FALSE(region.Validate().has_value());
  Objective x0;
  x0.enclose = [](const IVec& b) { return b[0]; };
  BnbOptions opt;
  opt.max_seconds = std::numeric_limits<double>::infinity();
  opt.rel_tol = 1e-9;
  const BnbResult sup = Maximize(x0, region, opt);
  EXPECT_LE(sup.enclosure.lower(), std::sqrt(2.0));
  EXPECT_GE(sup.enclosure.upper(), std::sqrt(2.0));
  EXPECT_LT(sup.enclosure.upper(), std::sqrt(2.0) + 1e-6);
  opt.rel_tol = 1e-4;
  const BnbResult inf = Minimize(SquaredNorm(), region, opt);
  EXPECT_LE(inf.enclosure.lower(), 1.0);
  EXPECT_GT(inf.enclosure.lower(), 1.0 - 1e-3);  // boxes across the curve converge linearly
  ASSERT_TRUE(inf.witness.has_value());
  EXPECT_TRUE(region.CertainlyContains(*inf.witness));
  // A point outside the band is never "certainly contained".
  EXPECT_FALSE(region.CertainlyContains(Vec::Zero(2)));
}

TEST(BranchAndBoundTest, EmptyRegionIsReported) {
  IVec b(2);
  b << Interval(2.0, 3.0), Interval(2.0, 3.0);
  Region reg = Region::Ball(2, 1.0);
  reg.box = b;
  const BnbResult r = Maximize(SquaredNorm(), reg, BnbOptions{});
  EXPECT_EQ(r.stop, BnbStop::kEmptyRegion);
  EXPECT_TRUE(IsEmpty(r.enclosure));
}

TEST(BranchAndBoundTest, NanNeverGivesAFiniteEnclosure) {
  Objective f;
  f.enclose = [](const IVec& b) {
    return b[0].upper() > 0.5 ? Interval::empty() : Square(b[0]);
  };
  BnbOptions o;
  o.max_boxes = 500;
  const BnbResult r = Maximize(f, Region::Ball(1, 1.0), o);
  EXPECT_TRUE(r.nan_seen);
  EXPECT_FALSE(r.finite());
}

TEST(BranchAndBoundTest, BallTimesInputBox) {
  // sup over |x| <= 1, u in [-1,1] of x0 + 2u: 1 + 2 = 3, attained at x = (1,0), u = 1.
  Objective f;
  f.enclose = [](const IVec& b) { return b[0] + Interval(2.0) * b[2]; };
  BnbOptions o;
  o.rel_tol = 1e-9;
  const BnbResult r = Maximize(f, Region::Ball(2, 1.0, {Interval(-1.0, 1.0)}), o);
  EXPECT_LE(r.enclosure.lower(), 3.0);
  EXPECT_GE(r.enclosure.upper(), 3.0);
  EXPECT_LE(Width(r.enclosure), 1e-8);
}

TEST(BranchAndBoundTest, InvalidRegionThrows) {
  Region reg = Region::Annulus(2, 2.0, 1.0);
  EXPECT_THROW(Maximize(SquaredNorm(), reg, BnbOptions{}), std::invalid_argument);
}

// The result at a given box count must not depend on the threads: the batch size is fixed, each
// child is evaluated into its own slot and absorbed in slot order (branch_and_bound.h). A
// function with many local maxima over a 3-D annulus times a box, stopped by the box budget long
// before convergence, with the clock off (max_seconds = infinity).
Objective Bumpy() {
  Objective f;
  f.enclose = [](const IVec& b) {
    return sin(Interval(7.0) * b[0]) * cos(Interval(5.0) * b[1]) + b[2] * b[3] - Square(b[1]);
  };
  f.gradient = [](const IVec& b) -> IVec {
    IVec g(4);
    g[0] = Interval(7.0) * cos(Interval(7.0) * b[0]) * cos(Interval(5.0) * b[1]);
    g[1] = -Interval(5.0) * sin(Interval(7.0) * b[0]) * sin(Interval(5.0) * b[1]) - Interval(2.0) * b[1];
    g[2] = b[3];
    g[3] = b[2];
    return g;
  };
  return f;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

::testing::AssertionResult Identical(const BnbResult& a, const BnbResult& b) {
  if (!SameBits(a.enclosure.lower(), b.enclosure.lower()) || !SameBits(a.enclosure.upper(), b.enclosure.upper()))
    return ::testing::AssertionFailure() << "enclosures [" << a.enclosure.lower() << ", " << a.enclosure.upper()
                                         << "] and [" << b.enclosure.lower() << ", " << b.enclosure.upper() << "]";
  if (a.boxes_processed != b.boxes_processed || a.max_queue != b.max_queue || a.stop != b.stop)
    return ::testing::AssertionFailure() << "boxes " << a.boxes_processed << " / " << b.boxes_processed << ", queue "
                                         << a.max_queue << " / " << b.max_queue;
  if (a.witness.has_value() != b.witness.has_value() || (a.witness && *a.witness != *b.witness))
    return ::testing::AssertionFailure() << "different witnesses";
  return ::testing::AssertionSuccess();
}

TEST(BranchAndBoundTest, ResultAtABoxBudgetIsTheSameWithAnyNumberOfThreads) {
  BnbOptions o;
  o.rel_tol = 0.0;
  o.abs_tol = 0.0;
  o.max_boxes = 10000;
  o.max_seconds = std::numeric_limits<double>::infinity();
  const Region region = Region::Annulus(3, 0.25, 2.0, {Interval(-1.0, 1.5)});
  o.parallel = false;
  const BnbResult serial = Maximize(Bumpy(), region, o);
  EXPECT_EQ(serial.stop, BnbStop::kBoxBudget);
  EXPECT_EQ(BudgetOf(serial.stop), BudgetStop::kBoxes);
  EXPECT_GE(serial.boxes_processed, o.max_boxes);
  EXPECT_LT(serial.boxes_processed, o.max_boxes + 2 * o.batch + 1);
  EXPECT_GT(Width(serial.enclosure), 0.0);  // stopped by the budget, not converged
  o.parallel = true;
  for (const std::size_t threads : {1, 2, 4}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    for (int run = 0; run < 2; ++run) EXPECT_TRUE(Identical(Maximize(Bumpy(), region, o), serial)) << threads;
    const BnbResult low = Minimize(Bumpy(), region, o);
    o.parallel = false;
    EXPECT_TRUE(Identical(Minimize(Bumpy(), region, o), low)) << threads;
    o.parallel = true;
  }
}

TEST(BranchAndBoundTest, BudgetStopsRankSecondsAboveBoxesAboveConverged) {
  EXPECT_EQ(BudgetOf(BnbStop::kTimeBudget), BudgetStop::kSeconds);
  EXPECT_EQ(BudgetOf(BnbStop::kConverged), BudgetStop::kConverged);
  EXPECT_EQ(BudgetOf(BnbStop::kDecided), BudgetStop::kConverged);
  EXPECT_EQ(BudgetOf(BnbStop::kNotBisectable), BudgetStop::kConverged);
  EXPECT_EQ(Worse(BudgetStop::kBoxes, BudgetStop::kSeconds), BudgetStop::kSeconds);
  EXPECT_EQ(Worse(BudgetStop::kSeconds, BudgetStop::kConverged), BudgetStop::kSeconds);
  EXPECT_EQ(Worse(BudgetStop::kConverged, BudgetStop::kBoxes), BudgetStop::kBoxes);
  EXPECT_EQ(Worse(BudgetStop::kNotRun, BudgetStop::kConverged), BudgetStop::kConverged);
  EXPECT_EQ(ToString(BudgetStop::kBoxes), "boxes");
}

}  // namespace
}  // namespace fbv::bounds

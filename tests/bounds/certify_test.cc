// The verdict pipeline on small problems: certified where the construction holds, refuted with a
// re-checked counterexample on a planted decay violation, never certified on NaN.
#include "bounds/certify.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "tests/bounds/test_problems.h"

namespace fbv::bounds {
namespace {

constexpr double kNoClock = std::numeric_limits<double>::infinity();

/// docs/theory.md section 8 under the deterministic budget (boxes per search, no clock), so that
/// the numbers compared below are the same on every machine and under any load.
CertifyOptions Seed(const std::string& method) {
  CertifyOptions o;
  o.method = method;
  o.S = Interval(1.0);
  o.s = Exact(2, 5);
  o.ehat = Exact(1, 20);
  o.qhat = Exact(1, 20);
  o.tol = 1e-4;
  o.max_boxes = 20000;
  o.budget_seconds = kNoClock;
  return o;
}

TEST(CertifyTest, E1ObcIsCertifiedWithConsistentBounds) {
  auto p = test::MakeScalarLinear(0.0, "e1");
  const CertifyResult r = Certify(*p, Seed("obc"));
  ASSERT_EQ(r.certificate.verdict, Verdict::kCertified) << r.certificate.reason;
  EXPECT_EQ(r.delta_source, "largest admissible");
  // Every certified inequality has a non-negative margin.
  for (const Finding& f : r.certificate.findings) EXPECT_GE(f.margin.lower(), 0.0) << f.check;
  EXPECT_GT(r.ebar.lower(), 0.0);
  EXPECT_LE(r.ebar.upper(), 0.05);
  EXPECT_GT(r.qbar.lower(), 0.0);
  ASSERT_TRUE(r.euler_decay.has_value());
  EXPECT_GT(r.euler_decay->enclosure.lower(), r.quantities.wbar.enclosure.lower() / 2);
}

TEST(CertifyTest, E3InfcVerdictIsNotRefuted) {
  auto p = test::MakeE3();
  const CertifyResult r = Certify(*p, Seed("infc"));
  EXPECT_NE(r.certificate.verdict, Verdict::kRefuted);
  // docs/theory.md section 8: the InfC offset alpha^2 LipL^2 / 2 = 0.005 <= lhat / 8 holds in E3.
  EXPECT_GT(r.table().Find("alpha_offset")->provable->lower(), 0.1);
}

TEST(CertifyTest, DiaIsNeverCertifiedUnderTheSeedConstruction) {
  auto p = test::MakeScalarLinear(0.0, "e1");
  const CertifyResult r = Certify(*p, Seed("dia"));
  EXPECT_EQ(r.certificate.verdict, Verdict::kInconclusive);
  EXPECT_EQ(r.certificate.reason, "dia-seed-infeasible");
}

TEST(CertifyTest, PlantedViolationIsRefutedAndNeverCertified) {
  auto p = test::MakePlantedViolation();
  for (const char* m : {"obc", "dia", "infc"}) {
    const CertifyResult r = Certify(*p, Seed(m));
    EXPECT_EQ(r.certificate.verdict, Verdict::kRefuted) << m << ": " << r.certificate.reason;
    ASSERT_TRUE(r.counterexample.has_value());
    // Re-check independently: at x, both inputs u = -1 and u = +1 increase L = x^2.
    const double x = r.counterexample->x[0];
    const double b = 2.0 * std::max(0.0, 1.0 - 16.0 * (x - 0.5) * (x - 0.5));
    EXPECT_GT(2 * x * (-1.0 + b), 0.0);
    EXPECT_GT(2 * x * (1.0 + b), 0.0);
  }
}

TEST(CertifyTest, NanEnclosuresNeverCertify) {
  auto p = test::MakeScalarLinear(0.0, "nan");
  p->Li_ = [](const IVec& x) { return x[0].upper() > 0.7 ? Interval::empty() : Square(x[0]); };
  const CertifyResult r = Certify(*p, Seed("obc"));
  EXPECT_NE(r.certificate.verdict, Verdict::kCertified);
}

TEST(CertifyTest, InvalidOptionsThrow) {
  auto p = test::MakeE3();
  CertifyOptions o = Seed("mpc");
  EXPECT_THROW(Certify(*p, o), std::invalid_argument);
  o = Seed("obc");
  o.s = Interval(2.0);
  EXPECT_THROW(Certify(*p, o), std::invalid_argument);
}

TEST(CertifyTest, FindSOnE1FindsACertifiedRadius) {
  auto p = test::MakeScalarLinear(0.0, "e1");
  const FindSResult r = FindS(*p, Seed("obc"), kNoClock, 6);
  ASSERT_TRUE(r.S_max.has_value()) << r.reason;
  EXPECT_GE(*r.S_max, 1.0);
  ASSERT_TRUE(r.at_S_max.has_value());
  EXPECT_EQ(r.at_S_max->certificate.verdict, Verdict::kCertified);
}

// E2 (x' = x/2 + u, U = [-1, 1], L = x^2): w = 2|x| - x^2 > 0 only for |x| < 2, and the decay
// annulus reaches Rc = Sstar + ehat + qhat = S + 0.1, so S_max is just below 1.9. Trials above it
// are REFUTED (re-checked counterexample), trials below CERTIFIED.
TEST(CertifyTest, FindSOnE2BracketsTheDecayBoundary) {
  auto p = test::MakeScalarLinear(0.5, "e2");
  const FindSResult r = FindS(*p, Seed("obc"), kNoClock, 12);
  ASSERT_TRUE(r.S_max.has_value()) << r.reason;
  EXPECT_GT(*r.S_max, 1.85);
  EXPECT_LE(*r.S_max, 1.9);
  ASSERT_TRUE(r.at_S_max.has_value());
  EXPECT_EQ(r.at_S_max->certificate.verdict, Verdict::kCertified);
  const Quantity& wbar = r.at_S_max->quantities.wbar;
  ASSERT_TRUE(wbar.ok());
  EXPECT_GT(wbar.enclosure.lower(), 0.0);
  EXPECT_LT(Width(wbar.enclosure), 0.1 * wbar.enclosure.upper());  // the 10 % gap
  bool refuted_above = false;
  for (const FindSTrial& t : r.trials) {
    if (t.S > 1.9 + 1e-9) {
      EXPECT_EQ(t.verdict, Verdict::kRefuted) << t.S;
      refuted_above = true;
    }
  }
  EXPECT_TRUE(refuted_above);
}

// The deterministic budget (issue 11 item 8): under max_boxes without a clock, two runs and a
// serial run give the same quantities bit for bit, each says which budget stopped it, and the
// result says it is reproducible.
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void ExpectSameQuantity(const Quantity& a, const Quantity& b) {
  EXPECT_TRUE(SameBits(a.enclosure.lower(), b.enclosure.lower())) << a.name << " " << a.enclosure.lower() << " vs " << b.enclosure.lower();
  EXPECT_TRUE(SameBits(a.enclosure.upper(), b.enclosure.upper())) << a.name << " " << a.enclosure.upper() << " vs " << b.enclosure.upper();
  EXPECT_EQ(a.boxes, b.boxes) << a.name;
  EXPECT_EQ(a.stop, b.stop) << a.name;
  EXPECT_EQ(a.stopped_by, b.stopped_by) << a.name;
}

TEST(CertifyTest, BoxBudgetGivesTheSameResultOnEveryRunAndWithOneOrManyThreads) {
  auto p = test::MakeE4();
  CertifyOptions o = Seed("obc");
  o.tol = 1e-9;  // far below what 300 boxes reach: the box budget stops the searches
  o.max_boxes = 300;
  const CertifyResult first = Certify(*p, o);
  const CertifyResult second = Certify(*p, o);
  o.parallel = false;
  const CertifyResult serial = Certify(*p, o);
  EXPECT_TRUE(first.reproducible());
  bool some_box_stop = false;
  for (const CertifyResult* other : {&second, &serial}) {
    const std::vector<const Quantity*> a = first.quantities.All(), b = other->quantities.All();
    for (size_t k = 0; k < a.size(); ++k) ExpectSameQuantity(*a[k], *b[k]);
    ASSERT_EQ(first.euler_decay.has_value(), other->euler_decay.has_value());
    if (first.euler_decay) ExpectSameQuantity(*first.euler_decay, *other->euler_decay);
    EXPECT_EQ(first.certificate.verdict, other->certificate.verdict);
    EXPECT_TRUE(SameBits(first.delta.lower(), other->delta.lower()));
  }
  for (const Quantity* q : first.quantities.All()) {
    EXPECT_NE(q->stopped_by, BudgetStop::kSeconds) << q->name;
    some_box_stop |= q->stopped_by == BudgetStop::kBoxes;
    if (q->stop == "box-limit") EXPECT_EQ(q->stopped_by, BudgetStop::kBoxes) << q->name;
  }
  EXPECT_TRUE(some_box_stop);
  EXPECT_EQ(first.quantities.shat.stopped_by, BudgetStop::kConverged);
  EXPECT_TRUE(first.quantities.clock_stopped.empty());
}

TEST(CertifyTest, AClockThatEndsTheSearchesIsReportedAsNotReproducible) {
  auto p = test::MakeE4();
  CertifyOptions o = Seed("obc");
  o.max_boxes.reset();
  o.budget_seconds = 1e-6;  // the sampling passes cannot finish their counts in 0.2 us
  const CertifyResult r = Certify(*p, o);
  EXPECT_FALSE(r.reproducible());
  EXPECT_FALSE(r.quantities.clock_stopped.empty());
  EXPECT_NE(r.certificate.verdict, Verdict::kRefuted);
}

TEST(CertifyTest, AnInfiniteClockNeedsABoxBudget) {
  auto p = test::MakeE4();
  CertifyOptions o = Seed("obc");
  o.max_boxes.reset();
  EXPECT_THROW(Certify(*p, o), std::invalid_argument);
  o.max_boxes = 0;
  EXPECT_THROW(Certify(*p, o), std::invalid_argument);
}

}  // namespace
}  // namespace fbv::bounds

// The verdict pipeline on small problems: certified where the construction holds, refuted with a
// re-checked counterexample on a planted decay violation, never certified on NaN.
#include "bounds/certify.h"

#include <gtest/gtest.h>

#include "tests/bounds/test_problems.h"

namespace fbv::bounds {
namespace {

CertifyOptions Seed(const std::string& method) {
  CertifyOptions o;
  o.method = method;
  o.S = Interval(1.0);
  o.s = Exact(2, 5);
  o.ehat = Exact(1, 20);
  o.qhat = Exact(1, 20);
  o.tol = 1e-4;
  o.budget_seconds = 20.0;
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
  CertifyOptions o = Seed("obc");
  o.budget_seconds = 3.0;
  const FindSResult r = FindS(*p, o, 30.0, 6);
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
  CertifyOptions o = Seed("obc");
  o.budget_seconds = 3.0;
  const FindSResult r = FindS(*p, o, 60.0, 12);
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

}  // namespace
}  // namespace fbv::bounds

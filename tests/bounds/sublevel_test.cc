// The sublevel-band construction (docs/theory.md 10.4): closed forms on E1, containment of the
// constants on K against dense sampling, planted decay violations never certified, the pendulum
// with a quadratic CLF (the paper's construction REFUTED at unreachable states, this one
// CERTIFIED), and the methods without a band certificate.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bounds/certify.h"
#include "bounds/constructions/registry.h"
#include "bounds/constructions/sublevel/sublevel.h"
#include "tests/bounds/test_problems.h"

namespace fbv::bounds {
namespace {

using test::CallbackProblem;

CertifyOptions Options(double S, double s, double ehat, double qhat) {
  CertifyOptions o;
  o.S = Interval(S);
  o.s = Interval(s);
  o.ehat = Interval(ehat);
  o.qhat = Interval(qhat);
  o.budget_seconds = std::numeric_limits<double>::infinity();
  o.max_boxes = 200000;
  o.parallel = false;
  return o;
}

/// The pendulum of examples/pendulum.yaml: x1' = x2, x2' = -a sin x1 + u (a = 1/2), U = [-1, 1],
/// L = x1^2 + x1 x2 + x2^2.
std::unique_ptr<CallbackProblem> MakePendulum() {
  auto p = std::make_unique<CallbackProblem>();
  p->name_ = "pendulum";
  p->n_ = 2;
  p->m_ = 1;
  p->U_ = {Interval(-1.0, 1.0)};
  p->defaults_.S = 1.0;
  p->defaults_.s = 0.4;
  p->defaults_.delta = 0.1;
  p->f_ = [](const Vec& x, const Vec& u) -> Vec { return Vec{{x[1], -0.5 * std::sin(x[0]) + u[0]}}; };
  p->fi_ = [](const IVec& x, const IVec& u) -> IVec {
    IVec f(2);
    f << x[1], Interval(-0.5) * sin(x[0]) + u[0];
    return f;
  };
  p->jac_ = [](const IVec& x, const IVec&) {
    IMat J(2, 2);
    J << Interval(0.0), Interval(1.0), Interval(-0.5) * cos(x[0]), Interval(0.0);
    return J;
  };
  p->G_ = [](const Vec&) { return Mat{{0.0}, {1.0}}; };
  p->L_ = [](const Vec& x) { return x[0] * x[0] + x[0] * x[1] + x[1] * x[1]; };
  p->grad_ = [](const Vec& x) -> Vec { return Vec{{2 * x[0] + x[1], x[0] + 2 * x[1]}}; };
  p->Li_ = [](const IVec& x) { return Square(x[0] + x[1] / Interval(2.0)) + Interval(3.0) / Interval(4.0) * Square(x[1]); };
  p->gradi_ = [](const IVec& x) -> IVec {
    IVec g(2);
    g << Interval(2.0) * x[0] + x[1], x[0] + Interval(2.0) * x[1];
    return g;
  };
  return p;
}

/// x' = sin x + u, U = [-1, 1], L = x^2 (issue 12).
std::unique_ptr<CallbackProblem> MakeSin() {
  auto p = test::MakeScalarLinear(0.0, "sin");
  p->defaults_.S = 0.8;
  p->defaults_.s = 0.4;
  p->f_ = [](const Vec& x, const Vec& u) -> Vec { return Vec::Constant(1, std::sin(x[0]) + u[0]); };
  p->fi_ = [](const IVec& x, const IVec& u) -> IVec { return IVec::Constant(1, sin(x[0]) + u[0]); };
  p->jac_ = [](const IVec& x, const IVec&) {
    IMat J(1, 1);
    J(0, 0) = cos(x[0]);
    return J;
  };
  return p;
}

TEST(SublevelTest, RegisteredUnderItsId) {
  const Construction* c = FindConstruction("sublevel");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->id(), "sublevel");
}

// E1: x' = u, L = x^2, S = 1, s = 0.4: c = 1, m = c/2, K = {x^2 <= 3/2}, LipL_K = 2 sqrt(3/2),
// Lipf = 0, Mtilde = 1, ell_s = s^2 = 0.16.
TEST(SublevelTest, E1SetupClosedForms) {
  auto p = test::MakeScalarLinear(0.0, "e1");
  SublevelEngine eng(*p, Options(1.0, 0.4, 0.05, 0.05));
  const SublevelSetup& st = eng.Setup();
  ASSERT_TRUE(st.ok) << st.reason;
  EXPECT_LE(st.Lhat.enclosure.lower(), 1.0);
  EXPECT_GE(st.c, 1.0);
  EXPECT_LE(st.c, 1.0 + 1e-3);
  const double G = 2.0 * std::sqrt(st.cplus);
  EXPECT_GE(st.LipL.enclosure.upper(), G);
  EXPECT_LE(st.LipL.enclosure.upper(), G * (1.0 + 2e-3));
  EXPECT_GE(st.Mtilde.enclosure.upper(), 1.0);
  EXPECT_LE(st.Mtilde.enclosure.upper(), 1.0 + 1e-3);
  EXPECT_GE(st.Lipf.enclosure.upper(), 0.0);
  EXPECT_LE(st.Lipf.enclosure.upper(), 1e-12);
  EXPECT_LE(st.ells.enclosure.lower(), 0.16);
  EXPECT_GE(st.ells.enclosure.lower(), 0.16 * (1.0 - 2e-3));
  EXPECT_GE(st.R.enclosure.lower(), std::sqrt(st.cplus));  // the shell lies outside K
}

// E1 nominal at delta = 0.1: Reach_rho(a) = (sqrt a + rho)^2 with rho = delta, so the target
// condition (C7) is sqrt(ell) + 2 delta < s, ell < 0.04; the decrement on the band is
// min over sqrt(ell) <= |x| <= 1 of delta (2|x| - delta) = delta (2 sqrt(ell) - delta).
TEST(SublevelTest, E1NominalTrialMatchesClosedForm) {
  auto p = test::MakeScalarLinear(0.0, "e1");
  SublevelEngine eng(*p, Options(1.0, 0.4, 0.05, 0.05));
  ASSERT_TRUE(eng.Setup().ok);
  const SublevelTrial t = eng.Trial(Interval(0.1), Interval(0.0), Interval(0.0));
  ASSERT_TRUE(t.certified) << t.reason;
  EXPECT_LT(t.ell, 0.04);
  EXPECT_GT(t.ell, 0.04 * 0.8);
  const double exact_ell2 = std::pow(std::sqrt(t.ell) + 0.2, 2);
  EXPECT_GE(t.ell2.upper(), exact_ell2);  // an upper bound of the reach
  EXPECT_LT(t.ell2.upper(), 0.16);
  const double exact_gamma = 0.1 * (2.0 * std::sqrt(t.ell) - 0.1);
  ASSERT_TRUE(IsFinite(t.gamma));
  EXPECT_GT(t.gamma.lower(), 0.0);
  EXPECT_LE(t.gamma.lower(), exact_gamma);
}

// E1 nominal largest delta: (C7) needs sqrt(ell) = s - 2 delta > 0, (C3) 1 + 2 sqrt(3/2) delta
// < 3/2, (C5) holds for every ell > 0 (the deadbeat input below |x| = delta): sup = s/2 = 0.2.
TEST(SublevelTest, E1LargestNominalDeltaBelowClosedForm) {
  auto p = test::MakeScalarLinear(0.0, "e1");
  SublevelEngine eng(*p, Options(1.0, 0.4, 0.05, 0.05));
  const auto t = eng.LargestDelta(Interval(0.0), Interval(0.0), std::numeric_limits<double>::infinity());
  ASSERT_TRUE(t.has_value());
  EXPECT_TRUE(t->certified);
  EXPECT_LT(t->delta.upper(), 0.2);
  EXPECT_GT(t->delta.lower(), 0.18);
}

// E1 with measurement error: the decrement bound at the inner edge sqrt(ell) ~ 0.2 of the band
// is delta (2 (0.2 - ebar) - delta) - LipL_x 2 ebar; ebar = 0.002 is certified at delta = 0.1,
// ebar = s/2 never (the error is then as large as the target).
TEST(SublevelTest, E1MeasurementErrorTradeoff) {
  auto p = test::MakeScalarLinear(0.0, "e1");
  SublevelEngine eng(*p, Options(1.0, 0.4, 0.05, 0.05));
  ASSERT_TRUE(eng.Setup().ok);
  EXPECT_TRUE(eng.Trial(Interval(0.1), Interval(0.002), Interval(0.0)).certified);
  EXPECT_FALSE(eng.Trial(Interval(0.1), Interval(0.2), Interval(0.0)).certified);
  const auto t = eng.LargestNoise(Interval(0.1), Interval(0.05), Interval(0.05), 6);
  ASSERT_TRUE(t.has_value());
  EXPECT_TRUE(t->certified);
  EXPECT_GE(t->ebar.lower(), 0.0);
  EXPECT_LE(t->ebar.upper(), 0.05);
}

// A planted decay violation at |x - 1/2| < 1/(4 sqrt 2) (L in (0.104, 0.459)) lies in every band ell <= L <= 1
// with ell < s^2: the construction is REFUTED there, with the L value and in_band = true.
TEST(SublevelTest, PlantedViolationInBandRefuted) {
  auto p = test::MakePlantedViolation();
  CertifyOptions o = Options(1.0, 0.4, 0.05, 0.05);
  const ConstructionResult r = SublevelConstructionInstance().Run(*p, o, Evidence{});
  EXPECT_NE(r.certificate.verdict, Verdict::kCertified);
  ASSERT_EQ(r.certificate.verdict, Verdict::kRefuted) << r.certificate.reason;
  ASSERT_TRUE(r.counterexample.has_value());
  ASSERT_TRUE(r.counterexample->in_band.has_value());
  EXPECT_TRUE(*r.counterexample->in_band);
  const double x = r.counterexample->violation.x[0];
  // No decay direction exactly where the bump exceeds 1: |x - 1/2| < 1/(4 sqrt 2).
  EXPECT_LE(std::abs(x - 0.5), 0.25 / std::sqrt(2.0) + 1e-9);
  EXPECT_LE(r.counterexample->violation.L.lower(), x * x);
  EXPECT_GE(r.counterexample->violation.L.upper(), x * x);
  EXPECT_GE(r.counterexample->violation.min_dini.lower(), 0.0);
}

// A planted violation outside Omega_{c + m} (here at 3 <= |x| <= 4 for S = 0.8, s = 0.4) does not
// touch the sublevel construction, which still certifies E1's dynamics inside.
TEST(SublevelTest, ViolationOutsideTheSublevelSetIsIrrelevant) {
  auto p = test::MakeScalarLinear(0.0, "far-planted");
  const auto bump = [](const IVec& x) {
    const Interval d = x[0] - Interval(3.5);
    return Interval(4.0) * max(Interval(0.0), Interval(1.0) - Interval(4.0) * Square(d));
  };
  p->f_ = [](const Vec& x, const Vec& u) -> Vec {
    const double d = x[0] - 3.5;
    return Vec::Constant(1, u[0] + 4.0 * std::max(0.0, 1.0 - 4.0 * d * d));
  };
  p->fi_ = [bump](const IVec& x, const IVec& u) -> IVec { return IVec::Constant(1, u[0] + bump(x)); };
  p->jac_ = [](const IVec& x, const IVec&) {
    IMat J(1, 1);
    const Interval d = x[0] - Interval(3.5);
    // The bump is flat outside |d| < 1/2: its derivative -32 d inside, 0 outside.
    J(0, 0) = d.upper() < -0.5 || d.lower() > 0.5 ? Interval(0.0) : Hull(Interval(-32.0) * d, Interval(0.0));
    return J;
  };
  CertifyOptions o = Options(0.8, 0.4, 0.01, 0.01);
  o.delta = Interval(0.05);
  const ConstructionResult r = SublevelConstructionInstance().Run(*p, o, Evidence{});
  EXPECT_EQ(r.certificate.verdict, Verdict::kCertified) << r.certificate.reason;
  EXPECT_FALSE(r.counterexample.has_value());
}

// Containment: the constants on K against dense sampling of K (upper ends above every sample),
// ell_s below every sampled L on the annulus s <= |x| <= R.
TEST(SublevelTest, PendulumConstantsContainDenseSampling) {
  auto p = MakePendulum();
  SublevelEngine eng(*p, Options(1.0, 0.4, 0.05, 0.05));
  const SublevelSetup& st = eng.Setup();
  ASSERT_TRUE(st.ok) << st.reason;
  std::mt19937_64 gen(7);
  const double R = st.R.enclosure.upper();
  std::uniform_real_distribution<double> U(-R, R);
  double G = 0, M = 0, ell_min = 1e300;
  int inK = 0;
  for (int k = 0; k < 200000; ++k) {
    const Vec x{{U(gen), U(gen)}};
    if (x.norm() > R) continue;
    const double L = p->L(x);
    if (x.norm() >= 0.4) ell_min = std::min(ell_min, L);
    if (L > st.cplus) continue;
    ++inK;
    G = std::max(G, p->grad_(x).norm());
    for (double u : {-1.0, 1.0}) M = std::max(M, p->F(x, Vec::Constant(1, u)).norm());
  }
  ASSERT_GT(inK, 1000);
  EXPECT_GE(st.LipL.enclosure.upper(), G);
  EXPECT_GE(st.Mtilde.enclosure.upper(), M);
  EXPECT_LE(st.LipL.enclosure.upper(), G * 1.05);
  EXPECT_LE(st.Mtilde.enclosure.upper(), M * 1.05);
  EXPECT_GE(st.Lipf.enclosure.upper(), std::sqrt(1.0 + 0.0));  // |J| >= 1 (the x2 row)
  EXPECT_LE(st.ells.enclosure.lower(), ell_min);
}

// The pendulum with its quadratic CLF: the paper's construction needs decay on the annulus up to
// Rc >= Sstar and is not certified (REFUTED at an unreachable state or INCONCLUSIVE), while the
// sublevel construction certifies a sampling period with the band inside {L <= c + m}.
TEST(SublevelTest, PendulumPaperNotCertifiedSublevelCertified) {
  auto p = MakePendulum();
  CertifyOptions o = Options(1.2, 0.4, 0.05, 0.05);
  o.delta = Interval(0.02);
  const CertifyResult paper = Certify(*p, o);
  ASSERT_EQ(paper.certificate.verdict, Verdict::kRefuted) << paper.certificate.reason;
  ASSERT_TRUE(paper.counterexample.has_value());
  const ConstructionResult r = SublevelConstructionInstance().Run(*p, o, Evidence{});
  ASSERT_EQ(r.certificate.verdict, Verdict::kCertified) << r.certificate.reason;
  EXPECT_GT(r.ebar.lower(), 0.0);
  ASSERT_TRUE(r.region.c.has_value());
  ASSERT_TRUE(r.region.ell.has_value());
  EXPECT_LT(r.region.ell->upper(), r.region.c->lower());
  // The paper's counterexample lies outside K = {L <= c + m}: no trajectory from B_S reaches it.
  double cplus = 0.0;
  for (const Quantity& q : r.quantities)
    if (q.name == "c") cplus += q.enclosure.upper();
    else if (q.name == "m") cplus += q.enclosure.upper();
  EXPECT_GT(paper.counterexample->L.lower(), cplus);
}

// x' = sin x + u, L = x^2, S = 0.8, s = 0.4: a certified nominal delta far above the paper's.
TEST(SublevelTest, SinLargestDelta) {
  auto p = MakeSin();
  SublevelEngine eng(*p, Options(0.8, 0.4, 0.05, 0.05));
  const auto t = eng.LargestDelta(Interval(0.0), Interval(0.0), std::numeric_limits<double>::infinity());
  ASSERT_TRUE(t.has_value());
  EXPECT_GT(t->delta.lower(), 0.05);
  // (C7) alone bounds it: one period moves by delta (Mtilde + qbar) >= delta, and sqrt(ell) + 2
  // delta < s is necessary for the reach, so delta < s / 2.
  EXPECT_LT(t->delta.upper(), 0.2);
}

TEST(SublevelTest, MethodsWithoutBandCertificateAreInconclusive) {
  auto p = test::MakeScalarLinear(0.0, "e1");
  for (const char* m : {"dia", "infc"}) {
    CertifyOptions o = Options(1.0, 0.4, 0.05, 0.05);
    o.method = m;
    const ConstructionResult r = SublevelConstructionInstance().Run(*p, o, Evidence{});
    EXPECT_EQ(r.certificate.verdict, Verdict::kInconclusive) << m;
    EXPECT_FALSE(r.certificate.reason.empty());
  }
}

// An L whose enclosure is empty (NaN) never certifies.
TEST(SublevelTest, NanNeverCertifies) {
  auto p = test::MakeScalarLinear(0.0, "nan");
  p->Li_ = [](const IVec&) { return Interval::empty(); };
  CertifyOptions o = Options(1.0, 0.4, 0.05, 0.05);
  const ConstructionResult r = SublevelConstructionInstance().Run(*p, o, Evidence{});
  EXPECT_EQ(r.certificate.verdict, Verdict::kInconclusive);
}

}  // namespace
}  // namespace fbv::bounds

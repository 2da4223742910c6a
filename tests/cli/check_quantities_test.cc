// The main job's quantities on the built-in models (clf/): E1-E5 of docs/theory.md section 8, ENDI
// facts (Lipf = sqrt(1 + R^2), Lhat = 4 S^2), and >= 10^6 sampled points checked against the
// certified ends of the enclosures.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/SVD>

#include "bounds/certify.h"
#include "bounds/quantities.h"
#include "clf/registry.h"
#include "tests/test_utilities/quantity_expectations.h"

namespace fbv::bounds {
namespace {

QuantityOptions SeedExampleOptions(double tol) { return test::SeedExampleBoxOptions(tol); }

/// The deterministic budget of the ENDI tests below: boxes per search, no clock (issue 11 item 8).
constexpr long kEndiBoxes = 1500;
constexpr double kNoClock = std::numeric_limits<double>::infinity();
using test::SafeAndTight;

TEST(CheckQuantitiesTest, BuiltinE1ToE3MatchTheorySection8) {
  struct Row { const char* name; double Lhat, LipL, Lipf, lhat, sstar, wbar, Mtilde; };
  for (const Row& e : {Row{"e1", 1, 2, 0, 0.09, 0.15, 0.15, 1}, Row{"e2", 1, 2, 0.5, 0.09, 0.15, 0.144375, 1.5},
                       Row{"e3", 1, 1, 0, 0.3, 0.075, 1, 1}}) {
    SCOPED_TRACE(e.name);
    auto p = clf::MakeProblem(e.name);
    const Quantities q = ComputeQuantities(*p, SeedExampleOptions(1e-8));
    EXPECT_TRUE(SafeAndTight(q.Lhat, e.Lhat, 1e-6));
    EXPECT_TRUE(SafeAndTight(q.Sstar, 1.0, 1e-6));
    EXPECT_TRUE(SafeAndTight(q.Lhatstar, 1.0, 1e-6));
    EXPECT_TRUE(SafeAndTight(q.LipL, e.LipL, 1e-6));
    if (e.Lipf == 0) EXPECT_EQ(q.Lipf.enclosure.upper(), 0.0);
    else EXPECT_TRUE(SafeAndTight(q.Lipf, e.Lipf, 1e-6));
    EXPECT_TRUE(SafeAndTight(q.lhat, e.lhat, 1e-6));
    EXPECT_TRUE(SafeAndTight(q.sstar, e.sstar, 1e-6));
    EXPECT_TRUE(SafeAndTight(q.wbar, e.wbar, 1e-6));
    EXPECT_TRUE(SafeAndTight(q.Mtilde, e.Mtilde, 1e-6));
    EXPECT_FALSE(q.violation.has_value());
  }
}

// Random points in a ball / annulus of R^n (radius uniform, direction Gaussian).
Vec Sample(std::mt19937_64& gen, int n, double inner, double outer) {
  std::normal_distribution<double> n01;
  std::uniform_real_distribution<double> u01;
  Vec x(n);
  for (int i = 0; i < n; ++i) x[i] = n01(gen);
  return x * ((inner + (outer - inner) * u01(gen)) / x.norm());
}

// Every sampled value stays on the certified side: 10^6 points on ENDI and E5 together.
TEST(CheckQuantitiesTest, MillionSampledPointsStayInsideCertifiedEnclosures) {
  long checked = 0;
  for (const char* name : {"endi", "e5"}) {
    SCOPED_TRACE(name);
    auto p = clf::MakeProblem(name);
    QuantityOptions o;
    o.S = Interval(p->defaults().S);
    o.s = Exact(2, 5);
    o.ehat = o.qhat = Exact(1, 20);
    o.tol = 1e-3;
    o.budget_seconds = 15.0;
    const Quantities q = ComputeQuantities(*p, o);
    const int n = p->n(), m = p->m();
    std::mt19937_64 gen(12345);
    std::uniform_real_distribution<double> u01;
    const auto input = [&] {
      Vec u(m);
      for (int j = 0; j < m; ++j) u[j] = p->input_box()[j].lower() + u01(gen) * Width(p->input_box()[j]);
      return u;
    };
    const double slack = 1e-12;
    const int N = 100000;
    ASSERT_TRUE(q.Lhat.ok());
    for (int k = 0; k < N; ++k, ++checked) {
      const Vec x = Sample(gen, n, 0.0, o.S.lower());
      ASSERT_LE(p->L(x), q.Lhat.enclosure.upper() * (1 + slack)) << x.transpose();
    }
    if (q.Sstar.ok()) {
      for (int k = 0; k < N; ++k, ++checked) {
        const Vec x = Sample(gen, n, q.Sstar.enclosure.upper(), q.Sstar.enclosure.upper() + q.shell);
        ASSERT_GT(p->L(x), q.Lhat.enclosure.upper() * (1 - slack)) << x.transpose();
      }
    }
    if (q.Lhatstar.ok())
      for (int k = 0; k < N; ++k, ++checked) {
        const Vec x = Sample(gen, n, 0.0, q.Sstar.enclosure.upper());
        ASSERT_LE(p->L(x), q.Lhatstar.enclosure.upper() * (1 + slack));
      }
    if (q.LipL.ok())
      for (int k = 0; k < N; ++k, ++checked) {
        const Vec x = Sample(gen, n, 0.0, q.Rc);
        for (const Vec& g : p->EvalL(x).active_gradients)
          ASSERT_LE(g.norm(), q.LipL.enclosure.upper() * (1 + slack)) << x.transpose();
      }
    if (q.Lipf.ok() && q.Mtilde.ok())
      for (int k = 0; k < N; ++k, ++checked) {
        const Vec x = Sample(gen, n, 0.0, q.Rc), u = input();
        ASSERT_LE(p->F(x, u).norm(), q.Mtilde.enclosure.upper() * (1 + slack));
        IVec xb(n), ub(m);
        for (int i = 0; i < n; ++i) xb[i] = Interval(x[i]);
        for (int j = 0; j < m; ++j) ub[j] = Interval(u[j]);
        const IMat J = p->JacobianFx(xb, ub);
        Mat Jd(J.rows(), J.cols());
        for (int i = 0; i < J.rows(); ++i)
          for (int j = 0; j < J.cols(); ++j) Jd(i, j) = Mid(J(i, j));
        ASSERT_LE(Jd.jacobiSvd().singularValues()[0], q.Lipf.enclosure.upper() * (1 + 1e-9));
      }
    if (q.lhat.ok())
      for (int k = 0; k < N; ++k, ++checked) {
        const Vec x = Sample(gen, n, q.shat.enclosure.upper(), q.Rc);
        ASSERT_GE(p->L(x), q.lhat.enclosure.lower() * (1 - slack)) << x.transpose();
      }
    if (q.sstar.ok())
      for (int k = 0; k < N; ++k, ++checked) {
        const Vec x = Sample(gen, n, 0.0, q.sstar.enclosure.lower());
        ASSERT_LE(p->L(x), q.lhat.enclosure.lower() / 4 * (1 + slack));
      }
    if (q.wbar.ok() && q.sstar.ok())
      for (int k = 0; k < 2 * N; ++k, ++checked) {
        const Vec x = Sample(gen, n, q.sstar.enclosure.lower() / 2, q.Rc);
        // w(x) = -min over the vertices of U of min over active gradients <g, f(x, u)>
        // (control-affine f and a box U: the minimum over U is at a vertex).
        const ClfPoint cp = p->EvalL(x);
        double dmin = 1e300;
        for (int mask = 0; mask < (1 << m); ++mask) {
          Vec u(m);
          for (int j = 0; j < m; ++j) u[j] = (mask >> j & 1) ? p->input_box()[j].upper() : p->input_box()[j].lower();
          const Vec f = p->F(x, u);
          for (const Vec& g : cp.active_gradients) dmin = std::min(dmin, g.dot(f));
        }
        ASSERT_GE(-dmin, q.wbar.enclosure.lower() - 1e-12 * (1 + std::abs(dmin))) << x.transpose();
      }
  }
  EXPECT_GE(checked, 1000000);
}

// SstarLowerBound certifies points of the sublevel set {L <= Lhat}: E4 (L = |x|^2) has Sstar = S
// exactly, E5 has Sstar = sqrt(3 + sqrt 5) S (docs/theory.md section 8) and its sublevel set reaches
// far beyond B_S along the minimising ring.
TEST(CheckQuantitiesTest, SstarLowerBoundStaysBelowTheExactRadius) {
  const double e4 = SstarLowerBound(*clf::MakeProblem("e4"), 1.0, 2.0);
  EXPECT_GE(e4, 1.0);
  EXPECT_LE(e4, 1.0);
  const double e5 = SstarLowerBound(*clf::MakeProblem("e5"), 1.0, 2.0);
  EXPECT_LE(e5, 2.288245611);
  EXPECT_GT(e5, 1.5);
}

// ENDI below the paper's S: the counterexample lies outside B_S but inside the certified lower
// bound of Sstar, hence in the decay annulus of every certificate; it is re-checked here.
TEST(CheckQuantitiesTest, EndiRefutedBelowThePapersSWithACounterexampleBeyondS) {
  auto p = clf::MakeProblem("endi");
  CertifyOptions o;
  o.method = "obc";
  o.S = Interval(0.42);
  o.max_boxes = kEndiBoxes;
  o.budget_seconds = kNoClock;
  const CertifyResult r = Certify(*p, o);
  ASSERT_EQ(r.certificate.verdict, Verdict::kRefuted) << r.certificate.reason;
  ASSERT_TRUE(r.counterexample.has_value());
  const DecayViolation& v = *r.counterexample;
  IVec U(2);
  U << p->input_box()[0], p->input_box()[1];
  IVec X(5);
  for (int i = 0; i < 5; ++i) X[i] = Interval(v.x[i]);
  EXPECT_GT(p->EncloseDini(X, U).lower(), 0.0);
  EXPECT_GT(v.norm, 0.42);
  EXPECT_NE(v.why_in_annulus.find("certified lower bound of Sstar"), std::string::npos) << v.why_in_annulus;
}

// ENDI with s = 0.4: every S in (s, paper's S] has re-checked counterexamples in its decay
// annulus, so --find-S certifies none and says why (each REFUTED trial stops at its
// counterexample: the whole search takes well under a second here).
TEST(CheckQuantitiesTest, EndiFindSRefutesEveryRadius) {
  auto p = clf::MakeProblem("endi");
  CertifyOptions o;
  o.method = "obc";
  o.max_boxes = kEndiBoxes;
  const FindSResult r = FindS(*p, o, kNoClock, 30);
  EXPECT_FALSE(r.S_max.has_value());
  ASSERT_GE(r.trials.size(), 5u);
  for (const FindSTrial& t : r.trials) EXPECT_EQ(t.verdict, Verdict::kRefuted) << t.S;
  EXPECT_LT(r.trials.back().S, 0.41);
  EXPECT_NE(r.reason.find("every S tried"), std::string::npos) << r.reason;
}

// E5 (NI, a nonsmooth CLF with concave kinks): OBC is CERTIFIED with docs/theory.md section 8's
// configuration at the default tolerance. wbar and the finite-step check A2 need NI's feedback
// bounds (DecayRateLowerBound, FiniteStepRateLowerBound) on boxes that meet the phi3 axis.
// Measured: 6.1-6.5 s, delta = 1.61e-6, ebar <= 3.37e-12, qbar <= 4.18e-6.
TEST(CheckQuantitiesTest, E5ObcIsCertified) {
  auto p = clf::MakeProblem("e5");
  CertifyOptions o;
  o.method = "obc";
  o.budget_seconds = 30.0;
  const CertifyResult r = Certify(*p, o);
  ASSERT_EQ(r.certificate.verdict, Verdict::kCertified) << r.certificate.reason;
  EXPECT_FALSE(r.counterexample.has_value());
  EXPECT_GT(r.quantities.wbar.enclosure.lower(), 0.0);
  EXPECT_GT(r.delta.lower(), 0.0);
  EXPECT_GE(r.ebar.lower(), 0.0);
  EXPECT_GT(r.qbar.lower(), 0.0);
  ASSERT_TRUE(r.euler_decay.has_value());
  EXPECT_GE(r.euler_decay->enclosure.lower(), r.quantities.wbar.enclosure.lower() / 2);
}

}  // namespace
}  // namespace fbv::bounds

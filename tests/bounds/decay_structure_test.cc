// docs/theory.md section 11: the mignitude bound of the minimum over U (11.1), the radial reduction
// (11.2) and the linear-quadratic eigenvalue bound (11.3), against exact values and independent
// double references.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bounds/decay.h"
#include "tests/bounds/test_problems.h"
#include "tests/test_utilities/linear_problems.h"

namespace fbv::bounds {
namespace {

using testing::IntegratorChain;
using testing::LinearQuadratic;
using testing::LinearQuadraticProblem;
using testing::RandomLinear;

/// The double integrator x1' = x2, x2' = u, U = [-1, 1], L = x1^2 + x1 x2 + 2 x2^2 (issue 15).
LinearQuadraticProblem DoubleIntegrator() {
  LinearQuadratic q;
  q.name = "double-integrator";
  q.A = Mat::Zero(2, 2);
  q.A(0, 1) = 1.0;
  q.B = Mat::Zero(2, 1);
  q.B(1, 0) = 1.0;
  q.P = Mat(2, 2);
  q.P << 1.0, 0.5, 0.5, 2.0;
  q.S = 1.0;
  q.s = 0.4;
  q.delta = 0.1;
  return LinearQuadraticProblem(q);
}

/// w(x) in closed form for x' = A x + B u, U = [-1, 1]^m, L = x^T P x:
/// w = -2 x^T P A x + 2 sum_j |(B^T P x)_j|.
double ExactW(const LinearQuadratic& q, const Vec& x) {
  return -2.0 * x.dot(q.P * (q.A * x)) + 2.0 * (q.B.transpose() * (q.P * x)).cwiseAbs().sum();
}

/// inf of w over the circle of radius t in R^2: a fine grid in the angle, then golden-section
/// refinement around every grid minimum (an independent double reference).
double CircleInfimum(const LinearQuadratic& q, double t) {
  const auto w = [&](double th) {
    Vec x(2);
    x << t * std::cos(th), t * std::sin(th);
    return ExactW(q, x);
  };
  const int N = 200000;
  const double h = 2 * M_PI / N;
  double best = INFINITY;
  for (int k = 0; k < N; ++k) {
    const double wk = w(k * h);
    if (wk > w((k - 1) * h) || wk > w((k + 1) * h)) continue;
    double a = (k - 1) * h, b = (k + 1) * h;
    for (int it = 0; it < 200; ++it) {
      const double c = b - (b - a) * 0.6180339887498949, d = a + (b - a) * 0.6180339887498949;
      (w(c) < w(d) ? b : a) = (w(c) < w(d) ? d : c);
    }
    best = std::min({best, w(a), w(b), wk});
  }
  return best;
}

IVec Box(std::initializer_list<std::pair<double, double>> sides) {
  IVec b(static_cast<int>(sides.size()));
  int i = 0;
  for (const auto& [lo, hi] : sides) b[i++] = Interval(lo, hi);
  return b;
}

// 11.1: on boxes of the double integrator, straddling the switching line x1 + 4 x2 = 0 or not, the
// enclosure contains w at every sampled state, and its lower end is the mignitude bound (at least
// the minimum of the two closed-form pieces over the box, computed here in double from samples).
TEST(DecayStructureTest, MignitudeBoundEnclosesW) {
  const LinearQuadraticProblem p = DoubleIntegrator();
  std::mt19937_64 gen(15);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const double cx = -1 + 2 * u01(gen), cy = -1 + 2 * u01(gen), h = 0.2 * u01(gen) + 1e-6;
    const IVec box = Box({{cx - h, cx + h}, {cy - h, cy + h}});
    const Interval enc = EncloseDecayRateOnBox(p, box);
    ASSERT_FALSE(IsEmpty(enc));
    for (int k = 0; k < 50; ++k) {
      Vec x(2);
      x << cx - h + 2 * h * u01(gen), cy - h + 2 * h * u01(gen);
      const double w = ExactW(p.data(), x);
      EXPECT_LE(enc.lower(), w + 1e-12) << "box " << trial;
      EXPECT_GE(enc.upper(), w - 1e-12) << "box " << trial;
    }
  }
}

// 11.1: on a box that the switching line crosses, the mignitude bound is positive where w is
// (w >= 7 x2^2 on the line), while a single bang-bang input per box loses 2 r |c| on one side.
TEST(DecayStructureTest, MignitudeBeatsOneVertexOnStraddlingBoxes) {
  const LinearQuadraticProblem p = DoubleIntegrator();
  // Around x = (-0.4, 0.1) (on the line c = x1 + 4 x2 = 0): w = 7 x2^2 = 0.07 there.
  const IVec box = Box({{-0.41, -0.39}, {0.099, 0.101}});
  const Interval enc = EncloseDecayRateOnBox(p, box);
  EXPECT_GT(enc.lower(), 0.0);
  EXPECT_LE(enc.lower(), 0.07);
  // Each vertex input loses 2 r |c| on one side of the line: its bound is below the mignitude bound.
  for (const double u : {-1.0, 1.0}) {
    const Interval vertex = -EncloseDiniWithInput(p, box, Vec::Constant(1, u));
    EXPECT_LT(vertex.lower(), enc.lower());
  }
}

TEST(DecayStructureTest, MinimizeOverInputsIsTheVertexRule) {
  const LinearQuadraticProblem p = DoubleIntegrator();
  Vec x(2), g(2);
  x << 0.3, -0.2;
  g << 1.0, -2.0;  // c = B^T g = -2 < 0: u = hi = 1
  const InputMinimum mi = MinimizeOverInputs(p, x, g);
  EXPECT_TRUE(mi.exact);
  EXPECT_EQ(mi.u[0], 1.0);
  EXPECT_DOUBLE_EQ(mi.value, g.dot(p.F(x, mi.u)));
  EXPECT_DOUBLE_EQ(mi.value, 1.0 * -0.2 - 2.0);
  EXPECT_THROW(MinimizeOverInputs(p, Vec::Zero(3), g), std::invalid_argument);
}

TEST(DecayStructureTest, LeastEigenvalueLowerBoundIsTight) {
  Mat Q = Mat::Random(4, 4);
  Eigen::HouseholderQR<Mat> qr(Q);
  const Mat V = qr.householderQ();
  Vec d(4);
  d << 0.5, 1.0, 2.0, 3.0;
  const Mat M = V * d.asDiagonal() * V.transpose();
  const double lam = LeastEigenvalueLowerBound(M.cast<Interval>());
  EXPECT_LE(lam, 0.5 + 1e-14);
  EXPECT_GE(lam, 0.5 - 1e-10);
  // An indefinite matrix: the bound is below the negative eigenvalue.
  Mat N(2, 2);
  N << 1.0, 2.0, 2.0, 1.0;  // eigenvalues -1, 3
  const double l2 = LeastEigenvalueLowerBound(N.cast<Interval>());
  EXPECT_LE(l2, -1.0);
  EXPECT_GE(l2, -1.0 - 1e-10);
}

TEST(DecayStructureTest, DetectsLinearQuadraticAndOnlyThat) {
  const LinearQuadraticProblem chain = LinearQuadraticProblem(IntegratorChain(3));
  const auto s = DetectLinearQuadratic(chain, 1.0);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->A(0, 1).lower(), 1.0);
  EXPECT_EQ(s->B(2, 0).lower(), 1.0);
  EXPECT_EQ(s->H(0, 0).lower(), 2 * chain.data().P(0, 0));
  // E3 (L = |x|) has no Hessian; E4 (x' = A x + u, L = |x|^2) without Hessian enclosure is rejected.
  EXPECT_FALSE(DetectLinearQuadratic(*test::MakeE3(), 1.0).has_value());
  auto e4 = test::MakeE4();
  e4->hessi_ = nullptr;
  EXPECT_FALSE(DetectLinearQuadratic(*e4, 1.0).has_value());
}

// 11.2-11.3 on the double integrator: the certified enclosure of inf over the annulus lies within
// 1e-6 relative of the independent reference min(inf over |x| = a, inf over |x| = R).
TEST(DecayStructureTest, DoubleIntegratorWbarWithin1e6OfTheExactInfimum) {
  const LinearQuadraticProblem p = DoubleIntegrator();
  for (const auto& [a, R] : {std::pair{0.05, 0.5}, std::pair{0.011, 0.3}}) {
    const double exact = std::min(CircleInfimum(p.data(), a), CircleInfimum(p.data(), R));
    BnbOptions o;
    o.rel_tol = 1e-7;
    o.abs_tol = 0.0;
    o.max_seconds = 60.0;
    o.parallel = false;
    const BnbResult r = MinimizeDecayRate(p, a, R, o);
    std::printf("a = %g R = %g: exact %.10g enclosure [%.10g, %.10g], %ld boxes, %.3f s\n", a, R, exact,
                r.enclosure.lower(), r.enclosure.upper(), r.boxes_processed, r.seconds);
    EXPECT_LE(r.enclosure.lower(), exact * (1 + 1e-12));
    EXPECT_GE(r.enclosure.upper(), exact * (1 - 1e-12));
    EXPECT_GE(r.enclosure.lower(), exact * (1 - 1e-6));
  }
}

// x' = u, L = x^2 (E1): w = 2 |x|, so inf over a <= |x| <= R is 2 a.
TEST(DecayStructureTest, SingleIntegratorWbarWithin1e6OfTheExactInfimum) {
  LinearQuadratic q;
  q.name = "x' = u";
  q.A = Mat::Zero(1, 1);
  q.B = Mat::Ones(1, 1);
  q.P = Mat::Ones(1, 1);
  const LinearQuadraticProblem p(q);
  BnbOptions o;
  o.rel_tol = 1e-7;
  o.abs_tol = 0.0;
  o.parallel = false;
  const BnbResult r = MinimizeDecayRate(p, 0.075, 1.1, o);
  EXPECT_LE(r.enclosure.lower(), 0.15);
  EXPECT_GE(r.enclosure.upper(), 0.15);
  EXPECT_GE(r.enclosure.lower(), 0.15 * (1 - 1e-6));
}

// 11.3 on the LQR problems of item 5: with Q = I and the Riccati residual E of the rounded P,
// w = x^T (I - E) x + sum_j (2 |k_j| - k_j^2), k = B^T P x, so the infimum over the annulus lies in
// a^2 [1 - |E|, 1 + |E|] (attained near the switching set B^T P x = 0 on the inner sphere, which is
// not empty for n > m). The enclosure must contain it and be 1e-4 tight (the tolerance of a
// certification is 1e-3).
TEST(DecayStructureTest, LqrChainsAndRandomSystemsWbarIsTight) {
  for (const int n : {2, 3, 4, 6, 8}) {
    for (const LinearQuadratic& q : {IntegratorChain(n), RandomLinear(n)}) {
      const LinearQuadraticProblem p(q);
      const Mat E = q.A.transpose() * q.P + q.P * q.A - q.P * q.B * q.B.transpose() * q.P +
                    Mat::Identity(n, n);
      const double e = E.norm() + 1e-12;
      const double a = 0.05 * q.S, R = 1.2 * q.S;
      BnbOptions o;
      o.rel_tol = 1e-7;
      o.max_seconds = 30.0;
      o.parallel = false;
      const BnbResult r = MinimizeDecayRate(p, a, R, o);
      SCOPED_TRACE(q.name);
      EXPECT_LE(r.enclosure.lower(), a * a * (1 + e) * (1 + 1e-12));
      EXPECT_GE(r.enclosure.upper(), a * a * (1 - e) * (1 - 1e-12));
      // Measured relative gaps: below 1e-9 for the chains, up to 1.1e-5 for random8 (the verified
      // factorisation of the badly conditioned N = M + kappa beta beta^T costs the margin).
      std::printf("%s: wbar in [%.10g, %.10g], relative gap %.2g\n", q.name.c_str(), r.enclosure.lower(),
                  r.enclosure.upper(), 1 - r.enclosure.lower() / r.enclosure.upper());
      EXPECT_GE(r.enclosure.lower(), (1 - 1e-4) * r.enclosure.upper());
      EXPECT_EQ(r.boxes_processed, 0);  // decided by the eigenvalue bound alone
    }
  }
}

}  // namespace
}  // namespace fbv::bounds

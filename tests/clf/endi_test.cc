// ENDI (clf/endi.h, clf/endi_problem.h): exact values of docs/theory.md section 8, the exact lambda
// minimisation against dense grids, rigorous enclosures against double values (cross-scalar),
// gradient enclosures against quad-precision gradients, the exact flow against odeint.
#include <gtest/gtest.h>

#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "bounds/interval.h"
// Quad-precision reference scalar for the model templates (declared before clf/endi.h so that
// the templates' unqualified Square finds it).
namespace fbv::bounds {
inline __float128 Square(__float128 x) { return x * x; }
}  // namespace fbv::bounds
#include "bounds/decay.h"
#include "bounds/dual.h"
#include "clf/endi.h"
#include "clf/endi_problem.h"
#include "clf/ni_problem.h"

namespace fbv::clf {
namespace {

using bounds::Interval;
using bounds::IVec;
using bounds::Vec;
constexpr double kPi = std::numbers::pi;

Vec V(std::initializer_list<double> v) {
  Vec x(static_cast<int>(v.size()));
  int i = 0;
  for (double d : v) x[i++] = d;
  return x;
}

TEST(EndiTest, ExactValuesOfTheorySection8) {
  const EndiProblem p;
  const bounds::ClfPoint a = p.EvalL(V({-1, 0.5, 0.2, 0.1, 0.1}));
  EXPECT_NEAR(a.value, 3.0534730820557316, 2e-15);
  ASSERT_EQ(a.lambda_minimizers.size(), 1u);
  EXPECT_NEAR(a.lambda_minimizers[0], 1.7585292610962780, 1e-12);
  EXPECT_NEAR(p.L(V({-1, 0.5, 0.2, 0.1, 0.1})), 3.0534730820557316, 2e-15);

  const bounds::ClfPoint b = p.EvalL(V({1, 0, 0, 0, 0}));
  EXPECT_NEAR(b.value, 3.0, 1e-15);
  ASSERT_EQ(b.lambda_minimizers.size(), 2u);
  EXPECT_NEAR(b.lambda_minimizers[0], kPi / 2, 1e-12);
  EXPECT_NEAR(b.lambda_minimizers[1], 3 * kPi / 2, 1e-12);

  const EndiMinimum c = MinimizeEndiG({0, 0, 1, 0, 0}, true);
  EXPECT_TRUE(c.degenerate);
  EXPECT_NEAR(c.value, 4.0, 1e-15);
  EXPECT_EQ(c.minimizers.size(), 16u);
  EXPECT_NEAR(p.L(V({0, 0, 1, 0, 0})), 4.0, 1e-15);

  EXPECT_NEAR(p.L(V({0, 0, 0, 1, 0})), 0.5, 1e-15);
  EXPECT_FALSE(MinimizeEndiG({-1, 0.5, 0.2, 0.1, 0.1}, true).degenerate);
  // L >= LTilde(phi): LTilde(phi0) = 0.8827864045 (docs/theory.md section 8).
  EXPECT_NEAR(EvalNiClf<double>({-1, 0.5, 0.2}), 0.8827864045, 1e-10);
}

TEST(EndiTest, ExactMinimisationAgreesWithDenseGridAtRandomPoints) {
  const EndiProblem p;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> U(-2.0, 2.0), small(-0.05, 0.05);
  int checked = 0;
  for (int k = 0; k < 3000; ++k) {
    Vec x(5);
    for (int i = 0; i < 5; ++i) x[i] = k % 5 == 0 ? small(rng) : U(rng);
    const bounds::ClfPoint exact = p.EvalL(x);
    const bounds::ClfPoint grid = p.MinTypeProblem::EvalL(x);  // 360-point grid + golden section
    const double tol = 1e-9 * (1.0 + std::abs(exact.value));
    ASSERT_LE(exact.value, grid.value + 1e-12 * (1.0 + std::abs(grid.value))) << "k = " << k;
    ASSERT_NEAR(exact.value, grid.value, tol) << "k = " << k;
    // An independent fine grid can never go below the exact minimum.
    double fine = INFINITY;
    for (int j = 0; j < 2048; ++j) fine = std::min(fine, p.EvalG(x, 2 * kPi * j / 2048));
    ASSERT_LE(exact.value, fine + 1e-13 * (1.0 + std::abs(fine)));
    // Every reported minimiser attains the minimum; every grid basin minimum is reported.
    for (double l : exact.lambda_minimizers) ASSERT_LE(p.EvalG(x, l), exact.value + tol);
    if (exact.lambda_minimizers.size() < 16) {
      for (double l : grid.lambda_minimizers) {
        if (p.EvalG(x, l) > exact.value + 1e-11 * (1.0 + std::abs(exact.value))) continue;
        double dist = INFINITY;
        for (double m : exact.lambda_minimizers) dist = std::min({dist, std::abs(m - l), 2 * kPi - std::abs(m - l)});
        EXPECT_LT(dist, 1e-4) << "grid minimiser " << l << " missing at k = " << k;
      }
    }
    ++checked;
  }
  EXPECT_EQ(checked, 3000);
}

TEST(EndiTest, NearHardCaseReportsBothMinimisers) {
  const EndiProblem p;
  // (1, 0, eps, 0, 0): the two minimisers near pi/2 and 3 pi/2 of (1, 0, 0, 0, 0) split; their values
  // differ by O(eps^2), so both are reported while the gap is within tolerance.
  for (double eps : {1e-13, 1e-11, 1e-6}) {
    const bounds::ClfPoint a = p.EvalL(V({1, 0, eps, 0, 0}));
    EXPECT_EQ(a.lambda_minimizers.size(), 2u) << eps;
    EXPECT_NEAR(a.value, 3.0, 1e-9);
  }
  const bounds::ClfPoint far = p.EvalL(V({1, 0, 1e-3, 0, 0}));
  ASSERT_EQ(far.lambda_minimizers.size(), 1u);
  EXPECT_EQ(p.MinTypeProblem::EvalL(V({1, 0, 1e-3, 0, 0})).lambda_minimizers.size(), 1u);
  EXPECT_NEAR(far.lambda_minimizers[0], p.MinTypeProblem::EvalL(V({1, 0, 1e-3, 0, 0})).lambda_minimizers[0], 1e-7);
  // eta1 keeps the symmetry lambda -> pi - lambda exact: still two minimisers.
  EXPECT_EQ(p.EvalL(V({1, 0, 0, 1e-3, 0})).lambda_minimizers.size(), 2u);
}

IVec RandomBox(std::mt19937_64& rng, Vec* centre) {
  std::uniform_real_distribution<double> U(-2.0, 2.0), logw(-7.0, -0.5);
  IVec box(5);
  centre->resize(5);
  for (int i = 0; i < 5; ++i) {
    const double c = U(rng), w = std::pow(10.0, logw(rng));
    (*centre)[i] = c;
    box[i] = Interval(c - w, c + w);
  }
  return box;
}

Vec SamplePoint(std::mt19937_64& rng, const IVec& box, int k) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Vec x(5);
  for (int i = 0; i < 5; ++i) {
    const double t = k == 0 ? 0.5 : (k == 1 ? 0.0 : (k == 2 ? 1.0 : u01(rng)));
    x[i] = std::min(box[i].upper(), std::max(box[i].lower(), box[i].lower() + t * (box[i].upper() - box[i].lower())));
  }
  return x;
}

TEST(EndiTest, EnclosuresContainDoubleValuesOnTenThousandRandomBoxes) {
  const EndiProblem p;
  std::mt19937_64 rng(7);
  int boxes = 0, failures = 0;
  double worst_ratio = 0.0;
  for (int b = 0; b < 10000; ++b) {
    Vec c;
    const IVec box = RandomBox(rng, &c);
    const Interval L = p.EncloseL(box);
    ASSERT_TRUE(bounds::IsFinite(L));
    for (int k = 0; k < 8; ++k) {
      const Vec x = SamplePoint(rng, box, k);
      const double l = p.L(x);
      // double L is accurate to a few ulps; the enclosure must contain the exact value, so
      // allow the double's own error (1e-14 relative) and nothing else.
      const double slack = 1e-14 * (1.0 + std::abs(l));
      if (!(L.lower() <= l + slack && l - slack <= L.upper())) {
        if (++failures <= 5)
          ADD_FAILURE() << "box " << b << ": L = " << l << " outside [" << L.lower() << ", " << L.upper() << "]";
      }
    }
    worst_ratio = std::max(worst_ratio, bounds::Width(L) / (1.0 + std::abs(L.upper())));
    ++boxes;
  }
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(boxes, 10000);
  // Point boxes: the enclosure is tight (this would catch a uselessly wide enclosure).
  IVec pt(5);
  const Vec x0 = V({-1, 0.5, 0.2, 0.1, 0.1});
  for (int i = 0; i < 5; ++i) pt[i] = Interval(x0[i]);
  const Interval L0 = p.EncloseL(pt);
  EXPECT_LE(L0.lower(), 3.0534730820557316);
  EXPECT_GE(L0.upper(), 3.0534730820557316);
  EXPECT_LT(bounds::Width(L0), 1e-10);
}

// The cells below the table (levels >= 10) come from the addition theorems, not from the C
// library: their enclosures must contain long-double cos and sin at points across every cell
// and at its midpoint, and stay as tight as a direct evaluation (width a few ulps beyond the
// variation of cos over the cell).
TEST(EndiTest, DeepLambdaCellsContainLongDoubleReferences) {
  std::mt19937_64 rng(21);
  int cells = 0, failures = 0;
  for (int level : {9, 10, 11, 14, 18, 22}) {
    const long long n = 16LL << level;
    std::uniform_int_distribution<long long> pick(0, n - 1);
    for (int trial = 0; trial < 300; ++trial) {
      const long long k = trial < 2 ? (trial == 0 ? 0 : n - 1) : pick(rng);
      const auto e = EndiLambdaCellForTest(level, k);
      const long double pi = 3.141592653589793238462643383279502884L;
      const long double a = 2 * pi * k / n, b = 2 * pi * (k + 1) / n;
      const auto inside = [&](int part, long double v) {
        const long double slack = 1e-18L;
        if (!(e[part][0] <= v + slack && v - slack <= e[part][1])) {
          if (++failures <= 5)
            ADD_FAILURE() << "level " << level << " cell " << k << " part " << part << ": "
                          << static_cast<double>(v) << " outside [" << e[part][0] << ", " << e[part][1] << "]";
        }
      };
      for (int j = 0; j <= 16; ++j) {
        const long double l = a + (b - a) * j / 16;
        inside(0, std::cos(l));
        inside(1, std::sin(l));
        inside(2, std::cos(2 * l));
        inside(3, std::sin(2 * l));
      }
      const long double m = (a + b) / 2;
      inside(4, std::cos(m));
      inside(5, std::sin(m));
      inside(6, std::cos(2 * m));
      inside(7, std::sin(2 * m));
      // Tight: the midpoint enclosures a few dozen ulps wide (up to 3e-14 below the table), the
      // cell enclosures no wider than the variation over the cell (cos and sin are 1-Lipschitz,
      // 2l is 2-Lipschitz) plus a second-order term.
      for (int part = 4; part < 8; ++part) EXPECT_LT(e[part][1] - e[part][0], 1e-13) << level << " " << k;
      const double w = static_cast<double>(b - a);
      for (int part = 0; part < 4; ++part) EXPECT_LT(e[part][1] - e[part][0], 2 * w * (1 + w) + 1e-13) << level << " " << k;
      ++cells;
    }
  }
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(cells, 1800);
}

TEST(EndiTest, GenericMinTypeCoverAgreesWithFastCover) {
  const EndiProblem p;
  std::mt19937_64 rng(8);
  for (int b = 0; b < 300; ++b) {
    Vec c;
    const IVec box = RandomBox(rng, &c);
    const LambdaCover generic = p.MinTypeProblem::EncloseCover(box);
    const Interval fast = p.EncloseL(box);
    ASSERT_TRUE(bounds::IsFinite(generic.L));
    // Both are rigorous, so they intersect, and both contain L at the centre.
    EXPECT_LE(std::max(generic.L.lower(), fast.lower()), std::min(generic.L.upper(), fast.upper()));
    const double l = p.L(c);
    EXPECT_LE(generic.L.lower(), l + 1e-14 * (1 + std::abs(l)));
    EXPECT_GE(generic.L.upper(), l - 1e-14 * (1 + std::abs(l)));
  }
}

/// Quad-precision point (c, s) = ((1 - t^2)/(1 + t^2), 2t/(1 + t^2)) on the circle and its enclosure.
void CircleFromT(double t, __float128* c, __float128* s, Interval* ci, Interval* si) {
  const __float128 T = t, d = 1 + T * T;
  *c = (1 - T * T) / d;
  *s = 2 * T / d;
  const Interval I(t), D = Interval(1.0) + bounds::Square(I);
  *ci = (Interval(1.0) - bounds::Square(I)) / D;
  *si = Interval(2.0) * I / D;
}

bool Inside(const Interval& x, __float128 v) {
  return static_cast<__float128>(x.lower()) <= v && v <= static_cast<__float128>(x.upper());
}

TEST(EndiTest, GradientEnclosuresContainQuadPrecisionGradients) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> U(-2.0, 2.0), tt(-3.0, 3.0), w(0.0, 1e-3), u01(0.0, 1.0);
  int failures = 0;
  for (int k = 0; k < 5000; ++k) {
    endi::State<double> x;
    endi::State<Interval> X;
    for (int i = 0; i < 5; ++i) {
      const double lo = U(rng), wid = k % 3 == 0 ? 0.0 : w(rng);
      X[i] = Interval(lo, lo + wid);
      x[i] = lo + wid * u01(rng);
    }
    __float128 c, s;
    Interval ci, si;
    CircleFromT(tt(rng), &c, &s, &ci, &si);
    endi::State<__float128> xq;
    for (int i = 0; i < 5; ++i) xq[i] = x[i];
    const auto gq = endi::GradXG<__float128>(xq, c, s);
    const __float128 dq = endi::DGDLambda<__float128>(xq, c, s);
    // Hand-written gradient formula over intervals.
    const auto gi = endi::GradXG<Interval>(X, ci, si);
    // Interval dual of G (an independent path).
    using D = bounds::Dual<Interval, 5>;
    endi::State<D> XD;
    for (int i = 0; i < 5; ++i) XD[i] = D::Variable(X[i], i);
    const D gd = endi::G<D>(XD, D(ci), D(si));
    const Interval dl = endi::DGDLambda<Interval>(X, ci, si);
    bool ok = Inside(dl, dq);
    for (int i = 0; i < 5; ++i) ok = ok && Inside(gi[i], gq[i]) && Inside(gd.d[i], gq[i]);
    if (!ok && ++failures <= 3) ADD_FAILURE() << "gradient not enclosed at sample " << k;
  }
  EXPECT_EQ(failures, 0);
}

TEST(EndiTest, EncloseGradientsContainsActiveGradientsOfSampledPoints) {
  const EndiProblem p;
  std::mt19937_64 rng(10);
  for (int b = 0; b < 500; ++b) {
    Vec c;
    IVec box = RandomBox(rng, &c);
    for (int i = 0; i < 5; ++i) box[i] = Interval(c[i] - 1e-4, c[i] + 1e-4);
    const std::vector<IVec> grads = p.EncloseGradients(box);
    ASSERT_FALSE(grads.empty());
    for (int k = 0; k < 4; ++k) {
      const Vec x = SamplePoint(rng, box, k);
      const bounds::ClfPoint cp = p.EvalL(x);
      for (const Vec& g : cp.active_gradients) {
        bool found = false;
        for (const IVec& G : grads) {
          bool in = true;
          for (int i = 0; i < 5; ++i) {
            const double sl = 1e-7 * (1 + std::abs(g[i]));  // lambda* is a double approximation
            in = in && G[i].lower() - sl <= g[i] && g[i] <= G[i].upper() + sl;
          }
          found = found || in;
        }
        EXPECT_TRUE(found) << "box " << b;
      }
    }
  }
}

TEST(EndiTest, ActiveGradientMatchesCentralDifferencesAndDecayIsTheVertexMinimum) {
  const EndiProblem p;
  const Vec x0 = V({-1, 0.5, 0.2, 0.1, 0.1});
  const bounds::ClfPoint cp = p.EvalL(x0);
  ASSERT_EQ(cp.active_gradients.size(), 1u);
  for (int i = 0; i < 5; ++i) {
    Vec xp = x0, xm = x0;
    xp[i] += 1e-6;
    xm[i] -= 1e-6;
    EXPECT_NEAR(cp.active_gradients[0][i], (p.L(xp) - p.L(xm)) / 2e-6, 1e-6);
  }
  const bounds::DecayPoint d = bounds::DecayAt(p, x0);
  EXPECT_TRUE(d.exact);
  // Brute force over a 41 x 41 grid of U: the vertex minimum is never beaten.
  double best = INFINITY;
  for (int a = 0; a <= 40; ++a)
    for (int b = 0; b <= 40; ++b) {
      const Vec u = V({-1 + a / 20.0, -1 + b / 20.0});
      best = std::min(best, cp.active_gradients[0].dot(p.F(x0, u)));
    }
  EXPECT_NEAR(d.dini, best, 1e-12);
  EXPECT_NEAR(d.w, -best, 1e-12);
  EXPECT_EQ(std::abs(d.u[0]), 1.0);
  EXPECT_EQ(std::abs(d.u[1]), 1.0);
}

TEST(EndiTest, ExactFlowMatchesOdeintAtRandomStates) {
  const EndiProblem p;
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> U(-1.5, 1.5), uu(-1.0, 1.0), qq(-0.1, 0.1);
  using State = std::array<double, 5>;
  for (int k = 0; k < 200; ++k) {
    Vec x(5), u(2), q(5);
    for (int i = 0; i < 5; ++i) { x[i] = U(rng); q[i] = k % 2 ? qq(rng) : 0.0; }
    u << uu(rng), uu(rng);
    const double t = 0.5;
    State y{x[0], x[1], x[2], x[3], x[4]};
    const auto rhs = [&](const State& z, State& dz, double) {
      dz = {z[3] + q[0], z[4] + q[1], z[0] * z[4] - z[3] * z[1] + q[2], u[0] + q[3], u[1] + q[4]};
    };
    boost::numeric::odeint::integrate_adaptive(
        boost::numeric::odeint::make_controlled<boost::numeric::odeint::runge_kutta_dopri5<State>>(1e-13, 1e-13), rhs,
        y, 0.0, t, 1e-3);
    const Vec e = p.ExactFlow(x, u, q, t);
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(e[i], y[i], 1e-10) << "k = " << k << " i = " << i;
  }
}

TEST(EndiTest, ModelFactsOfTheorySection6) {
  const EndiProblem p;
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  const double c_lower = (3.0 - std::sqrt(5.0)) / 2.0;
  for (int k = 0; k < 2000; ++k) {
    Vec x(5);
    for (int i = 0; i < 5; ++i) x[i] = U(rng);
    const double L = p.L(x);
    const double lt = EvalNiClf<double>({x[0], x[1], x[2]});
    EXPECT_GE(L, lt - 1e-12 * (1 + lt));
    EXPECT_GE(lt, c_lower * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) - 1e-12);
    const Vec eta = V({0, 0, 0, x[3], x[4]});
    EXPECT_NEAR(p.L(eta), 0.5 * (x[3] * x[3] + x[4] * x[4]), 1e-14 * (1 + x[3] * x[3] + x[4] * x[4]));
  }
  EXPECT_TRUE(p.control_affine());
  EXPECT_TRUE(p.has_exact_flow());
  EXPECT_EQ(p.n(), 5);
  EXPECT_EQ(p.m(), 2);
  EXPECT_DOUBLE_EQ(p.defaults().S, std::sqrt(1.31));
  EXPECT_EQ(p.defaults().delta, 0.25);
  // Interval F contains double F; JacobianFx contains central differences.
  IVec X(5), Uv(2);
  const Vec x0 = V({-1, 0.5, 0.2, 0.1, 0.1}), u0 = V({0.3, -0.7});
  for (int i = 0; i < 5; ++i) X[i] = Interval(x0[i]);
  Uv << Interval(0.3), Interval(-0.7);
  const IVec f = p.F(X, Uv);
  const Vec fd = p.F(x0, u0);
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(f[i].lower() <= fd[i] && fd[i] <= f[i].upper());
  const bounds::IMat J = p.JacobianFx(X, Uv);
  for (int j = 0; j < 5; ++j) {
    Vec xp = x0, xm = x0;
    xp[j] += 1e-6;
    xm[j] -= 1e-6;
    const Vec col = (p.F(xp, u0) - p.F(xm, u0)) / 2e-6;
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(bounds::Mid(J(i, j)), col[i], 1e-8);
  }
}

}  // namespace
}  // namespace fbv::clf

// Flow enclosure of one sample-and-hold period (bounds/flow/flow_enclosure.h, docs/theory.md 10.5):
// containment of high-accuracy reference solutions (odeint, Dormand-Prince at 1e-12, piecewise
// constant disturbances of norm <= qbar) at random points of random boxes, and the width of the
// displacement O(width(X) delta + delta^2).
#include <gtest/gtest.h>

#include <boost/numeric/odeint.hpp>
#include <random>

#include "bounds/flow/flow_enclosure.h"
#include "tests/bounds/test_problems.h"

namespace fbv::bounds {
namespace {

using flow::EncloseFlow;
using flow::FlowEnclosure;

/// Pendulum-like: x1' = x2, x2' = -a sin x1 - b x2 + u, U = [-1, 1].
std::unique_ptr<test::CallbackProblem> MakePendulum(double a = 2.0, double b = 0.1) {
  auto p = std::make_unique<test::CallbackProblem>();
  p->name_ = "pendulum-like";
  p->n_ = 2;
  p->U_ = {Interval(-1.0, 1.0)};
  p->f_ = [a, b](const Vec& x, const Vec& u) -> Vec {
    return Vec{{x[1], -a * std::sin(x[0]) - b * x[1] + u[0]}};
  };
  p->fi_ = [a, b](const IVec& x, const IVec& u) -> IVec {
    using std::sin;
    IVec f(2);
    f << x[1], Interval(-a) * sin(x[0]) - Interval(b) * x[1] + u[0];
    return f;
  };
  p->jac_ = [a, b](const IVec& x, const IVec&) {
    using std::cos;
    IMat J(2, 2);
    J << Interval(0.0), Interval(1.0), Interval(-a) * cos(x[0]), Interval(-b);
    return J;
  };
  test::SetSquaredNormClf(*p);
  return p;
}

/// The reference solution from x0 under u with q piecewise constant on `pieces` equal pieces.
Vec Reference(const Problem& p, const Vec& x0, const Vec& u, const std::vector<Vec>& q, double delta,
              std::vector<Vec>* samples) {
  using namespace boost::numeric::odeint;
  using State = std::vector<double>;
  State x(x0.data(), x0.data() + x0.size());
  const int k = static_cast<int>(q.size());
  const double h = delta / k;
  for (int i = 0; i < k; ++i) {
    const Vec qi = q[i];
    auto rhs = [&](const State& s, State& ds, double) {
      const Vec xs = Eigen::Map<const Vec>(s.data(), s.size());
      const Vec f = p.F(xs, u) + qi;
      for (int j = 0; j < f.size(); ++j) ds[j] = f[j];
    };
    auto obs = [&](const State& s, double) {
      if (samples) samples->push_back(Eigen::Map<const Vec>(s.data(), s.size()));
    };
    integrate_adaptive(make_controlled(1e-13, 1e-13, runge_kutta_dopri5<State>()), rhs, x,
                       i * h, (i + 1) * h, h / 50, obs);
  }
  return Eigen::Map<const Vec>(x.data(), x.size());
}

/// True when v lies in the box widened by tol (the reference's own error only).
bool In(const IVec& box, const Vec& v, double tol) {
  for (int i = 0; i < v.size(); ++i)
    if (!(v[i] >= box[i].lower() - tol && v[i] <= box[i].upper() + tol)) return false;
  return true;
}

void CheckContainment(const Problem& p, double box_radius, double state_radius, double delta,
                      double qbar, unsigned seed, int boxes = 40, int points = 8) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const int n = p.n(), m = p.m();
  for (int b = 0; b < boxes; ++b) {
    IVec X(n);
    for (int i = 0; i < n; ++i) {
      const double c = state_radius * uni(rng), r = box_radius * (0.5 + 0.5 * uni(rng));
      X[i] = Interval(c - std::abs(r), c + std::abs(r));
    }
    Vec u(m);
    for (int j = 0; j < m; ++j) u[j] = Mid(p.input_box()[j]) + 0.5 * Width(p.input_box()[j]) * uni(rng);
    IVec ui(m);
    for (int j = 0; j < m; ++j) ui[j] = Interval(u[j]);
    const FlowEnclosure e = EncloseFlow(p, X, ui, Interval(delta), Interval(qbar));
    ASSERT_TRUE(e.ok) << p.name() << " box " << b;
    for (int k = 0; k < points; ++k) {
      Vec x0(n);
      for (int i = 0; i < n; ++i) x0[i] = X[i].lower() + (0.5 + 0.5 * uni(rng)) * Width(X[i]);
      std::vector<Vec> q(4);
      for (auto& qi : q) {
        qi = Vec(n);
        for (int i = 0; i < n; ++i) qi[i] = uni(rng);
        // On the sphere (the worst magnitude), for half of the pieces inside.
        qi *= qbar / std::max(qi.norm(), 1e-300) * ((k % 2) ? 1.0 : 0.5);
      }
      std::vector<Vec> samples;
      const Vec x1 = Reference(p, x0, u, q, delta, &samples);
      const double tol = 1e-9 * (1.0 + x1.norm());
      EXPECT_TRUE(In(e.endpoint, x1, tol)) << p.name() << " box " << b << " point " << k;
      EXPECT_TRUE(In(e.displacement, x1 - x0, tol)) << p.name() << " box " << b << " point " << k;
      for (const Vec& s : samples) {
        EXPECT_TRUE(In(e.apriori, s, tol));
        EXPECT_TRUE(In(e.excursion, s - x0, tol));
      }
    }
  }
}

TEST(FlowEnclosure, ContainsReferencePendulumLike) {
  const auto p = MakePendulum();
  CheckContainment(*p, 0.05, 1.5, 0.1, 0.0, 1);
  CheckContainment(*p, 0.2, 1.5, 0.3, 0.1, 2);
  CheckContainment(*p, 0.01, 2.0, 1.0, 0.05, 3);  // large delta: substeps
}

TEST(FlowEnclosure, ContainsReferenceLinear) {
  const auto p = test::MakeE4();
  CheckContainment(*p, 0.1, 1.0, 0.2, 0.1, 4);
  CheckContainment(*p, 0.3, 2.0, 0.7, 0.2, 5);
  const auto e2 = test::MakeScalarLinear(0.5, "e2");
  CheckContainment(*e2, 0.1, 1.0, 0.5, 0.05, 6);
}

TEST(FlowEnclosure, LargeDeltaUsesSubsteps) {
  // x' = x / 2 + u over delta = 4: one piece cannot close (h Lip_f = 2 > 1), so pieces are used;
  // the endpoint contains the exact solution x(4) = e^2 x0 + 2 u (e^2 - 1).
  const auto p = test::MakeScalarLinear(0.5, "e2");
  IVec X(1);
  X << Interval(0.1, 0.2);
  IVec u(1);
  u << Interval(-0.25);
  const FlowEnclosure e = EncloseFlow(*p, X, u, Interval(4.0), Interval(0.0));
  ASSERT_TRUE(e.ok);
  EXPECT_GT(e.substeps, 1);
  const double e2 = std::exp(2.0);
  for (double x0 : {0.1, 0.15, 0.2}) {
    const double x4 = e2 * x0 - 0.5 * (e2 - 1.0);
    EXPECT_LE(e.endpoint[0].lower(), x4);
    EXPECT_GE(e.endpoint[0].upper(), x4);
  }
  EXPECT_LT(Width(e.endpoint[0]), 2.0 * e2 * 0.1);
}

TEST(FlowEnclosure, DisplacementWidthIsOrderWidthTimesDeltaPlusDeltaSquared) {
  const auto p = MakePendulum();
  double worst = 0.0;
  for (double w : {1e-1, 1e-2, 1e-3})
    for (double delta : {1e-1, 1e-2}) {
      IVec X(2);
      X << Interval(0.7 - w / 2, 0.7 + w / 2), Interval(-0.3 - w / 2, -0.3 + w / 2);
      IVec u(1);
      u << Interval(-0.5);
      const FlowEnclosure e = EncloseFlow(*p, X, u, Interval(delta), Interval(0.0));
      ASSERT_TRUE(e.ok);
      const double ratio = flow::MaxWidth(e.displacement) / (w * delta + delta * delta);
      worst = std::max(worst, ratio);
      // The endpoint is no wider than X plus O(w delta + delta^2).
      EXPECT_LE(flow::MaxWidth(e.endpoint), w + 10.0 * (w * delta + delta * delta));
    }
  EXPECT_LT(worst, 10.0);
  // Without the second-order term the width would be O(w + delta): w = 1e-3, delta = 1e-2 gives
  // a ratio near 1e-3 / 1.1e-4 ~ 9 for a first-order form on X; the form used stays near 2.
}

TEST(FlowEnclosure, MeetKeepsTheEnclosedOperand) {
  EXPECT_EQ(flow::Meet(Interval::empty(), Interval(1.0, 2.0)).lower(), 1.0);
  EXPECT_TRUE(IsEmpty(flow::Meet(Interval(0.0, 1.0), Interval(2.0, 3.0))));
}

}  // namespace
}  // namespace fbv::bounds

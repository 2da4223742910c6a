// Built-in problems ni, e1 ... e5 and the registry: docs/theory.md section 8 values (E5 table: LTilde,
// gradient, w exact), decay rates, Clarke enclosures at kinks, cross-scalar containment.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bounds/decay.h"
#include "bounds/errors.h"
#include "clf/ni_problem.h"
#include "clf/registry.h"

namespace fbv::clf {
namespace {

using bounds::Interval;
using bounds::IVec;
using bounds::Vec;
using bounds::Mat;

Vec V(std::initializer_list<double> v) {
  Vec x(static_cast<int>(v.size()));
  int i = 0;
  for (double d : v) x[i++] = d;
  return x;
}

struct E5Row {
  Vec phi;
  double L;
  Vec grad;
  double w_exact;
};

std::vector<E5Row> E5Table() {  // docs/theory.md section 8, E5 (30-digit mpmath)
  return {{V({-1, 0.5, 0.2}), 0.8827864045, V({-1.6422291236, 0.8211145618, -1.4360679775}), 3.18137767415},
          {V({0.3, 0.4, -0.5}), 0.25, V({0, 0, -1}), 0.7},
          {V({1, 0, 1}), 1.0, V({0, 0, 2}), 2.0}};
}

TEST(BuiltinProblemsTest, E5TableValuesGradientsAndDecay) {
  for (const char* name : {"e5", "ni"}) {
    const auto p = MakeProblem(name);
    for (const E5Row& row : E5Table()) {
      const bounds::DecayPoint d = bounds::DecayAt(*p, row.phi);
      EXPECT_NEAR(d.clf.value, row.L, 1e-10) << name;
      ASSERT_EQ(d.clf.active_gradients.size(), 1u);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(d.clf.active_gradients[0][i], row.grad[i], 1e-9) << name;
      EXPECT_NEAR(d.w, row.w_exact, 1e-10) << name;
      EXPECT_TRUE(d.exact);
    }
  }
  // The first row exactly: LTilde = 5/4 + 2/25 - sqrt(5)/5.
  const auto p = MakeProblem("e5");
  EXPECT_NEAR(p->L(V({-1, 0.5, 0.2})), 1.25 + 0.08 - std::sqrt(5.0) / 5.0, 1e-15);
}

TEST(BuiltinProblemsTest, E1ToE4DecayRatesMatchClosedForms) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(-1.5, 1.5);
  const auto e1 = MakeProblem("e1"), e2 = MakeProblem("e2"), e3 = MakeProblem("e3"), e4 = MakeProblem("e4");
  for (int k = 0; k < 500; ++k) {
    const double x = U(rng), y = U(rng);
    if (std::abs(x) < 1e-9) continue;
    EXPECT_NEAR(bounds::DecayAt(*e1, V({x})).w, 2 * std::abs(x), 1e-14);
    EXPECT_NEAR(bounds::DecayAt(*e2, V({x})).w, 2 * std::abs(x) - x * x, 1e-14);
    EXPECT_NEAR(bounds::DecayAt(*e3, V({x})).w, 1.0, 1e-15);
    EXPECT_NEAR(bounds::DecayAt(*e4, V({x, y})).w, 2 * (std::abs(x) + std::abs(y)), 1e-14);
    EXPECT_NEAR(e4->L(V({x, y})), x * x + y * y, 1e-15);
  }
  EXPECT_EQ(bounds::DecayAt(*e3, V({0.0})).w, 0.0);  // w(0) = 0
  EXPECT_EQ(e1->defaults().S, 1.0);
  EXPECT_EQ(e1->defaults().s, 0.4);
  EXPECT_EQ(e1->defaults().delta, 0.1);
  EXPECT_EQ(e1->defaults().alpha, 0.1);
}

TEST(BuiltinProblemsTest, ClarkeEnclosuresAtKinks) {
  const auto e3 = MakeProblem("e3");
  IVec box(1);
  box[0] = Interval(-0.1, 0.2);
  const auto g = e3->EncloseGradients(box);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0][0].lower(), -1.0);
  EXPECT_EQ(g[0][0].upper(), 1.0);
  const Interval L = e3->EncloseL(box);
  EXPECT_EQ(L.lower(), 0.0);
  EXPECT_GE(L.upper(), 0.2);

  // NI at phi3 = 0 (all lambda minimise) and at rho = 0: the box gradient encloses the limits.
  const auto ni = MakeProblem("e5");
  IVec b3(3);
  b3 << Interval(0.5, 0.6), Interval(-0.1, 0.1), Interval(-0.01, 0.01);
  const auto gn = ni->EncloseGradients(b3);
  ASSERT_EQ(gn.size(), 1u);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    Vec x(3);
    for (int i = 0; i < 3; ++i) x[i] = b3[i].lower() + u01(rng) * (b3[i].upper() - b3[i].lower());
    for (const Vec& a : ni->EvalL(x).active_gradients)
      for (int i = 0; i < 3; ++i) EXPECT_TRUE(gn[0][i].lower() <= a[i] && a[i] <= gn[0][i].upper());
  }
  // phi3 = 0, rho > 0: two representative lambdas, D_theta L = 2 phi.theta_12 - 2 rho |theta3|.
  const bounds::ClfPoint kink = ni->EvalL(V({0.3, 0.4, 0.0}));
  EXPECT_EQ(kink.active_gradients.size(), 2u);
  EXPECT_NEAR(bounds::LowerDini(kink, V({0.1, -0.2, 0.7})), 2 * (0.03 - 0.08) - 2 * 0.5 * 0.7, 1e-15);
  // rho = 0: decay over the corners of U is -2|phi3| sqrt(2) (exact with the 16 representatives).
  EXPECT_NEAR(bounds::DecayAt(*ni, V({0, 0, 0.5})).w, 2 * 0.5 * std::sqrt(2.0), 1e-14);
}

TEST(BuiltinProblemsTest, EnclosuresContainDoubleValuesForEveryBuiltin) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-1.5, 1.5), logw(-8.0, -0.5), u01(0.0, 1.0);
  for (const std::string& name : BuiltinProblemNames()) {
    const auto p = MakeProblem(name);
    int failures = 0;
    for (int b = 0; b < 2000; ++b) {
      IVec box(p->n());
      for (int i = 0; i < p->n(); ++i) {
        const double c = U(rng), w = std::pow(10.0, logw(rng));
        box[i] = Interval(c - w, c + w);
      }
      const Interval L = p->EncloseL(box);
      const auto grads = p->EncloseGradients(box);
      for (int k = 0; k < 4; ++k) {
        Vec x(p->n());
        for (int i = 0; i < p->n(); ++i) x[i] = box[i].lower() + u01(rng) * (box[i].upper() - box[i].lower());
        const double l = p->L(x);
        const double sl = 1e-14 * (1 + std::abs(l));
        if (!(L.lower() <= l + sl && l - sl <= L.upper())) ++failures;
        if (name != "endi") {  // endi's gradients are checked in endi_test
          for (const Vec& g : p->EvalL(x).active_gradients) {
            bool found = false;
            for (const IVec& G : grads) {
              bool in = true;
              for (int i = 0; i < p->n(); ++i) in = in && G[i].lower() <= g[i] + 1e-12 && g[i] - 1e-12 <= G[i].upper();
              found = found || in;
            }
            if (!found) ++failures;
          }
        }
      }
    }
    EXPECT_EQ(failures, 0) << name;
  }
}

// NI's model-specific lower bounds, checked against independent double computations at sampled
// states (near the phi3 axis and the phi3 = 0 plane too): the exact w = max over u in U of
// -D_{f(x,u)} L (bang-bang, docs/theory.md 6.2: |c1| + |c2| at smooth points) and the finite-step rate
// of the best input on a 41 x 41 grid of U plus u = -c/|c|, each at least the certified bound.
TEST(BuiltinProblemsTest, NiFeedbackBoundsLieBelowTheTrueRates) {
  auto p = MakeProblem("e5");
  std::mt19937_64 gen(11);
  std::normal_distribution<double> n01;
  std::uniform_int_distribution<int> kind(0, 2);
  for (const double delta : {0.01, 0.1}) {
    int checked = 0;
    for (int k = 0; k < 3000; ++k) {
      Vec x(3);
      for (int i = 0; i < 3; ++i) x[i] = n01(gen);
      const int kk = kind(gen);
      if (kk == 1) x[0] *= 1e-7, x[1] *= 1e-7;  // near the phi3 axis
      if (kk == 2) x[2] *= 1e-7;                // near the phi3 = 0 plane
      IVec X(3);
      for (int i = 0; i < 3; ++i) X[i] = Interval(x[i]);
      const double L0 = p->L(x);
      const double rho = std::hypot(x[0], x[1]), a = std::abs(x[2]);
      const double w_ni = 2 * std::sqrt((rho - a) * (rho - a) + rho * rho * (2 * a - rho) * (2 * a - rho));
      EXPECT_LE(p->DecayRateLowerBound(X), w_ni * (1 + 1e-12) + 1e-300) << x.transpose();
      // Best finite-step rate over a grid of U, plus the feedback direction of the bound.
      double best = -1e300;
      const auto rate = [&](const Vec& u) { return -(p->L(x + delta * p->F(x, u)) - L0) / delta; };
      for (int i = 0; i <= 40; ++i)
        for (int j = 0; j <= 40; ++j) best = std::max(best, rate(Vec{{-1.0 + i / 20.0, -1.0 + j / 20.0}}));
      const bounds::ClfPoint cp = p->EvalL(x);
      for (const Vec& g : cp.active_gradients) {
        const Mat B = p->InputMatrix(x);
        Vec c = B.transpose() * g;
        if (c.norm() > 0) best = std::max(best, rate(Vec(-c / c.norm())));
      }
      const double bound = p->FiniteStepRateLowerBound(X, Interval(delta));
      EXPECT_LE(bound, best + 1e-9 * (1 + std::abs(best))) << x.transpose() << " delta " << delta;
      if (bound > 0) ++checked;
    }
    EXPECT_GT(checked, 1000) << "the bound is positive at most sampled states for delta " << delta;
  }
}

// The Hessian of ClosedFormProblem (a dual over the interval dual) only for models declaring a C^2
// CLF: E4's L = |x|^2 has the Hessian 2 I everywhere; E3 (|x|) and E5 (kinks) have none.
TEST(BuiltinProblemsTest, HessianOnlyForSmoothClfs) {
  IVec box2(2);
  box2 << Interval(-0.3, 0.7), Interval(0.2, 0.25);
  const auto H = MakeProblem("e4")->EncloseHessian(box2);
  ASSERT_TRUE(H.has_value());
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      EXPECT_EQ((*H)(i, j).lower(), i == j ? 2.0 : 0.0);
      EXPECT_EQ((*H)(i, j).upper(), i == j ? 2.0 : 0.0);
    }
  IVec box1(1);
  box1 << Interval(-0.1, 0.1);
  EXPECT_FALSE(MakeProblem("e3")->EncloseHessian(box1).has_value());
  IVec box3(3);
  box3 << Interval(0.1, 0.2), Interval(0.1, 0.2), Interval(0.1, 0.2);
  EXPECT_FALSE(MakeProblem("e5")->EncloseHessian(box3).has_value());
}

TEST(BuiltinProblemsTest, RegistryNamesAndErrors) {
  const auto names = BuiltinProblemNames();
  EXPECT_EQ(names.size(), 7u);
  for (const std::string& n : names) {
    const auto p = MakeProblem(n);
    EXPECT_EQ(p->name(), n);
    EXPECT_FALSE(p->description().empty());
    EXPECT_TRUE(p->control_affine());
    EXPECT_EQ(static_cast<int>(p->input_box().size()), p->m());
  }
  EXPECT_THROW(MakeProblem("nope"), bounds::UsageError);
  try {
    MakeProblem("nope");
  } catch (const bounds::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("nope"), std::string::npos);
  }
  EXPECT_TRUE(MakeProblem("endi")->has_exact_flow());
  EXPECT_FALSE(MakeProblem("ni")->has_exact_flow());
}

}  // namespace
}  // namespace fbv::clf

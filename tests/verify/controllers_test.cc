// Controllers: the structured (fast, thread-safe) paths against the general Ipopt paths and
// against independent references (a 41 x 41 u-grid for OBC, docs/theory.md 3.3; closed forms of E3,
// docs/theory.md 8).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "clf/registry.h"
#include "verify/controllers.h"

namespace fbv::verify {
namespace {

/// Random states per cross-check (the issue asks for at least 1,000).
constexpr int kStates = 1000;

Vec RandomInBall(std::mt19937_64& rng, int n, double R) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Vec g(n);
  for (int i = 0; i < n; ++i) g[i] = normal(rng);
  return R * std::pow(uniform(rng), 1.0 / n) * g.normalized();
}

double Tol(double v) { return 1e-7 * (1 + std::abs(v)); }

TEST(ControllersTest, EndiObcReductionMatchesIpopt) {
  const auto p = clf::MakeProblem("endi");
  ASSERT_TRUE(HasObcReduction(*p));
  std::mt19937_64 rng(11);
  int ipopt_better = 0, ipopt_worse = 0;
  for (int i = 0; i < kStates; ++i) {
    const Vec x = RandomInBall(rng, 5, 2.0);
    double vs = 0, vg = 0;
    const Vec us = ObcInput(*p, x, 0.25, SolverPath::kStructured, {}, &vs);
    const Vec ug = ObcInput(*p, x, 0.25, SolverPath::kGeneral, {}, &vg);
    // The reduction's value is L at its own input (up to the lambda search).
    EXPECT_NEAR(vs, p->L(x + 0.25 * p->F(x, us)), Tol(vs));
    ipopt_better += vg < vs - Tol(vs);
    ipopt_worse += vg > vs + Tol(vs);
  }
  // The reduction is a global search: Ipopt (local, multi-start) never beats it, and it finds the
  // same minimum on all but a few states (local minima of the non-convex objective).
  EXPECT_EQ(ipopt_better, 0);
  EXPECT_LE(ipopt_worse, kStates / 100) << "Ipopt stopped in a worse local minimum on " << ipopt_worse << " states";
}

TEST(ControllersTest, EndiObcReductionIsNoWorseThanA41x41Grid) {
  const auto p = clf::MakeProblem("endi");
  std::mt19937_64 rng(12);
  for (int i = 0; i < 300; ++i) {
    const Vec x = RandomInBall(rng, 5, 2.0);
    for (double delta : {0.25, 0.5}) {
      double vs = 0;
      ObcInput(*p, x, delta, SolverPath::kStructured, {}, &vs);
      double grid = std::numeric_limits<double>::infinity();
      for (int a = 0; a <= 40; ++a)
        for (int b = 0; b <= 40; ++b) {
          const Vec u = Eigen::Vector2d(-1 + a / 20.0, -1 + b / 20.0);
          grid = std::min(grid, p->L(x + delta * p->F(x, u)));
        }
      EXPECT_LE(vs, grid + Tol(grid)) << "x = " << x.transpose();
    }
  }
}

TEST(ControllersTest, BangBangMatchesIpoptForTheLinearInputProblem) {
  const auto p = clf::MakeProblem("endi");
  std::mt19937_64 rng(13);
  for (int i = 0; i < kStates; ++i) {
    const Vec x = RandomInBall(rng, 5, 2.0);
    const Vec g = RandomInBall(rng, 5, 3.0);
    double vs = 0, vg = 0;
    MinimizeLinearOverU(*p, x, g, SolverPath::kStructured, &vs);
    MinimizeLinearOverU(*p, x, g, SolverPath::kGeneral, &vg);
    // Bang-bang is the exact minimum of this LP; Ipopt's interior-point iterate stops just inside
    // the box (with the exact Hessian, relative gaps up to 7e-11 on 2,000 states), so it is never
    // better and agrees to 1e-6.
    EXPECT_LE(vs, vg + 1e-12 * (1 + std::abs(vs)));
    EXPECT_NEAR(vs, vg, 1e-6 * (1 + std::abs(vs)));
  }
}

/// DiA's aiming point and InfC's minimiser: structured descent against Ipopt on `count` states.
void CrossCheckSearches(const std::string& name, int count, double R, int* dia_mismatch,
                        int* infc_mismatch, int* dia_ipopt_better, int* infc_ipopt_better) {
  const auto p = clf::MakeProblem(name);
  std::mt19937_64 rng(14);
  for (int i = 0; i < count; ++i) {
    const Vec x = RandomInBall(rng, p->n(), R);
    double vs = 0, vg = 0;
    const Vec zs = DiniAimPoint(*p, x, 0.1, SolverPath::kStructured, 2, {}, &vs);
    DiniAimPoint(*p, x, 0.1, SolverPath::kGeneral, 2, {}, &vg);
    EXPECT_NEAR((zs - x).norm(), 0.1, 1e-12);
    *dia_mismatch += std::abs(vs - vg) > 1e-6 * (1 + std::abs(vs));
    *dia_ipopt_better += vg < vs - 1e-6 * (1 + std::abs(vs));
    double ws = 0, wg = 0;
    InfConvolutionPoint(*p, x, 0.1, SolverPath::kStructured, 2, {}, &ws);
    InfConvolutionPoint(*p, x, 0.1, SolverPath::kGeneral, 2, {}, &wg);
    *infc_mismatch += std::abs(ws - wg) > 1e-6 * (1 + std::abs(ws));
    *infc_ipopt_better += wg < ws - 1e-6 * (1 + std::abs(ws));
  }
}

TEST(ControllersTest, AimingPointAndInfConvolutionAgreeWithIpoptOnNiStates) {
  int dm = 0, im = 0, db = 0, ib = 0;
  CrossCheckSearches("ni", kStates, 1.5, &dm, &im, &db, &ib);
  EXPECT_LE(dm, kStates / 100) << dm << " of " << kStates << " DiA aiming points differ";
  EXPECT_LE(im, kStates / 100) << im << " of " << kStates << " inf-convolution values differ";
  EXPECT_LE(db, kStates / 200);
  EXPECT_LE(ib, kStates / 200);
}

TEST(ControllersTest, AimingPointAndInfConvolutionAgreeWithIpoptOnEndiStates) {
  int dm = 0, im = 0, db = 0, ib = 0;
  CrossCheckSearches("endi", kStates / 5, 1.5, &dm, &im, &db, &ib);
  EXPECT_LE(dm, kStates / 100) << dm << " of " << kStates / 5 << " DiA aiming points differ";
  EXPECT_LE(im, kStates / 100) << im << " of " << kStates / 5 << " inf-convolution values differ";
  EXPECT_LE(db, kStates / 200);
  EXPECT_LE(ib, kStates / 200);
}

// docs/theory.md section 8, E3 (L = |x|, delta = 0.1, alpha = 0.1).
TEST(ControllersTest, E3ClosedForms) {
  const auto p = clf::MakeProblem("e3");
  double v = 0;
  for (SolverPath path : {SolverPath::kStructured, SolverPath::kGeneral}) {
    Vec u = ObcInput(*p, Vec::Constant(1, 0.05), 0.1, path, {}, &v);
    EXPECT_NEAR(u[0], -0.5, 1e-6);
    EXPECT_NEAR(v, 0.0, 1e-6);
    u = ObcInput(*p, Vec::Constant(1, 0.5), 0.1, path, {}, &v);
    EXPECT_NEAR(u[0], -1.0, 1e-9);
    EXPECT_NEAR(v - 0.5, -0.1, 1e-9);
    const struct { double x, La, y, zeta; } cases[] = {
        {0.5, 0.495, 0.49, 1.0}, {0.005, 0.00125, 0.0, 0.5}, {-0.3, 0.295, -0.29, -1.0}};
    for (const auto& c : cases) {
      const Vec y = InfConvolutionPoint(*p, Vec::Constant(1, c.x), 0.1, path, 2, {}, &v);
      EXPECT_NEAR(v, c.La, 1e-7) << c.x;
      EXPECT_NEAR(y[0], c.y, 1e-5) << c.x;
      EXPECT_NEAR((c.x - y[0]) / 0.01, c.zeta, 1e-3) << c.x;
    }
    const Vec z = DiniAimPoint(*p, Vec::Constant(1, 0.5), 0.0125, path, 2, {}, &v);
    EXPECT_NEAR(z[0], 0.4875, 1e-12);
  }
  auto dia = MakeController(*p, Method::kDia, {0.1, 0.0125, 0.1});
  EXPECT_EQ(dia->Compute(Vec::Constant(1, 0.5)).u[0], -1.0);
}

TEST(ControllersTest, ParseMethodRejectsUnknownNames) {
  EXPECT_EQ(ParseMethod("OBC"), Method::kObc);
  EXPECT_EQ(ParseMethod("dia"), Method::kDia);
  EXPECT_EQ(ParseMethod("infc"), Method::kInfc);
  EXPECT_ANY_THROW(ParseMethod("mpc"));
}

}  // namespace
}  // namespace fbv::verify

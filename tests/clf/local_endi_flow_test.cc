// ENDI one-period enclosure (bounds/flow/flow_enclosure.h, docs/theory.md 10.5 (d)): the
// closed-form path (exact flow of docs/theory.md 6.4 at q = 0 plus the Gronwall ball) and the
// Taylor path contain the reference solutions (odeint at 1e-13, piecewise-constant q of norm
// <= qbar) at random points of random boxes; the closed form is at least as tight.
#include <gtest/gtest.h>

#include <boost/numeric/odeint.hpp>
#include <random>

#include "tests/clf/local_endi_flow.h"

namespace fbv {
namespace {

using bounds::Interval;
using bounds::IVec;
using bounds::Vec;

Vec Reference(const bounds::Problem& p, const Vec& x0, const Vec& u, const std::vector<Vec>& q, double delta) {
  using namespace boost::numeric::odeint;
  using State = std::vector<double>;
  State x(x0.data(), x0.data() + x0.size());
  const int k = static_cast<int>(q.size());
  const double h = delta / k;
  for (int i = 0; i < k; ++i) {
    const Vec qi = q[i];
    auto rhs = [&](const State& s, State& ds, double) {
      const Vec f = p.F(Eigen::Map<const Vec>(s.data(), s.size()), u) + qi;
      for (int j = 0; j < f.size(); ++j) ds[j] = f[j];
    };
    integrate_adaptive(make_controlled(1e-13, 1e-13, runge_kutta_dopri5<State>()), rhs, x, i * h,
                       (i + 1) * h, h / 50);
  }
  return Eigen::Map<const Vec>(x.data(), x.size());
}

bool In(const IVec& box, const Vec& v, double tol) {
  for (int i = 0; i < v.size(); ++i)
    if (!(v[i] >= box[i].lower() - tol && v[i] <= box[i].upper() + tol)) return false;
  return true;
}

TEST(LocalEndiFlow, ClosedFormAndTaylorContainReference) {
  const test::EndiWithClosedFormFlow p;
  ASSERT_NE(bounds::FindCapability<bounds::flow::ClosedFormFlow>(p), nullptr);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  double closed_width = 0.0, taylor_width = 0.0;
  for (int b = 0; b < 30; ++b) {
    const double delta = b % 2 ? 0.25 : 0.5, qbar = b % 3 ? 0.05 : 0.0;
    IVec X(5);
    for (int i = 0; i < 5; ++i) {
      const double c = 0.6 * uni(rng), r = 0.02 * (1.5 + uni(rng));
      X[i] = Interval(c - r, c + r);
    }
    IVec u(2);
    Vec ud(2);
    for (int j = 0; j < 2; ++j) ud[j] = uni(rng), u[j] = Interval(ud[j]);
    const auto closed = bounds::flow::EncloseFlow(p, X, u, Interval(delta), Interval(qbar));
    bounds::flow::FlowOptions taylor_only;
    taylor_only.use_closed_form = false;
    const auto taylor = bounds::flow::EncloseFlow(p, X, u, Interval(delta), Interval(qbar), taylor_only);
    ASSERT_TRUE(closed.ok && taylor.ok);
    EXPECT_TRUE(closed.closed_form);
    closed_width += bounds::flow::MaxWidth(closed.displacement);
    taylor_width += bounds::flow::MaxWidth(taylor.displacement);
    for (int k = 0; k < 6; ++k) {
      Vec x0(5);
      for (int i = 0; i < 5; ++i) x0[i] = X[i].lower() + (0.5 + 0.5 * uni(rng)) * bounds::Width(X[i]);
      std::vector<Vec> q(4);
      for (auto& qi : q) {
        qi = Vec(5);
        for (int i = 0; i < 5; ++i) qi[i] = uni(rng);
        qi *= qbar / qi.norm();
      }
      const Vec x1 = Reference(p, x0, ud, q, delta);
      const double tol = 1e-9;
      EXPECT_TRUE(In(closed.endpoint, x1, tol)) << "box " << b;
      EXPECT_TRUE(In(closed.displacement, x1 - x0, tol)) << "box " << b;
      EXPECT_TRUE(In(taylor.endpoint, x1, tol)) << "box " << b;
      EXPECT_TRUE(In(taylor.displacement, x1 - x0, tol)) << "box " << b;
    }
  }
  EXPECT_LE(closed_width, taylor_width * (1.0 + 1e-12));
}

}  // namespace
}  // namespace fbv

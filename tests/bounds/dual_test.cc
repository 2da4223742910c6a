// Forward-mode duals (bounds/dual.h): interval gradient enclosures contain high-precision (MPFR,
// 200 bits) gradients at random points; double gradients match analytic ones; Clarke hulls at kinks.
#include "bounds/dual.h"

#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <string>

#include "tests/test_utilities/mpfr_oracle.h"

namespace fbv::bounds {
namespace {

using test::Mpfr;
constexpr mpfr_prec_t kBits = 200;

/// One unary primitive: the dual version and its MPFR value and derivative.
struct Primitive {
  std::string name;
  std::function<Dual<Interval, 2>(const Dual<Interval, 2>&)> dual;
  std::function<Dual<FastInterval, 2>(const Dual<FastInterval, 2>&)> fast;
  std::function<Dual<double, 2>(const Dual<double, 2>&)> dbl;
  std::function<void(mpfr_ptr, mpfr_srcptr)> value;       // u(a)
  std::function<void(mpfr_ptr, mpfr_srcptr)> derivative;  // u'(a)
};

std::vector<Primitive> Primitives() {
  std::vector<Primitive> p;
  const auto R = MPFR_RNDN;
  p.push_back({"sin", [](const auto& a) { return sin(a); }, [](const auto& a) { return sin(a); },
               [](const auto& a) { return sin(a); }, [=](mpfr_ptr r, mpfr_srcptr a) { mpfr_sin(r, a, R); },
               [=](mpfr_ptr r, mpfr_srcptr a) { mpfr_cos(r, a, R); }});
  p.push_back({"cos", [](const auto& a) { return cos(a); }, [](const auto& a) { return cos(a); },
               [](const auto& a) { return cos(a); }, [=](mpfr_ptr r, mpfr_srcptr a) { mpfr_cos(r, a, R); },
               [=](mpfr_ptr r, mpfr_srcptr a) { mpfr_sin(r, a, R); mpfr_neg(r, r, R); }});
  p.push_back({"tan", [](const auto& a) { return tan(a); }, [](const auto& a) { return tan(a); },
               [](const auto& a) { return tan(a); }, [=](mpfr_ptr r, mpfr_srcptr a) { mpfr_tan(r, a, R); },
               [=](mpfr_ptr r, mpfr_srcptr a) { mpfr_sec(r, a, R); mpfr_sqr(r, r, R); }});
  p.push_back({"exp", [](const auto& a) { return exp(a); }, [](const auto& a) { return exp(a); },
               [](const auto& a) { return exp(a); }, [=](mpfr_ptr r, mpfr_srcptr a) { mpfr_exp(r, a, R); },
               [=](mpfr_ptr r, mpfr_srcptr a) { mpfr_exp(r, a, R); }});
  p.push_back({"log", [](const auto& a) { return log(a); }, [](const auto& a) { return log(a); },
               [](const auto& a) { return log(a); }, [=](mpfr_ptr r, mpfr_srcptr a) { mpfr_log(r, a, R); },
               [=](mpfr_ptr r, mpfr_srcptr a) { mpfr_ui_div(r, 1, a, R); }});
  p.push_back({"sqrt", [](const auto& a) { return sqrt(a); }, [](const auto& a) { return sqrt(a); },
               [](const auto& a) { return sqrt(a); }, [=](mpfr_ptr r, mpfr_srcptr a) { mpfr_sqrt(r, a, R); },
               [=](mpfr_ptr r, mpfr_srcptr a) { mpfr_rec_sqrt(r, a, R); mpfr_div_ui(r, r, 2, R); }});
  p.push_back({"atan", [](const auto& a) { return atan(a); }, [](const auto& a) { return atan(a); },
               [](const auto& a) { return atan(a); }, [=](mpfr_ptr r, mpfr_srcptr a) { mpfr_atan(r, a, R); },
               [=](mpfr_ptr r, mpfr_srcptr a) { mpfr_sqr(r, a, R); mpfr_add_ui(r, r, 1, R); mpfr_ui_div(r, 1, r, R); }});
  p.push_back({"tanh", [](const auto& a) { return tanh(a); }, [](const auto& a) { return tanh(a); },
               [](const auto& a) { return tanh(a); }, [=](mpfr_ptr r, mpfr_srcptr a) { mpfr_tanh(r, a, R); },
               [=](mpfr_ptr r, mpfr_srcptr a) { mpfr_sech(r, a, R); mpfr_sqr(r, r, R); }});
  p.push_back({"Square", [](const auto& a) { return Square(a); }, [](const auto& a) { return Square(a); },
               [](const auto& a) { return Square(a); }, [=](mpfr_ptr r, mpfr_srcptr a) { mpfr_sqr(r, a, R); },
               [=](mpfr_ptr r, mpfr_srcptr a) { mpfr_mul_ui(r, a, 2, R); }});
  p.push_back({"pow3", [](const auto& a) { return pow(a, 3); }, [](const auto& a) { return pow(a, 3); },
               [](const auto& a) { return pow(a, 3); }, [=](mpfr_ptr r, mpfr_srcptr a) { mpfr_pow_ui(r, a, 3, R); },
               [=](mpfr_ptr r, mpfr_srcptr a) { mpfr_sqr(r, a, R); mpfr_mul_ui(r, r, 3, R); }});
  p.push_back({"reciprocal", [](const auto& a) { return 1.0 / a; }, [](const auto& a) { return 1.0 / a; },
               [](const auto& a) { return 1.0 / a; }, [=](mpfr_ptr r, mpfr_srcptr a) { mpfr_ui_div(r, 1, a, R); },
               [=](mpfr_ptr r, mpfr_srcptr a) { mpfr_sqr(r, a, R); mpfr_ui_div(r, 1, r, R); mpfr_neg(r, r, R); }});
  return p;
}

/// The inner function a(x, y) = x (y + 1), so g = u(a) has grad u'(a) (y + 1, x).
template <typename D>
D Inner(const D& x, const D& y) {
  return x * (y + 1.0);
}

struct Reference {
  Mpfr value{kBits}, gx{kBits}, gy{kBits};
};

void ReferenceAt(const Primitive& p, double x, double y, Reference* ref) {
  Mpfr mx(kBits, x), my(kBits, y), a(kBits), d(kBits), t(kBits);
  mpfr_add_ui(t.get(), my.get(), 1, MPFR_RNDN);
  mpfr_mul(a.get(), mx.get(), t.get(), MPFR_RNDN);  // exact at 200 bits
  p.value(ref->value.get(), a.get());
  p.derivative(d.get(), a.get());
  mpfr_mul(ref->gx.get(), d.get(), t.get(), MPFR_RNDN);
  mpfr_mul(ref->gy.get(), d.get(), mx.get(), MPFR_RNDN);
}

constexpr int kBoxes = 4000;
constexpr int kPointsPerBox = 4;

TEST(DualTest, IntervalGradientsContainMpfrGradientsOnRandomBoxes) {
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> centre(0.1, 0.8), width(0.0, 0.05), unit(0.0, 1.0);
  for (const Primitive& p : Primitives()) {
    int failures = 0, checked = 0;
    for (int b = 0; b < kBoxes; ++b) {
      const double cx = centre(rng), cy = centre(rng), wx = b % 4 == 0 ? 0.0 : width(rng), wy = width(rng);
      const Interval X(cx, cx + wx), Y(cy, cy + wy);
      using D = Dual<Interval, 2>;
      const D g = p.dual(Inner(D::Variable(X, 0), D::Variable(Y, 1)));
      for (int k = 0; k < kPointsPerBox; ++k) {
        const double x = k == 0 ? cx : cx + wx * unit(rng), y = k == 0 ? cy : cy + wy * unit(rng);
        Reference ref;
        ReferenceAt(p, x, y, &ref);
        ++checked;
        const bool ok = ref.value.InsideOf(g.v.lower(), g.v.upper()) && ref.gx.InsideOf(g.d[0].lower(), g.d[0].upper()) &&
                        ref.gy.InsideOf(g.d[1].lower(), g.d[1].upper());
        if (!ok && ++failures <= 3)
          ADD_FAILURE() << p.name << " at (" << x << ", " << y << "): d/dx " << ref.gx.ToDouble() << " vs ["
                        << g.d[0].lower() << ", " << g.d[0].upper() << "]";
      }
    }
    EXPECT_EQ(failures, 0) << p.name;
    std::printf("[ dual ] %-10s %d points, %d containment failures\n", p.name.c_str(), checked, failures);
  }
}

TEST(DualTest, FastIntervalDualsMatchIntervalDualsInsideUpwardScope) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> centre(0.1, 0.8), width(0.0, 0.05);
  for (const Primitive& p : Primitives()) {
    for (int b = 0; b < 500; ++b) {
      const double cx = centre(rng), cy = centre(rng), wx = width(rng), wy = width(rng);
      using D = Dual<Interval, 2>;
      const D g = p.dual(Inner(D::Variable(Interval(cx, cx + wx), 0), D::Variable(Interval(cy, cy + wy), 1)));
      Reference ref;
      ReferenceAt(p, cx, cy, &ref);
      UpwardScope scope;
      using F = Dual<FastInterval, 2>;
      const F f = p.fast(Inner(F::Variable(FastInterval(cx, cx + wx), 0), F::Variable(FastInterval(cy, cy + wy), 1)));
      ASSERT_TRUE(ref.gx.InsideOf(f.d[0].lower(), f.d[0].upper())) << p.name;
      ASSERT_TRUE(ref.gy.InsideOf(f.d[1].lower(), f.d[1].upper())) << p.name;
      // Same operations, same rounding: the same enclosure.
      EXPECT_EQ(f.d[0].lower(), g.d[0].lower()) << p.name;
      EXPECT_EQ(f.d[0].upper(), g.d[0].upper()) << p.name;
    }
  }
}

TEST(DualTest, DoubleGradientsMatchMpfrGradients) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> centre(0.1, 0.8);
  for (const Primitive& p : Primitives()) {
    double worst = 0.0;
    for (int k = 0; k < 2000; ++k) {
      const double x = centre(rng), y = centre(rng);
      using D = Dual<double, 2>;
      const D g = p.dbl(Inner(D::Variable(x, 0), D::Variable(y, 1)));
      Reference ref;
      ReferenceAt(p, x, y, &ref);
      const double ex = ref.gx.ToDouble(), ey = ref.gy.ToDouble();
      worst = std::max({worst, std::abs(g.d[0] - ex) / (1.0 + std::abs(ex)), std::abs(g.d[1] - ey) / (1.0 + std::abs(ey))});
    }
    EXPECT_LT(worst, 1e-14) << p.name;
  }
}

TEST(DualTest, GradientAndJacobianHelpersOverDoubleAndInterval) {
  const auto f = [](const auto& v) { return sin(v[0]) * v[1] + Square(v[2]) / (v[0] + 2.0); };
  Eigen::VectorXd x(3);
  x << 0.3, -1.2, 0.7;
  const ValueGradient<double> g = Gradient(f, x);
  const ValueGradient<double> g3 = Gradient<3>(f, x);
  const double den = x[0] + 2.0;
  const double gx0 = std::cos(x[0]) * x[1] - x[2] * x[2] / (den * den);
  EXPECT_NEAR(g.gradient[0], gx0, 1e-15);
  EXPECT_NEAR(g.gradient[1], std::sin(x[0]), 1e-15);
  EXPECT_NEAR(g.gradient[2], 2.0 * x[2] / den, 1e-15);
  EXPECT_EQ(g.gradient, g3.gradient);
  EXPECT_DOUBLE_EQ(g.value, std::sin(x[0]) * x[1] + x[2] * x[2] / den);

  Eigen::Matrix<Interval, Eigen::Dynamic, 1> box(3);
  box << Interval(0.29, 0.31), Interval(-1.21, -1.19), Interval(0.69, 0.71);
  const ValueGradient<Interval> gi = Gradient<3>(f, box);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(gi.gradient[i].lower() <= g.gradient[i] && g.gradient[i] <= gi.gradient[i].upper());

  const auto h = [](const auto& v) {
    using D = std::decay_t<decltype(v[0])>;
    Eigen::Matrix<D, Eigen::Dynamic, 1> r(2);
    r[0] = v[0] * v[1];
    r[1] = exp(v[1]) - v[0];
    return r;
  };
  Eigen::VectorXd y(2);
  y << 2.0, 0.5;
  const ValueJacobian<double> J = Jacobian(h, y);
  EXPECT_DOUBLE_EQ(J.jacobian(0, 0), 0.5);
  EXPECT_DOUBLE_EQ(J.jacobian(0, 1), 2.0);
  EXPECT_DOUBLE_EQ(J.jacobian(1, 0), -1.0);
  EXPECT_NEAR(J.jacobian(1, 1), std::exp(0.5), 1e-15);
  Eigen::Matrix<Interval, Eigen::Dynamic, 1> yb(2);
  yb << Interval(2.0), Interval(0.5);
  const ValueJacobian<Interval> Ji = Jacobian<2>(h, yb);
  EXPECT_TRUE(Ji.jacobian(1, 1).lower() <= std::exp(0.5) && std::exp(0.5) <= Ji.jacobian(1, 1).upper());
  EXPECT_GT(Ji.jacobian(1, 1).upper() - Ji.jacobian(1, 1).lower(), 0.0);  // exp(0.5) is not a double
}

TEST(DualTest, KinksGiveTheClarkeHullOverIntervalsAndOneSideOverDouble) {
  using D = Dual<Interval, 2>;
  const D x = D::Variable(Interval(-1.0, 2.0), 0), y = D::Variable(Interval(0.5, 3.0), 1);
  const D a = abs(x);  // Clarke gradient of |x| at 0 is [-1, 1]
  EXPECT_EQ(a.d[0].lower(), -1.0);
  EXPECT_EQ(a.d[0].upper(), 1.0);
  EXPECT_EQ(a.v.lower(), 0.0);
  const D m = min(x, y);  // values overlap: hull of (1, 0) and (0, 1)
  EXPECT_EQ(m.d[0].lower(), 0.0);
  EXPECT_EQ(m.d[0].upper(), 1.0);
  EXPECT_EQ(m.d[1].lower(), 0.0);
  EXPECT_EQ(m.d[1].upper(), 1.0);
  const D M = max(x, y);
  EXPECT_EQ(M.d[0].upper(), 1.0);
  EXPECT_EQ(M.d[1].lower(), 0.0);
  const D sep = min(D::Variable(Interval(-3.0, -2.0), 0), y);  // certainly the first
  EXPECT_EQ(sep.d[0].lower(), 1.0);
  EXPECT_EQ(sep.d[1].upper(), 0.0);
  const D neg = abs(D::Variable(Interval(-3.0, -2.0), 0));
  EXPECT_EQ(neg.d[0].lower(), -1.0);
  EXPECT_EQ(neg.d[0].upper(), -1.0);

  using Dd = Dual<double, 1>;
  EXPECT_EQ(abs(Dd::Variable(0.0, 0)).d[0], 1.0);
  EXPECT_EQ(abs(Dd::Variable(-0.5, 0)).d[0], -1.0);
  EXPECT_EQ(min(Dd::Variable(1.0, 0), Dd(1.0)).d[0], 1.0);  // tie: first argument
}

// A piece whose derivative could not be enclosed (empty) stays in the Clarke hull of min, max and
// abs: dropping it (boost::numeric::hull returns the other operand) left a gradient enclosure
// without that piece's gradients, under the centred form.
TEST(DualTest, AnEmptyDerivativeIsNeverDroppedFromTheHull) {
  using D = Dual<Interval, 1>;
  D a(Interval(0.0, 1.0));
  a.d[0] = Interval::empty();
  const D y = D::Variable(Interval(0.5, 3.0), 0);
  EXPECT_TRUE(IsEmpty(min(a, y).d[0]));
  EXPECT_TRUE(IsEmpty(max(a, y).d[0]));
  D z(Interval(-1.0, 1.0));
  z.d[0] = Interval::empty();
  EXPECT_TRUE(IsEmpty(abs(z).d[0]));
}

TEST(DualTest, SqrtAtZeroNeverGivesAFiniteWrongDerivative) {
  using D = Dual<Interval, 1>;
  const D r = sqrt(D::Variable(Interval(0.0, 1.0), 0));
  EXPECT_FALSE(IsFinite(r.d[0]) && r.d[0].upper() < 1e300);
  const D l = log(D::Variable(Interval(0.0, 1.0), 0));
  EXPECT_FALSE(IsFinite(l.d[0]) && IsFinite(l.v));
}

}  // namespace
}  // namespace fbv::bounds

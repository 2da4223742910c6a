#include "clf/expression.h"

#include <gtest/gtest.h>
#include <mpfr.h>

#include <cfenv>
#include <cmath>
#include <random>
#include <regex>
#include <string>

#include "bounds/dual.h"
#include "bounds/errors.h"

namespace fbv::clf {
namespace {

using bounds::Interval;

/// Compiles `text` over inputs x1, x2, u with parameter a = 1/2.
struct Compiled {
  ExpressionCompiler c;
  Program p;
  explicit Compiled(const std::string& text, const SourceLocation& where = {"test.yaml", 3, 10}) {
    for (const char* n : {"x1", "x2", "u"}) c.DeclareInput(n, where);
    Constant a;
    EXPECT_TRUE(ParseDecimal("0.5", &a));
    c.DefineConstant("a", a, where);
    p = c.Compile({c.Parse(text, where)});
  }
  double At(double x1, double x2, double u) const { return p.Eval(std::vector<double>{x1, x2, u})[0]; }
  Interval Over(Interval x1, Interval x2, Interval u) const {
    return p.Eval(std::vector<Interval>{x1, x2, u})[0];
  }
};

/// True if the real number written in decimal `text` lies in [lo, hi] (MPFR at 2000 bits).
bool MpfrContains(const std::string& text, double lo, double hi) {
  mpfr_t v, b;
  mpfr_init2(v, 2000);
  mpfr_init2(b, 2000);
  mpfr_set_str(v, text.c_str(), 10, MPFR_RNDN);
  mpfr_set_d(b, lo, MPFR_RNDN);
  const bool above = mpfr_cmp(v, b) >= 0;
  mpfr_set_d(b, hi, MPFR_RNDN);
  const bool below = mpfr_cmp(v, b) <= 0;
  mpfr_clear(v);
  mpfr_clear(b);
  return above && below;
}

/// Expects `text` to fail with an InputError whose message matches "FILE:LINE:COL: <regex>".
void ExpectError(const std::string& text, int col, const std::string& pattern) {
  try {
    Compiled c(text, {"f.yaml", 7, 12});
    ADD_FAILURE() << "no error for '" << text << "'";
  } catch (const bounds::InputError& e) {
    EXPECT_EQ(e.file(), "f.yaml");
    EXPECT_EQ(e.line(), 7);
    EXPECT_EQ(e.col(), 12 + col) << text << ": " << e.what();
    EXPECT_TRUE(std::regex_search(e.what(), std::regex(pattern))) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("f.yaml:7:" + std::to_string(12 + col) + ": ", 0), 0u) << e.what();
  }
}

TEST(ParseDecimalTest, TenthIsEnclosedNotRounded) {
  Constant k;
  ASSERT_TRUE(ParseDecimal("0.1", &k));
  EXPECT_EQ(k.nearest, 0.1);
  EXPECT_LT(k.enclosure.lower(), k.enclosure.upper());
  EXPECT_EQ(std::nextafter(k.enclosure.lower(), 1.0), k.enclosure.upper());
  EXPECT_TRUE(MpfrContains("0.1", k.enclosure.lower(), k.enclosure.upper()));
  const Interval tenth = bounds::Exact(1, 10);
  EXPECT_EQ(k.enclosure.lower(), tenth.lower());
  EXPECT_EQ(k.enclosure.upper(), tenth.upper());
}

TEST(ParseDecimalTest, DyadicLiteralsArePoints) {
  for (const char* s : {"0.5", "2", "0.125", "1e3", "3.0", "1024.25", "6.25e-2"}) {
    Constant k;
    ASSERT_TRUE(ParseDecimal(s, &k)) << s;
    EXPECT_EQ(k.enclosure.lower(), k.enclosure.upper()) << s;
    EXPECT_EQ(k.nearest, std::strtod(s, nullptr)) << s;
  }
}

TEST(ParseDecimalTest, RandomDecimalsAreEnclosedTightly) {
  std::mt19937_64 rng(6);
  std::uniform_int_distribution<int> digit(0, 9), len(1, 25), exp10(-330, 300);
  for (int trial = 0; trial < 3000; ++trial) {
    std::string s;
    const int a = len(rng), b = len(rng) - 1;
    for (int i = 0; i < a; ++i) s += static_cast<char>('0' + digit(rng));
    if (b > 0) {
      s += '.';
      for (int i = 0; i < b; ++i) s += static_cast<char>('0' + digit(rng));
    }
    if (trial % 2 == 0) s += "e" + std::to_string(exp10(rng));
    Constant k;
    if (!ParseDecimal(s, &k)) {
      EXPECT_TRUE(std::isinf(std::strtod(s.c_str(), nullptr)) ||
                  std::strtod(s.c_str(), nullptr) > 1e308) << s;
      continue;
    }
    EXPECT_TRUE(MpfrContains(s, k.enclosure.lower(), k.enclosure.upper())) << s;
    EXPECT_LE(k.enclosure.lower(), k.nearest);
    EXPECT_LE(k.nearest, k.enclosure.upper());
    // Tight: at most one ulp wide.
    EXPECT_LE(k.enclosure.upper(), std::nextafter(k.enclosure.lower(), INFINITY)) << s;
  }
}

TEST(ParseDecimalTest, RejectsMalformedAndInfinite) {
  Constant k;
  for (const char* s : {"", ".", "1e", "1e+", "1.2.3", "-1", "1x", "1e999", "inf", "nan", "0x10"})
    EXPECT_FALSE(ParseDecimal(s, &k)) << s;
  ASSERT_TRUE(ParseDecimal("1e-400", &k));  // underflow is enclosed, not an error
  EXPECT_EQ(k.enclosure.lower(), 0.0);
  EXPECT_GT(k.enclosure.upper(), 0.0);
}

TEST(ExpressionTest, PendulumDynamicsAndClf) {
  const Compiled f("-a*sin(x1) + u");
  EXPECT_DOUBLE_EQ(f.At(0.3, 0.0, 0.25), -0.5 * std::sin(0.3) + 0.25);
  const Compiled l("x1^2 + x1*x2 + x2^2");
  EXPECT_DOUBLE_EQ(l.At(0.3, -1.25, 0), 0.09 - 0.375 + 1.5625);
  const Interval box = l.Over(Interval(0.25, 0.5), Interval(-1.5, -1.0), Interval(0.0));
  // Natural interval extension: x1^2 in [1/16, 1/4], x1*x2 in [-3/4, -1/4], x2^2 in [1, 9/4].
  EXPECT_EQ(box.lower(), 0.0625 - 0.75 + 1.0);
  EXPECT_EQ(box.upper(), 0.25 - 0.25 + 2.25);
}

TEST(ExpressionTest, PrecedenceAndAssociativity) {
  EXPECT_EQ(Compiled("-x1^2").At(3, 0, 0), -9.0);
  EXPECT_EQ(Compiled("2^-1").At(0, 0, 0), 0.5);
  EXPECT_EQ(Compiled("x1^(-2)").At(2, 0, 0), 0.25);
  EXPECT_EQ(Compiled("1 - 2 - 3").At(0, 0, 0), -4.0);
  EXPECT_EQ(Compiled("8 / 4 / 2").At(0, 0, 0), 1.0);
  EXPECT_EQ(Compiled("2 * 3^2").At(0, 0, 0), 18.0);
  EXPECT_EQ(Compiled("--x1").At(5, 0, 0), 5.0);
  EXPECT_EQ(Compiled("+x1 - -x2").At(5, 2, 0), 7.0);
  EXPECT_EQ(Compiled("(x1 + x2) * u").At(1, 2, 3), 9.0);
  EXPECT_EQ(Compiled("x1^0").At(7, 0, 0), 1.0);
  EXPECT_EQ(Compiled(".5e1 + 3.").At(0, 0, 0), 8.0);
}

TEST(ExpressionTest, FunctionsMatchLibm) {
  const double x = 0.7, y = -0.4;
  EXPECT_DOUBLE_EQ(Compiled("sin(x1)*cos(x2) + tan(x1) - exp(x2) + log(x1) + sqrt(x1)").At(x, y, 0),
                   std::sin(x) * std::cos(y) + std::tan(x) - std::exp(y) + std::log(x) + std::sqrt(x));
  EXPECT_DOUBLE_EQ(Compiled("abs(x2) + atan(x2) + tanh(x1)").At(x, y, 0),
                   std::abs(y) + std::atan(y) + std::tanh(x));
  EXPECT_EQ(Compiled("min(x1, x2, u)").At(3, -2, 1), -2.0);
  EXPECT_EQ(Compiled("max(x1, x2, u, 4)").At(3, -2, 1), 4.0);
  EXPECT_DOUBLE_EQ(Compiled("2*pi").At(0, 0, 0), 2 * M_PI);
}

TEST(ExpressionTest, DecimalLiteralsAreEnclosedInIntervalEvaluation) {
  // 0.1 * 10 - 1 is 0 for reals; the double 0.1 would give 5.55e-17 exactly, not 0.
  const Compiled c("0.1 * 10 - 1 + x1");
  const Interval r = c.Over(Interval(0.0), Interval(0.0), Interval(0.0));
  EXPECT_LE(r.lower(), 0.0);
  EXPECT_GE(r.upper(), 0.0);
  EXPECT_LT(r.upper() - r.lower(), 1e-15);
  // Folded constants keep the enclosure: 1/3 is an interval, not a point.
  const Compiled third("1/3 + x1");
  const Interval t = third.Over(Interval(0.0), Interval(0.0), Interval(0.0));
  EXPECT_LT(t.lower(), t.upper());
  EXPECT_LE(t.lower() * 3.0, 1.0);
  EXPECT_GE(t.upper() * 3.0, 1.0);
}

TEST(ExpressionTest, IntervalEnclosesSampledValues) {
  const char* texts[] = {"x1^2 + x1*x2 + x2^2", "-a*sin(x1) + u", "min(abs(x1 - x2), 0.3) * exp(u)",
                         "sqrt(x1^2 + x2^2 + 1) / (2 + cos(u))", "atan(x1/3) - tanh(x2*u)^3"};
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (const char* text : texts) {
    const Compiled c(text);
    const Interval x1(-0.5, 0.75), x2(0.25, 1.5), u(-1.0, 1.0);
    const Interval e = c.Over(x1, x2, u);
    ASSERT_TRUE(bounds::IsFinite(e)) << text;
    EXPECT_LT(e.upper() - e.lower(), 50.0) << text;
    for (int k = 0; k < 500; ++k) {
      const double a = -0.5 + 1.25 * U(rng), b = 0.25 + 1.25 * U(rng), v = -1 + 2 * U(rng);
      const double d = c.At(a, b, v);
      EXPECT_LE(e.lower(), d) << text;
      EXPECT_GE(e.upper(), d) << text;
    }
  }
}

TEST(ExpressionTest, FastIntervalMatchesInterval) {
  const Compiled c("x1^2 * sin(x2) - exp(u) / (3 + x1^4) + 0.1");
  const std::vector<Interval> box{Interval(-0.5, 0.75), Interval(0.25, 1.5), Interval(-1.0, 1.0)};
  const Interval slow = c.p.Eval(box)[0];
  Interval fast;
  {
    bounds::UpwardScope upward;
    std::vector<bounds::FastInterval> fb;
    for (const Interval& b : box) fb.push_back(bounds::ToFast(b));
    fast = bounds::ToInterval(c.p.Eval(fb)[0]);
  }
  EXPECT_EQ(slow.lower(), fast.lower());
  EXPECT_EQ(slow.upper(), fast.upper());
}

TEST(ExpressionTest, DualGradientsMatchCentralDifferences) {
  using D = bounds::Dual<double, bounds::kDynamic>;
  using DI = bounds::Dual<Interval, bounds::kDynamic>;
  const Compiled c("x1^3 * x2 - sin(x1*u) + sqrt(1 + x2^2) / (2 + u) + 0.1*x1");
  const std::vector<double> x{0.4, -0.7, 0.3};
  std::vector<D> xd;
  std::vector<DI> xi;
  for (int i = 0; i < 3; ++i) {
    xd.push_back(D::Variable(x[i], i, 3));
    xi.push_back(DI::Variable(Interval(x[i] - 1e-3, x[i] + 1e-3), i, 3));
  }
  const D y = c.p.Eval(xd)[0];
  const DI yi = c.p.Eval(xi)[0];
  EXPECT_DOUBLE_EQ(y.v, c.At(x[0], x[1], x[2]));
  for (int i = 0; i < 3; ++i) {
    std::vector<double> hi = x, lo = x;
    const double h = 1e-6;
    hi[i] += h;
    lo[i] -= h;
    const double fd = (c.p.Eval(hi)[0] - c.p.Eval(lo)[0]) / (2 * h);
    EXPECT_NEAR(y.d[i], fd, 1e-7) << i;
    EXPECT_LE(yi.d[i].lower(), y.d[i]);
    EXPECT_GE(yi.d[i].upper(), y.d[i]);
    EXPECT_LT(bounds::Width(yi.d[i]), 0.05);
  }
}

TEST(ExpressionTest, PowerZeroIsOneOnEveryBox) {
  // Issue 11: [0, 0]^0 was empty (Boost's pow), so the valid CLF x^2 + x^0 - 1 was rejected.
  const Compiled c("x1^0 + x2^1");
  for (const Interval x : {Interval(0.0), Interval(-1.0, 1.0), Interval(0.0, 2.0), Interval(-3.0, -2.0)}) {
    const Interval v = c.Over(x, Interval(0.0), Interval(0.0));
    EXPECT_EQ(v.lower(), 1.0) << x.lower() << " " << x.upper();
    EXPECT_EQ(v.upper(), 1.0) << x.lower() << " " << x.upper();
    const Interval vf = [&] {
      bounds::UpwardScope up;
      const std::vector<bounds::FastInterval> in{bounds::ToFast(x), bounds::FastInterval(0.0), bounds::FastInterval(0.0)};
      return bounds::ToInterval(c.p.Eval(in)[0]);
    }();
    EXPECT_EQ(vf.lower(), 1.0);
    EXPECT_EQ(vf.upper(), 1.0);
  }
  // Gradients: d/dx x^0 = 0 and d/dx x^1 = 1 also at x = 0 (x^1's derivative uses x^0).
  using DI = bounds::Dual<Interval, bounds::kDynamic>;
  const std::vector<DI> at0{DI::Variable(Interval(0.0), 0, 3), DI::Variable(Interval(0.0), 1, 3), DI(Interval(0.0))};
  const DI g = c.p.Eval(at0)[0];
  EXPECT_EQ(g.v.lower(), 1.0);
  EXPECT_EQ(g.v.upper(), 1.0);
  EXPECT_EQ(g.d[0].lower(), 0.0);
  EXPECT_EQ(g.d[0].upper(), 0.0);
  EXPECT_EQ(g.d[1].lower(), 1.0);
  EXPECT_EQ(g.d[1].upper(), 1.0);
  EXPECT_EQ(Compiled("x1^0").At(0, 0, 0), 1.0);
}

TEST(ExpressionTest, NegativePowersAreEmptyWhereZeroMayBeInTheBase) {
  // bounds/interval.h: pow(x, -n) is empty when 0 may be in x. Boost's pow gave [1, inf] for
  // [0, 1]^-1, so min(x1^-1, 5) was [1, 5] on a box where x1^-1 is undefined at 0.
  EXPECT_TRUE(bounds::IsEmpty(Compiled("min(x1^-1, 5)").Over(Interval(0.0, 1.0), Interval(0.0), Interval(0.0))));
  EXPECT_TRUE(bounds::IsEmpty(Compiled("x1^-2").Over(Interval(-1.0, 1.0), Interval(0.0), Interval(0.0))));
  const Interval v = Compiled("x1^-2").Over(Interval(1.0, 2.0), Interval(0.0), Interval(0.0));
  EXPECT_EQ(v.lower(), 0.25);
  EXPECT_EQ(v.upper(), 1.0);
  using DI = bounds::Dual<Interval, bounds::kDynamic>;
  const DI g = Compiled("x1^-1").p.Eval(std::vector<DI>{DI::Variable(Interval(-1.0, 1.0), 0, 3), DI(Interval(0.0)), DI(Interval(0.0))})[0];
  EXPECT_TRUE(bounds::IsEmpty(g.v));
}

TEST(ExpressionTest, ExpNearOverflowIsFinite) {
  // Issue 11: exp(709.78) = 1.79282e308 < DBL_MAX = 1.79769e308 must be finite, as a folded
  // constant and over a point (it was at the base commit too: a pinning test).
  const Compiled c("exp(709.78) * 0 + x1");
  EXPECT_EQ(c.At(1, 0, 0), 1.0);
  const Interval e = Compiled("exp(x1)").Over(Interval(709.78), Interval(0.0), Interval(0.0));
  EXPECT_TRUE(bounds::IsFinite(e));
  // mpmath (dps 40): exp(mpf(709.78)); 709.78 is the double nearest 709.78, as the parser gives it.
  EXPECT_TRUE(MpfrContains("1.792822794394515620908412539348977108989e308", e.lower(), e.upper()));
  // Beyond log(DBL_MAX) the value is not a double: still rejected.
  ExpectError("exp(709.79)", 0, "undefined or not finite");
}

TEST(ExpressionTest, KinksGiveClarkeHullsOverIntervals) {
  using DI = bounds::Dual<Interval, bounds::kDynamic>;
  const Compiled c("abs(x1) + max(x2, u)");
  const std::vector<DI> box{DI::Variable(Interval(-0.5, 0.5), 0, 3), DI::Variable(Interval(0.0, 1.0), 1, 3),
                            DI::Variable(Interval(0.5, 2.0), 2, 3)};
  const DI y = c.p.Eval(box)[0];
  EXPECT_EQ(y.d[0].lower(), -1.0);
  EXPECT_EQ(y.d[0].upper(), 1.0);
  EXPECT_EQ(y.d[1].lower(), 0.0);
  EXPECT_EQ(y.d[1].upper(), 1.0);
  EXPECT_EQ(y.d[2].lower(), 0.0);
  EXPECT_EQ(y.d[2].upper(), 1.0);
}

TEST(ExpressionTest, IdenticalSubexpressionsAreShared) {
  ExpressionCompiler c;
  c.DeclareInput("x", {});
  const auto a = c.Parse("sin(x)^2 + cos(x)^2", {});
  const int before = c.num_nodes();
  const auto b = c.Parse("sin(x)^2 + cos(x)^2", {});
  EXPECT_EQ(a, b);
  EXPECT_EQ(c.num_nodes(), before);
  const Program p = c.Compile({a, b});
  EXPECT_EQ(p.code().size(), 5u);  // sin, cos, two squares, one sum: nothing twice
  EXPECT_EQ(p.constants().size(), 0u);
  EXPECT_DOUBLE_EQ(p.Eval(std::vector<double>{0.3})[1], 1.0);
}

TEST(ExpressionTest, EvalLateRecomputesOnlyTheLateInputs) {
  ExpressionCompiler c;
  c.DeclareInput("x", {});
  c.DeclareInput("lam", {});
  const auto g = c.Parse("x^2 + exp(x) * cos(lam) - sin(x)*lam", {});
  const Program p = c.Compile({g}, {false, true});
  EXPECT_EQ(p.num_early(), 3);  // x^2, exp(x), sin(x); everything else reads lam
  std::vector<double> work;
  double full = 0.0, late = 0.0;
  const double in1[] = {0.7, 0.2}, in2[] = {0.7, -1.3};
  p.Eval(in1, &full, work);
  p.EvalLate(in2, &late, work);
  p.Eval(in2, &full, work);
  EXPECT_EQ(late, full);
  EXPECT_DOUBLE_EQ(full, 0.49 + std::exp(0.7) * std::cos(-1.3) + std::sin(0.7) * 1.3);
}

TEST(ExpressionTest, ConstantsAreFolded) {
  ExpressionCompiler c;
  c.DeclareInput("x", {});
  const auto k = c.Parse("2*pi - pi/2 + 0.1", {});
  const Constant* v = c.ConstantValue(k);
  ASSERT_NE(v, nullptr);
  EXPECT_DOUBLE_EQ(v->nearest, 1.5 * M_PI + 0.1);
  EXPECT_LE(v->enclosure.lower(), v->nearest);
  EXPECT_GE(v->enclosure.upper(), v->nearest);
  EXPECT_EQ(c.Compile({k}).code().size(), 0u);
}

TEST(ExpressionTest, DegreeDetectsAffineInputs) {
  ExpressionCompiler c;
  c.DeclareInput("x", {});
  c.DeclareInput("u", {});
  std::vector<ExpressionCompiler::NodeId> nodes;
  for (const char* t : {"sin(x)", "x*u + sin(x)", "u/(1 + x^2) - 3*u", "u^2", "x/u", "sin(u)", "u^1*x", "abs(u)"})
    nodes.push_back(c.Parse(t, {}));
  const Program p = c.Compile(nodes);
  EXPECT_EQ(p.DegreeIn({false, true}), (std::vector<int>{0, 1, 1, 2, 2, 2, 1, 2}));
  EXPECT_EQ(p.DependsOn(0), (std::vector<bool>{true, true, true, false, true, false, true, false}));
}

TEST(ExpressionErrorTest, SyntaxErrorsNameTheColumn) {
  ExpectError("x1 + * 2", 5, "expected a number, name or '\\('");
  ExpectError("(x1 + x2", 8, "expected '\\)'");
  ExpectError("x1 x2", 3, "unexpected name 'x2' after the expression");
  ExpectError("x1 @ 2", 3, "unexpected character '@'");
  ExpectError("", 0, "empty expression");
  ExpectError("   ", 3, "empty expression");
  ExpectError("sin x1", 0, "'sin' is a function");
  ExpectError("x1(2)", 2, "'x1' is not a function");
  ExpectError("min(x1)", 0, "'min' takes at least 2 arguments, got 1");
  ExpectError("cos(x1, x2)", 0, "'cos' takes 1 argument, got 2");
  ExpectError("x1^x2", 3, "exponent of '\\^' must be an integer literal");
  ExpectError("x1^0.5", 3, "exponent of '\\^' must be an integer literal");
  ExpectError("x1^2^3", 4, "chained '\\^'");
  ExpectError("x1^5000", 3, "exponent larger than");
  ExpectError("1.2.3", 3, "malformed number '1.2.'");
  ExpectError("2e+x", 1, "malformed exponent");
  ExpectError(std::string(300, '(') + "x1" + std::string(300, ')'), 200, "nested too deeply");
}

TEST(ExpressionErrorTest, UnknownNamesAndNonFiniteLiterals) {
  ExpectError("x1 + y", 5, "unknown name 'y' \\(known names: a, pi, u, x1, x2\\)");
  ExpectError("2 * 1e999", 4, "number '1e999' is not finite");
  ExpectError("x1 + 1/0", 6, "constant subexpression '/' is undefined or not finite");
  ExpectError("sqrt(-1) * x1", 0, "constant subexpression 'sqrt'");
  ExpectError("log(0) + x1", 0, "constant subexpression 'log'");
  ExpectError("1e300 * 1e300 + x1", 6, "constant subexpression '\\*'");
}

TEST(ExpressionErrorTest, MultiLineTextsCountLines) {
  try {
    Compiled c("x1 +\n  x2 +\n   y", {"f.yaml", 4, 6});
    ADD_FAILURE();
  } catch (const bounds::InputError& e) {
    EXPECT_EQ(e.line(), 6);
    EXPECT_EQ(e.col(), 4);
  }
}

TEST(ExpressionErrorTest, NamesMustBeFreeAndValid) {
  ExpressionCompiler c;
  c.DeclareInput("x", {"f.yaml", 2, 3});
  EXPECT_THROW(c.DeclareInput("x", {"f.yaml", 2, 8}), bounds::InputError);
  EXPECT_THROW(c.DefineConstant("pi", Constant{}, {}), bounds::InputError);
  EXPECT_THROW(c.DefineConstant("sin", Constant{}, {}), bounds::InputError);
  EXPECT_THROW(c.DefineConstant("2x", Constant{}, {}), bounds::InputError);
  EXPECT_THROW(c.DefineConstant("", Constant{}, {}), bounds::InputError);
  try {
    c.DeclareInput("x", {"f.yaml", 2, 8});
  } catch (const bounds::InputError& e) {
    EXPECT_STREQ(e.what(), "f.yaml:2:8: name 'x' is already defined");
  }
}

}  // namespace
}  // namespace fbv::clf

// ---- the compiled form: sin/cos pairing and superinstructions -----------------------------------

namespace fbv::clf {
namespace {

using bounds::Interval;

namespace superinstructions {

/// The program evaluated instruction by instruction by op alone (no pairing, no
/// superinstructions, no forwarding): the reference for Program::Eval.
template <typename T>
std::vector<T> Reference(const Program& p, const std::vector<T>& in) {
  using std::sin, std::cos, std::tan, std::exp, std::log, std::sqrt, std::abs, std::atan, std::tanh;
  std::vector<T> s(in);
  for (const Constant& c : p.constants()) s.push_back(expression_detail::FromConstant<T>(c));
  for (const Instruction& ins : p.code()) {
    const T a = s[ins.a];
    const T b = s[ins.b];
    T r;
    switch (ins.op) {
      case OpCode::kAdd: r = a + b; break;
      case OpCode::kSub: r = a - b; break;
      case OpCode::kMul: r = a * b; break;
      case OpCode::kDiv: r = a / b; break;
      case OpCode::kNeg: r = -a; break;
      case OpCode::kPow: r = expression_detail::Pow(a, ins.power); break;
      case OpCode::kSin: r = sin(a); break;
      case OpCode::kCos: r = cos(a); break;
      case OpCode::kTan: r = tan(a); break;
      case OpCode::kExp: r = exp(a); break;
      case OpCode::kLog: r = log(a); break;
      case OpCode::kSqrt: r = sqrt(a); break;
      case OpCode::kAbs: r = abs(a); break;
      case OpCode::kAtan: r = atan(a); break;
      case OpCode::kTanh: r = tanh(a); break;
      case OpCode::kMin: r = expression_detail::Min(a, b); break;
      case OpCode::kMax: r = expression_detail::Max(a, b); break;
    }
    s.push_back(r);
  }
  std::vector<T> out;
  for (std::int32_t o : p.outputs()) out.push_back(s[o]);
  return out;
}

bool Same(double x, double y) {
  return (std::isnan(x) && std::isnan(y)) || (x == y && std::signbit(x) == std::signbit(y));
}
template <typename I>
  requires bounds::kIsInterval<I>
bool Same(const I& x, const I& y) {
  return Same(x.lower(), y.lower()) && Same(x.upper(), y.upper());
}
template <typename S, int N>
bool Same(const bounds::Dual<S, N>& x, const bounds::Dual<S, N>& y) {
  if (!Same(x.v, y.v) || x.d.size() != y.d.size()) return false;
  for (std::size_t i = 0; i < x.d.size(); ++i)
    if (!Same(x.d[i], y.d[i])) return false;
  return true;
}

template <typename T>
T Lift(double v, int i, bool box);
template <>
double Lift<double>(double v, int, bool) { return v; }
template <>
Interval Lift<Interval>(double v, int, bool box) { return box ? Interval(v - 0.125, v + 0.0625) : Interval(v); }
template <>
bounds::FastInterval Lift<bounds::FastInterval>(double v, int i, bool box) { return bounds::ToFast(Lift<Interval>(v, i, box)); }
template <typename D>
  requires(!std::is_same_v<D, double> && !bounds::kIsInterval<D>)
D Lift(double v, int i, bool box) {
  return D::Variable(Lift<typename D::Scalar>(v, i, box), i, 4);
}

/// The ENDI G, a chain of every fusable op, sin/cos pairs (also cos before sin, also of a
/// non-input), and ops that are never fused, over x1, x2, u (early) and lam (late).
const char* const kTexts[] = {
    "x1^2 + x2^2 + 2*u^2 - 2*u*(x1*cos(lam) + x2*sin(lam)) + ((x1 - 2*x2*cos(lam))^2 + (u - sin(lam)*x1^2)^2) / 2",
    "((((x1*x2 + u) - x1) * x2)^2 - u*lam + lam^2) * (x1 - x2) - (u + x1)*(x2 - lam)",
    "cos(x1 + lam) * sin(x1 + lam) + sin(x2)^2 + cos(x2)^2 - cos(u)",
    "exp(x1/4) * tanh(lam) + abs(x2 - u) - min(x1, lam, u^3) + max(x2, 0.1) * atan(u) + sqrt(x1^2 + 1) - log(2 + x2^2)",
    "x1*x2*u*lam - x1 - x2 - u - lam + x1^-2 - (x2 + 3)^3 / (lam + 5)",
};

template <typename T>
void ExpectSameAsReference(bool box) {
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> U(-1.5, 1.5);
  for (const char* text : kTexts) {
    ExpressionCompiler c;
    for (const char* n : {"x1", "x2", "u", "lam"}) c.DeclareInput(n, {});
    const Program p = c.Compile({c.Parse(text, {})}, {false, false, false, true});
    for (int k = 0; k < 200; ++k) {
      std::vector<T> in;
      for (int i = 0; i < 4; ++i) in.push_back(Lift<T>(U(rng), i, box));
      const std::vector<T> want = Reference(p, in);
      std::vector<T> work, got(1);
      p.Eval(in.data(), got.data(), work);
      ASSERT_TRUE(Same(got[0], want[0])) << text << " at sample " << k;
      in[3] = Lift<T>(U(rng), 3, box);  // new lambda: EvalLate starts inside the late group
      const std::vector<T> want_late = Reference(p, in);
      p.EvalLate(in.data(), got.data(), work);
      ASSERT_TRUE(Same(got[0], want_late[0])) << text << " (EvalLate) at sample " << k;
    }
  }
}

}  // namespace superinstructions

TEST(ExpressionCompiledFormTest, SinAndCosOfOneArgumentArePaired) {
  ExpressionCompiler c;
  c.DeclareInput("x", {});
  c.DeclareInput("lam", {});
  const Program p = c.Compile({c.Parse("cos(lam)*x + sin(lam) + sin(x) + cos(2*x)", {})}, {false, true});
  int pairs = 0;
  for (std::size_t i = 0; i < p.code().size(); ++i) {
    if (p.code()[i].exec != kExecSinCos) continue;
    ++pairs;
    ASSERT_LT(i + 1, p.code().size());
    EXPECT_EQ(p.code()[i].op, OpCode::kSin);
    EXPECT_EQ(p.code()[i + 1].op, OpCode::kCos);
    EXPECT_EQ(p.code()[i + 1].a, p.code()[i].a);
  }
  EXPECT_EQ(pairs, 1);  // sin(lam), cos(lam); sin(x) and cos(2x) have different arguments
}

TEST(ExpressionCompiledFormTest, SinCosIsBitForBitSinAndCos) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-40.0, 40.0);
  for (int k = 0; k < 20000; ++k) {
    const double x = k < 8 ? std::vector<double>{0.0, -0.0, M_PI, 1e-300, 1e22, -1e300, 0.5, 710.0}[k] : U(rng);
    double s = 0.0, c = 0.0;
    expression_detail::SinCos(x, s, c);
    ASSERT_TRUE(superinstructions::Same(s, std::sin(x))) << x;
    ASSERT_TRUE(superinstructions::Same(c, std::cos(x))) << x;
    bounds::Dual<double, 2> d = bounds::Dual<double, 2>::Variable(x, 0), ds, dc;
    expression_detail::SinCos(d, ds, dc);
    ASSERT_TRUE(superinstructions::Same(ds, sin(d))) << x;
    ASSERT_TRUE(superinstructions::Same(dc, cos(d))) << x;
    const Interval X(x, x + 0.25);
    Interval is, ic;
    expression_detail::SinCos(X, is, ic);
    ASSERT_TRUE(superinstructions::Same(is, sin(X)) && superinstructions::Same(ic, cos(X))) << x;
  }
  for (const double v : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    double s = 0.0, c = 0.0;
    expression_detail::SinCos(v, s, c);
    EXPECT_TRUE(std::isnan(s) && std::isnan(c));
  }
}

TEST(ExpressionCompiledFormTest, FusedInstructionsAreEmittedForChains) {
  ExpressionCompiler c;
  c.DeclareInput("x", {});
  const Program p = c.Compile({c.Parse("((x*x + x) * x - x)^2 + x", {})});
  int fused = 0;
  for (const Instruction& ins : p.code()) fused += ins.exec >= kExecPair;
  EXPECT_GT(fused, 0);
  EXPECT_EQ(p.Eval(std::vector<double>{1.5})[0], std::pow((1.5 * 1.5 + 1.5) * 1.5 - 1.5, 2) + 1.5);
}

TEST(ExpressionCompiledFormTest, DivisionByAPowerOfTwoIsBitForBitDivision) {
  ExpressionCompiler c;
  c.DeclareInput("x", {});
  const Program p = c.Compile({c.Parse("x/4", {}), c.Parse("x/0.5", {}), c.Parse("x/3", {}), c.Parse("x/-2", {})});
  ASSERT_EQ(p.code().size(), 4u);
  EXPECT_EQ(p.code()[0].exec, kExecDivPow2);
  EXPECT_EQ(p.code()[1].exec, kExecDivPow2);
  EXPECT_NE(p.code()[2].exec, kExecDivPow2);  // 1/3 is not a power of two
  EXPECT_NE(p.code()[3].exec, kExecDivPow2);  // negative divisors keep the division
  const double tiny = std::numeric_limits<double>::denorm_min();
  for (const int mode : {FE_TONEAREST, FE_UPWARD, FE_DOWNWARD, FE_TOWARDZERO}) {
    std::fesetround(mode);
    for (const double x : {1.0, -0.0, 3 * tiny, -5 * tiny, 0x1.fffffffffffffp-1021, 1e308, 1.7976931348623157e308,
                           std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
      const std::vector<double> got = p.Eval(std::vector<double>{x});
      ASSERT_TRUE(superinstructions::Same(got[0], x / 4.0) && superinstructions::Same(got[1], x / 0.5))
          << x << " in rounding mode " << mode;
    }
  }
  std::fesetround(FE_TONEAREST);
}

TEST(ExpressionCompiledFormTest, DoubleIsBitForBitTheReference) { superinstructions::ExpectSameAsReference<double>(false); }
TEST(ExpressionCompiledFormTest, IntervalIsBitForBitTheReference) {
  superinstructions::ExpectSameAsReference<Interval>(false);
  superinstructions::ExpectSameAsReference<Interval>(true);
}
TEST(ExpressionCompiledFormTest, FastIntervalIsBitForBitTheReference) {
  bounds::UpwardScope upward;
  superinstructions::ExpectSameAsReference<bounds::FastInterval>(true);
}
TEST(ExpressionCompiledFormTest, DualsAreBitForBitTheReference) {
  superinstructions::ExpectSameAsReference<bounds::Dual<double, 4>>(false);
  superinstructions::ExpectSameAsReference<bounds::Dual<double, bounds::kDynamic>>(false);
  superinstructions::ExpectSameAsReference<bounds::Dual<Interval, 4>>(true);
  bounds::UpwardScope upward;
  superinstructions::ExpectSameAsReference<bounds::Dual<bounds::FastInterval, 4>>(true);
  superinstructions::ExpectSameAsReference<bounds::Dual<bounds::FastInterval, 5>>(false);
}

/// The ENDI-like G of kTexts[0] in long double at sampled points lies in the Interval value at
/// the point and in the Interval value over a box around it (an MPFR-free 64-bit-mantissa oracle;
/// the enclosures are at least 1 ulp of double wide, 2048 times the long double error).
TEST(ExpressionCompiledFormTest, EnclosuresContainLongDoubleReferences) {
  ExpressionCompiler c;
  for (const char* n : {"x1", "x2", "u", "lam"}) c.DeclareInput(n, {});
  const Program p = c.Compile({c.Parse(superinstructions::kTexts[0], {})}, {false, false, false, true});
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1.5, 1.5);
  for (int k = 0; k < 2000; ++k) {
    const long double x1 = U(rng), x2 = U(rng), u = U(rng), lam = 4 * U(rng);
    const long double cl = cosl(lam), sl = sinl(lam);
    const long double ref = x1 * x1 + x2 * x2 + 2 * u * u - 2 * u * (x1 * cl + x2 * sl) +
                            ((x1 - 2 * x2 * cl) * (x1 - 2 * x2 * cl) + (u - sl * x1 * x1) * (u - sl * x1 * x1)) / 2;
    const std::vector<double> pt{double(x1), double(x2), double(u), double(lam)};
    std::vector<Interval> at, box;
    for (double v : pt) {
      at.emplace_back(v);
      box.emplace_back(v - 1e-3, v + 1e-3);
    }
    for (const Interval& e : {p.Eval(at)[0], p.Eval(box)[0]}) {
      ASSERT_LE(static_cast<long double>(e.lower()), ref) << k;
      ASSERT_GE(static_cast<long double>(e.upper()), ref) << k;
    }
    bounds::UpwardScope upward;
    std::vector<bounds::FastInterval> fat;
    for (const Interval& v : at) fat.push_back(bounds::ToFast(v));
    const bounds::FastInterval f = p.Eval(fat)[0];
    ASSERT_LE(static_cast<long double>(f.lower()), ref) << k;
    ASSERT_GE(static_cast<long double>(f.upper()), ref) << k;
  }
}

}  // namespace
}  // namespace fbv::clf

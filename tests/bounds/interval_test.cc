// Unit tests of the interval scalar: range handling, the known bad cases of toolchain.md section 4
// (pinned as regressions, checked against MPFR at 200 bits), and the NaN / empty / infinity /
// zero-divisor semantics documented in bounds/interval.h. Typed over Interval and FastInterval
// (the latter inside an UpwardScope).

#include "bounds/interval.h"

#include <gtest/gtest.h>
#include <mpfr.h>

#include <cfenv>
#include <cmath>
#include <limits>
#include <optional>

#include "tests/test_utilities/interval_matchers.h"
#include "tests/test_utilities/mpfr_oracle.h"

namespace fbv::bounds {
namespace {

using fbv::test::Encloses;
using fbv::test::EnclosesWithWidth;
using fbv::test::Mpfr;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPiD = 3.141592653589793;  // the double nearest pi (below pi)
constexpr int kBits = 200;

/// The MPFR value fn(x) at 200 bits, for x a double.
template <typename Fn>
bool MpfrInside(Fn fn, double x, double lo, double hi) {
  Mpfr in(kBits, x), out(kBits);
  fn(out.get(), in.get(), MPFR_RNDN);
  return out.InsideOf(lo, hi);
}

template <typename I>
class IntervalTypedTest : public ::testing::Test {
 protected:
  // FastInterval is valid only while an UpwardScope lives; for Interval the scope is not needed
  // and is not created (so the test also checks that Interval works in round-to-nearest).
  std::optional<UpwardScope> scope_;
  void SetUp() override {
    if constexpr (!std::is_same_v<I, Interval>) scope_.emplace();
  }
};
using IntervalTypes = ::testing::Types<Interval, FastInterval>;
TYPED_TEST_SUITE(IntervalTypedTest, IntervalTypes);

TYPED_TEST(IntervalTypedTest, CosOverAFullPeriodIsMinusOneToOne) {
  using I = TypeParam;
  const I c = cos(I(0.0, 2 * kPiD));
  EXPECT_EQ(c.lower(), -1.0);
  EXPECT_EQ(c.upper(), 1.0);
  const I c2 = cos(I(-10.0, 10.0));
  EXPECT_EQ(c2.lower(), -1.0);
  EXPECT_EQ(c2.upper(), 1.0);
  const I s = sin(I(0.0, 2 * kPiD));
  EXPECT_EQ(s.lower(), -1.0);
  EXPECT_EQ(s.upper(), 1.0);
}

TYPED_TEST(IntervalTypedTest, CosAtPiContainsMinusOneAndTheTrueValue) {
  using I = TypeParam;
  const I c = cos(I(kPiD));
  EXPECT_LE(c.lower(), -1.0);
  EXPECT_GT(c.upper(), -1.0);  // the true value is -1 + 7.5e-33
  EXPECT_TRUE(MpfrInside(mpfr_cos, kPiD, c.lower(), c.upper()));
  EXPECT_LE(c.upper() - c.lower(), 1e-15);
}

TYPED_TEST(IntervalTypedTest, KnownBadCasesOfGlibcAreEnclosed) {
  using I = TypeParam;
  // tan(1) and atan(1): glibc's point results miss the true value.
  const I t = tan(I(1.0));
  EXPECT_TRUE(MpfrInside(mpfr_tan, 1.0, t.lower(), t.upper()));
  EXPECT_LT(t.lower(), 0x1.8eb245cbee3a6p+0);
  EXPECT_GT(t.upper(), 0x1.8eb245cbee3a6p+0);
  const I a = atan(I(1.0));
  EXPECT_TRUE(MpfrInside(mpfr_atan, 1.0, a.lower(), a.upper()));
  EXPECT_LT(a.lower(), a.upper());
  // sin at the double nearest pi/2 (glibc gives exactly 1; the true value is 1 - 1.9e-33).
  const double half_pi = kPiD / 2;
  const I s = sin(I(half_pi));
  EXPECT_TRUE(MpfrInside(mpfr_sin, half_pi, s.lower(), s.upper()));
  EXPECT_LT(s.lower(), 1.0);
  // exp([0x14p-48, 0x16p-48]): Boost's policy put the upper end 1 ulp low.
  const I e = exp(I(0x14p-48, 0x16p-48));
  EXPECT_TRUE(MpfrInside(mpfr_exp, 0x14p-48, e.lower(), e.upper()));
  EXPECT_TRUE(MpfrInside(mpfr_exp, 0x16p-48, e.lower(), e.upper()));
  // Sound but loose: sin([0, pi_d/2]) and sin(1e22).
  const I s2 = sin(I(0.0, half_pi));
  EXPECT_LE(s2.lower(), 0.0);
  EXPECT_GE(s2.lower(), -1e-14);
  EXPECT_GE(s2.upper(), 1.0 - 1e-16);
  const I s3 = sin(I(1e22));
  EXPECT_TRUE(MpfrInside(mpfr_sin, 1e22, s3.lower(), s3.upper()));  // -0.8522008497671888...
}

TYPED_TEST(IntervalTypedTest, TanNearAPoleIsUnboundedNotWrong) {
  using I = TypeParam;
  const double half_pi = kPiD / 2;  // tan(half_pi) = 1.633e16, finite
  const I at_pole = tan(I(half_pi));
  EXPECT_TRUE(MpfrInside(mpfr_tan, half_pi, at_pole.lower(), at_pole.upper()));
  const I across = tan(I(1.5, 1.6));  // contains pi/2
  EXPECT_FALSE(IsFinite(across));
  EXPECT_EQ(across.lower(), -kInf);
  EXPECT_EQ(across.upper(), kInf);
  const I across_far = tan(I(101.0, 103.0));  // contains 32.5 pi = 102.10
  EXPECT_FALSE(IsFinite(across_far));
  const double below = std::nextafter(half_pi, 0.0);  // tan = 6.2e15
  const I near = tan(I(1.0, below));
  EXPECT_TRUE(IsFinite(near));
  EXPECT_TRUE(MpfrInside(mpfr_tan, below, near.lower(), near.upper()));
  EXPECT_TRUE(MpfrInside(mpfr_tan, 1.0, near.lower(), near.upper()));
  const I neg = tan(I(-1.6, -1.5));
  EXPECT_FALSE(IsFinite(neg));
}

TYPED_TEST(IntervalTypedTest, ElementaryFunctionsHaveTheRightShape) {
  using I = TypeParam;
  const I x(-3.0, 2.0);
  EXPECT_EQ(abs(x).lower(), 0.0);
  EXPECT_EQ(abs(x).upper(), 3.0);
  EXPECT_EQ(boost::numeric::square(x).lower(), 0.0);
  EXPECT_EQ(boost::numeric::square(x).upper(), 9.0);
  EXPECT_EQ((x * x).lower(), -6.0);  // the dependency problem: x * x is not x^2
  EXPECT_EQ(pow(x, 3).lower(), -27.0);
  EXPECT_EQ(pow(x, 3).upper(), 8.0);
  EXPECT_EQ(pow(x, 2).lower(), 0.0);
  const I m = min(I(1.0, 3.0), I(2.0, 4.0));
  EXPECT_EQ(m.lower(), 1.0);
  EXPECT_EQ(m.upper(), 3.0);
  const I M = max(I(1.0, 3.0), I(2.0, 4.0));
  EXPECT_EQ(M.lower(), 2.0);
  EXPECT_EQ(M.upper(), 4.0);
  EXPECT_EQ(sqrt(I(-1.0, 4.0)).lower(), 0.0);  // domain restriction (documented)
  EXPECT_EQ(sqrt(I(-1.0, 4.0)).upper(), 2.0);
  EXPECT_TRUE(IsEmpty(sqrt(I(-2.0, -1.0))));
  EXPECT_EQ(log(I(0.0, 1.0)).lower(), -kInf);
  EXPECT_TRUE(IsEmpty(log(I(-2.0, -1.0))));
  EXPECT_LE(log(I(1.0)).lower(), 0.0);
  EXPECT_GE(log(I(1.0)).upper(), 0.0);
  const I th = tanh(I(-1000.0, 1000.0));
  EXPECT_GE(th.lower(), -1.0);
  EXPECT_LE(th.upper(), 1.0);
  const I at = atan(I(-kInf, kInf));
  EXPECT_TRUE(IsFinite(at));
  EXPECT_LE(at.lower(), -1.5707963267948966);
  EXPECT_GE(at.upper(), 1.5707963267948966);
  const I ex = exp(I(-1000.0, 0.0));
  EXPECT_EQ(ex.lower(), 0.0);
  EXPECT_GE(ex.upper(), 1.0);
  EXPECT_TRUE(MpfrInside(mpfr_tanh, 0.5, tanh(I(0.5)).lower(), tanh(I(0.5)).upper()));
  EXPECT_TRUE(MpfrInside(mpfr_log, 3.0, log(I(3.0)).lower(), log(I(3.0)).upper()));
  EXPECT_TRUE(MpfrInside(mpfr_sqrt, 3.0, sqrt(I(3.0)).lower(), sqrt(I(3.0)).upper()));
  EXPECT_TRUE(MpfrInside(mpfr_exp, -7.25, exp(I(-7.25)).lower(), exp(I(-7.25)).upper()));
}

TYPED_TEST(IntervalTypedTest, NaNIsEmptyAndPropagates) {
  using I = TypeParam;
  const I nan(kNaN);
  const I prod = I(1.0, 2.0) * nan;  // Boost's default checking gives [0, 0] here
  EXPECT_TRUE(IsEmpty(prod));
  EXPECT_FALSE(IsFinite(prod));
  EXPECT_TRUE(IsEmpty(I(1.0, 2.0) * kNaN));
  EXPECT_TRUE(IsEmpty(kNaN * I(1.0, 2.0)));
  EXPECT_TRUE(IsEmpty(I(1.0, 2.0) + nan));
  EXPECT_TRUE(IsEmpty(I(1.0, 2.0) - nan));
  EXPECT_TRUE(IsEmpty(nan / I(1.0, 2.0)));
  EXPECT_TRUE(IsEmpty(I(0.0) * nan));
  for (const I& r : {exp(nan), log(nan), sin(nan), cos(nan), tan(nan), atan(nan), tanh(nan), sqrt(nan), abs(nan),
                     boost::numeric::square(nan), pow(nan, 3), pow(nan, 0), min(nan, I(1.0)), max(I(1.0), nan)}) {
    EXPECT_TRUE(IsEmpty(r)) << fbv::test::IntervalToString(r);
  }
  I acc(1.0);
  acc += nan;
  acc *= I(0.0);
  EXPECT_TRUE(IsEmpty(acc));
}

TYPED_TEST(IntervalTypedTest, DivisionByAnIntervalThatMayBeZeroIsEmpty) {
  using I = TypeParam;
  EXPECT_TRUE(IsEmpty(I(1.0, 2.0) / I(0.0, 1.0)));  // Boost: [1, inf]
  EXPECT_TRUE(IsEmpty(I(1.0, 2.0) / I(-1.0, 1.0)));  // Boost: [-inf, inf]
  EXPECT_TRUE(IsEmpty(I(1.0, 2.0) / I(-1.0, 0.0)));
  EXPECT_TRUE(IsEmpty(I(1.0, 2.0) / I(0.0)));
  EXPECT_TRUE(IsEmpty(I(0.0) / I(0.0)));
  EXPECT_TRUE(IsEmpty(1.0 / I(0.0, 1.0)));
  EXPECT_TRUE(IsEmpty(I(1.0, 2.0) / 0.0));
  I q(1.0, 2.0);
  q /= I(-0.5, 0.5);
  EXPECT_TRUE(IsEmpty(q));
  EXPECT_TRUE(IsEmpty(pow(I(-1.0, 1.0), -2)));  // Boost: [1, inf]
  EXPECT_TRUE(IsEmpty(pow(I(0.0, 1.0), -1)));
  // ... and nothing downstream can become finite again.
  EXPECT_TRUE(IsEmpty(atan(I(1.0) / I(0.0, 1.0))));
  EXPECT_TRUE(IsEmpty(I(0.0) * (I(1.0) / I(0.0, 1.0))));
  EXPECT_TRUE(IsEmpty(tanh(pow(I(-1.0, 1.0), -1))));
  // Divisors away from 0 are fine.
  const I r = I(1.0, 2.0) / I(3.0, 4.0);
  EXPECT_LE(r.lower(), 0.25);
  EXPECT_GE(r.upper(), 2.0 / 3.0);
  EXPECT_TRUE(Encloses(I(1.0) / I(-3.0), -1.0 / 3.0));
  EXPECT_TRUE(Encloses(2.0 / I(4.0, 8.0), 0.25));
  EXPECT_EQ(pow(I(0.0), 0).lower(), 1.0);  // pown(x, 0) = 1 (IEEE 1788; Boost: empty)
  EXPECT_EQ(pow(I(-2.0, 3.0), 0).upper(), 1.0);
  const I inv = pow(I(2.0, 3.0), -1);
  EXPECT_LE(inv.lower(), 1.0 / 3.0);
  EXPECT_GE(inv.upper(), 0.5);
}

TYPED_TEST(IntervalTypedTest, HullKeepsEmptiness) {
  using I = TypeParam;
  const I e = I(kNaN);
  EXPECT_TRUE(IsEmpty(Hull(e, I(1.0, 2.0))));
  EXPECT_TRUE(IsEmpty(Hull(I(1.0, 2.0), e)));
  const I h = Hull(I(1.0, 2.0), I(-3.0, 0.0));
  EXPECT_EQ(h.lower(), -3.0);
  EXPECT_EQ(h.upper(), 2.0);
  // The hazard Hull avoids: Boost's hull silently drops the empty operand.
  EXPECT_FALSE(IsEmpty(boost::numeric::hull(e, I(1.0, 2.0))));
}

TYPED_TEST(IntervalTypedTest, AgreesWithTheOtherType) {
  using I = TypeParam;
  const I x(0.3, 0.9), y(1.1, 1.7);
  const I r = exp(x) * sin(y) / (I(2.0) + cos(x)) - atan(y) + tanh(x) * sqrt(y) + log(y) * tan(x) + pow(x, -3);
  Interval reference;
  {
    // Interval needs no scope; it must give the same bits as FastInterval inside one.
    const Interval xi(0.3, 0.9), yi(1.1, 1.7);
    reference = exp(xi) * sin(yi) / (Interval(2.0) + cos(xi)) - atan(yi) + tanh(xi) * sqrt(yi) + log(yi) * tan(xi) +
                pow(xi, -3);
  }
  EXPECT_EQ(r.lower(), reference.lower());
  EXPECT_EQ(r.upper(), reference.upper());
}

TEST(IntervalTest, ComparisonsNeverCertifyNaNOrInfinity) {
  const Interval nan(kNaN), a(1.0, 2.0), b(3.0, 4.0);
  EXPECT_TRUE(CertainlyLess(a, b));
  EXPECT_TRUE(CertainlyLessEq(a, Interval(2.0, 3.0)));
  EXPECT_FALSE(CertainlyLess(a, Interval(2.0, 3.0)));
  EXPECT_TRUE(CertainlyPositive(a));
  EXPECT_TRUE(CertainlyNegative(-a));
  EXPECT_FALSE(PossiblyLess(b, a));
  EXPECT_FALSE(PossiblyPositive(-a));
  EXPECT_TRUE(PossiblyLess(Interval(1.0, 3.5), b));
  for (const Interval& bad : {nan, Interval(-kInf, 1.0), Interval(1.0, kInf), Interval(-kInf, kInf),
                              Interval(1.0, 2.0) * nan, a / Interval(0.0, 1.0)}) {
    EXPECT_FALSE(IsFinite(bad));
    EXPECT_FALSE(CertainlyLess(bad, b));
    EXPECT_FALSE(CertainlyLess(Interval(-10.0), bad));
    EXPECT_FALSE(CertainlyLessEq(bad, b));
    EXPECT_FALSE(CertainlyPositive(bad));
    EXPECT_FALSE(CertainlyNegative(bad));
    EXPECT_TRUE(PossiblyLess(b, bad));
    EXPECT_TRUE(PossiblyLess(bad, Interval(-1e300)));
    EXPECT_TRUE(PossiblyPositive(bad));
  }
  // The trap of toolchain.md: for NaN, !(x.upper() >= 0) is true; CertainlyNegative is not.
  const Interval vdot = Interval(-2.0, -1.0) + nan;
  EXPECT_TRUE(!(vdot.upper() >= 0.0));
  EXPECT_FALSE(CertainlyNegative(vdot));
  EXPECT_TRUE(IsEmpty(Interval(1.0, 2.0) * Interval(kNaN)));
}

TEST(IntervalTest, OverflowIsUnbounded) {
  using std::exp;
  const Interval e = exp(Interval(1000.0));
  EXPECT_EQ(e.upper(), kInf);
  EXPECT_FALSE(IsFinite(e));
  const Interval big = Interval(1e308) * Interval(10.0);
  EXPECT_EQ(big.upper(), kInf);
  EXPECT_FALSE(CertainlyPositive(big));
}

TEST(IntervalTest, NearOverflowTheEnclosureIsFiniteWhereTheValueIs) {
  // Issue 11 asks that exp(709.78) = 1.7928e308 < DBL_MAX be finite. It already was at the base
  // commit (glibc's exp at the largest double below log(DBL_MAX) is 214 ulps below DBL_MAX, cosh
  // and sinh 708 ulps), so this pins the behaviour near overflow rather than a fixed bug; the cap
  // at DBL_MAX in RoundedMath keeps it for any widening. Reference: MPFR at 200 bits; thresholds
  // log(DBL_MAX) = 709.7827128933839968 and acosh(DBL_MAX) = 710.4758600739439421.
  using std::exp, std::sinh, std::cosh;
  const double kLogMax = 0x1.62e42fefa39efp+9;   // largest double below log(DBL_MAX)
  const double kAcoshMax = 0x1.633ce8fb9f87dp+9; // largest double below acosh(DBL_MAX)
  for (double x : {709.0, 709.78, 709.782, kLogMax}) {
    const Interval e = exp(Interval(x));
    EXPECT_TRUE(IsFinite(e)) << x;
    EXPECT_TRUE(MpfrInside(mpfr_exp, x, e.lower(), e.upper())) << x;
  }
  for (double x : {710.0, 710.4, 710.47, kAcoshMax, -710.0, -kAcoshMax}) {
    const Interval c = cosh(Interval(x)), s = sinh(Interval(x));
    EXPECT_TRUE(IsFinite(c)) << x;
    EXPECT_TRUE(IsFinite(s)) << x;
    EXPECT_TRUE(MpfrInside(mpfr_cosh, x, c.lower(), c.upper())) << x;
    EXPECT_TRUE(MpfrInside(mpfr_sinh, x, s.lower(), s.upper())) << x;
  }
  // One double further the true value exceeds DBL_MAX: the upper end must be inf.
  EXPECT_EQ(exp(Interval(std::nextafter(kLogMax, kInf))).upper(), kInf);
  EXPECT_EQ(cosh(Interval(std::nextafter(kAcoshMax, kInf))).upper(), kInf);
  EXPECT_EQ(sinh(Interval(std::nextafter(kAcoshMax, kInf))).upper(), kInf);
  EXPECT_EQ(sinh(Interval(-std::nextafter(kAcoshMax, kInf))).lower(), -kInf);
  EXPECT_TRUE(MpfrInside(mpfr_exp, std::nextafter(kLogMax, kInf), exp(Interval(std::nextafter(kLogMax, kInf))).lower(), kInf));
  // The other ends of the class: underflow, log near 0, sqrt(0), tan at pi/2, atanh near 1.
  using std::log, std::sqrt, std::tan, std::atanh, std::acosh;
  for (double x : {-745.0, -744.4, -708.4, -1000.0}) {
    const Interval e = exp(Interval(x));
    EXPECT_GE(e.lower(), 0.0) << x;
    EXPECT_TRUE(MpfrInside(mpfr_exp, x, e.lower(), e.upper())) << x;
  }
  for (double x : {std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::min(), 1e-300}) {
    const Interval l = log(Interval(x));
    EXPECT_TRUE(IsFinite(l)) << x;
    EXPECT_TRUE(MpfrInside(mpfr_log, x, l.lower(), l.upper())) << x;
  }
  EXPECT_EQ(sqrt(Interval(0.0)).lower(), 0.0);
  EXPECT_EQ(sqrt(Interval(0.0)).upper(), 0.0);
  const double half_pi = 1.5707963267948966;
  const Interval t = tan(Interval(half_pi));
  EXPECT_TRUE(MpfrInside(mpfr_tan, half_pi, t.lower(), t.upper()));
  const double near_one = std::nextafter(1.0, 0.0);
  const Interval a = atanh(Interval(near_one));
  EXPECT_TRUE(MpfrInside(mpfr_atanh, near_one, a.lower(), a.upper()));
  EXPECT_EQ(acosh(Interval(1.0)).lower(), 0.0);
}

TEST(IntervalTest, ExactEnclosesTheRational) {
  const Interval tenth = Exact(1, 10);
  Mpfr t(kBits);
  mpfr_set_ui(t.get(), 1, MPFR_RNDN);
  mpfr_div_ui(t.get(), t.get(), 10, MPFR_RNDN);
  EXPECT_TRUE(t.InsideOf(tenth.lower(), tenth.upper()));
  EXPECT_EQ(tenth.upper(), std::nextafter(tenth.lower(), 1.0));
  EXPECT_EQ(Exact(3, 4).lower(), 0.75);
  EXPECT_EQ(Exact(3, 4).upper(), 0.75);
  EXPECT_EQ(Exact(-7, 1).lower(), -7.0);
  const long long big = (1LL << 60) + 1;  // not a double
  const Interval b = Exact(big, 3);
  Mpfr m(kBits);
  mpfr_set_sj(m.get(), big, MPFR_RNDN);
  mpfr_div_ui(m.get(), m.get(), 3, MPFR_RNDN);
  EXPECT_TRUE(m.InsideOf(b.lower(), b.upper()));
  const Interval huge = Exact(std::numeric_limits<long long>::max(), std::numeric_limits<long long>::min());
  Mpfr hn(kBits), hd(kBits);
  mpfr_set_sj(hn.get(), std::numeric_limits<long long>::max(), MPFR_RNDN);
  mpfr_set_sj(hd.get(), std::numeric_limits<long long>::min(), MPFR_RNDN);
  mpfr_div(hn.get(), hn.get(), hd.get(), MPFR_RNDN);
  EXPECT_TRUE(hn.InsideOf(huge.lower(), huge.upper()));
  EXPECT_TRUE(IsEmpty(Exact(1, 0)));
}

TEST(IntervalTest, PiIsTight) {
  const Interval p = Pi();
  Mpfr pi(kBits);
  mpfr_const_pi(pi.get(), MPFR_RNDN);
  EXPECT_TRUE(pi.InsideOf(p.lower(), p.upper()));
  EXPECT_EQ(p.lower(), kPiD);
  EXPECT_EQ(p.upper(), std::nextafter(kPiD, 4.0));
}

TEST(IntervalTest, ConversionsAndHelpers) {
  const Interval x(1.0, 3.0);
  const FastInterval f = ToFast(x);
  EXPECT_EQ(f.lower(), 1.0);
  EXPECT_EQ(ToInterval(f).upper(), 3.0);
  EXPECT_EQ(Mid(x), 2.0);
  EXPECT_EQ(Width(x), 2.0);
  EXPECT_EQ(ScalarFrom<double>(x), 2.0);
  EXPECT_EQ(ScalarFrom<Interval>(x).upper(), 3.0);
  EXPECT_EQ(Square(Interval(-2.0, 1.0)).lower(), 0.0);
  EXPECT_EQ(Square(-3.0), 9.0);
  EXPECT_TRUE(EnclosesWithWidth(Exact(1, 3), 1.0 / 3.0 - 1e-17, 1e-16));
  EXPECT_FALSE(EnclosesWithWidth(Interval(-kInf, kInf), 0.0, 1.0));
  EXPECT_EQ(std::fegetround(), FE_TONEAREST);
}

}  // namespace
}  // namespace fbv::bounds

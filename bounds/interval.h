#pragma once
/// @file
/// The rigorous interval scalar of the project: Boost.Interval over double with
///  - `rounded_arith_opp` arithmetic (stays in upward mode, lower ends as -((-x) op y)); the only
///    Boost policy that toolchain.md section 4 measured correct under g++ -O2/-O3 with
///    -frounding-math (a PUBLIC compile option of fbv_bounds);
///  - transcendental functions evaluated by glibc in round-to-nearest and widened outward by
///    kTranscUlps ulps with nextafter (kTranscUlps + 1 for the hyperbolic family, for which the
///    glibc manual lists errors up to 2 ulps), then clamped to the function's range (glibc ignores
///    the rounding mode for sin, cos, tan and atan, so Boost's own policies are not rigorous).
///    This is empirical evidence, not a proof: glibc's error bounds are measured, not proven;
///    tests/bounds/interval_mpfr_test.cc checks it against MPFR on random boxes;
///  - `checking_base` checking: NaN is an empty interval with NaN ends and propagates through
///    every operation (Boost's default `checking_strict` turns [1,2] * NaN into [0,0]).
///
/// Supported functions (Interval and FastInterval): + - * /, sqrt, Square (square), pow(x, int),
/// exp, log, sin, cos, tan, atan, tanh, sinh, cosh, asin, acos, asinh, acosh, atanh, abs, min,
/// max. Use ADL (`using std::sin; sin(x)`).
///
/// Empty / unbounded behaviour, per operation:
///  - an empty interval has NaN endpoints; every operation on it gives an empty interval;
///  - x / y and pow(x, -n) are EMPTY whenever y (resp. x) contains 0, also when it only touches 0
///    (this differs from Boost and IEEE 1788, where [1,2] / [0,1] = [1, inf]): an expression that
///    is undefined somewhere on a box can never be certified on it, however it continues;
///  - pow(x, 0) is [1, 1] for every non-empty x, [0, 0] included (IEEE 1788 pown; Boost gives empty);
///  - sqrt and log restrict to their domain: sqrt([-1, 4]) = [0, 2], log([0, 1]) = [-inf, 0],
///    empty when the whole interval is outside (lower end -inf for log, so never certified);
///  - tan over an interval that reaches a pole within rounding is the whole line [-inf, inf];
///  - overflow gives infinite ends (exp(1000) = [DBL_MAX-ish, inf]), and only overflow: where the
///    true value is at most DBL_MAX (exp(x) for x <= 709.78271289338397, cosh and sinh for
///    |x| <= 710.47586007394386) the outward widening stops at DBL_MAX;
///  - an interval with an infinite end is a set of reals only when the other end is finite or
///    opposite: [inf, inf] is none, yet cos([inf, inf]) = [-1, 1]. Reject non-finite inputs at
///    parse time (bounds/float_io.h ParseEnclosure never returns such a point).
/// `IsFinite` is false for empty and unbounded intervals, and every Certainly* comparison is false
/// unless both operands are finite; every Possibly* comparison is then true. Code that certifies
/// must use Certainly* (never a negated comparison, see toolchain.md section 4). Do not combine
/// results with boost::numeric::hull, which drops an empty (NaN) operand: use Hull below.

#include <boost/numeric/interval.hpp>

#include <algorithm>
#include <cfenv>
#include <cmath>
#include <limits>
#include <string>

namespace fbv::bounds {

/// Number of ulps every libm result is widened by, on each side.
inline constexpr int kTranscUlps = 2;

namespace detail {

/// Rounding policy: Boost's upward-mode arithmetic plus widened glibc transcendentals.
/// All members are called with the FPU in upward mode (Boost's save_state sets it).
struct RoundedMath : boost::numeric::interval_lib::rounded_arith_opp<double> {
  template <int kUlps = kTranscUlps>
  static double WidenDown(double r) {
    for (int i = 0; i < kUlps; ++i) r = std::nextafter(r, -std::numeric_limits<double>::infinity());
    return r;
  }
  template <int kUlps = kTranscUlps>
  static double WidenUp(double r) {
    for (int i = 0; i < kUlps; ++i) r = std::nextafter(r, std::numeric_limits<double>::infinity());
    return r;
  }
  /// Widening for functions whose glibc error bound is 2 ulps (sinh, cosh, tanh, asinh, acosh, atanh).
  static constexpr int kHyperbolicUlps = kTranscUlps + 1;
  /// Evaluates fn(x) in round-to-nearest (glibc's error bounds are stated for it), then restores
  /// upward mode. The volatile keeps the compiler from folding or moving the call.
  template <typename Fn>
  double Nearest(Fn fn, double x) {
    this->to_nearest();
    volatile double xv = x;
    volatile double r = fn(xv);
    this->upward();
    return r;
  }
  static double Clamp(double v, double lo, double hi) {
    if (std::isnan(v)) return v;
    return v < lo ? lo : (v > hi ? hi : v);
  }
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  static constexpr double kPiHalfUp = 1.5707963267948968;  // next double above pi/2
  static constexpr double kPiUp = 3.1415926535897936;       // next double above pi

  static constexpr double kMax = std::numeric_limits<double>::max();
  /// The largest double below log(DBL_MAX) = 709.78271289338399684...: exp(x) < DBL_MAX for every
  /// x <= kExpFiniteMax and exp(x) > DBL_MAX above it (checked with MPFR at 300 bits).
  static constexpr double kExpFiniteMax = 0x1.62e42fefa39efp+9;
  /// The largest double below acosh(DBL_MAX) = 710.47586007394394215...: cosh(x) < DBL_MAX and
  /// |sinh(x)| < DBL_MAX for every |x| <= kCoshFiniteMax, cosh(x) > DBL_MAX beyond (MPFR, 300 bits).
  static constexpr double kCoshFiniteMax = 0x1.633ce8fb9f87dp+9;
  /// An upper end that widening pushed past DBL_MAX although the true value is known to be at most
  /// DBL_MAX (`finite`): DBL_MAX bounds it too, and is finite (exp(709.78) is not [.., inf]).
  static double CapAtMax(double up, bool finite) { return finite && up > kMax ? kMax : up; }

  double exp_down(double x) { return Clamp(WidenDown(Nearest([](double a) { return std::exp(a); }, x)), 0.0, kInf); }
  double exp_up(double x) {
    return CapAtMax(Clamp(WidenUp(Nearest([](double a) { return std::exp(a); }, x)), 0.0, kInf), x <= kExpFiniteMax);
  }
  double log_down(double x) { return WidenDown(Nearest([](double a) { return std::log(a); }, x)); }
  double log_up(double x) { return WidenUp(Nearest([](double a) { return std::log(a); }, x)); }
  double cos_down(double x) { return Clamp(WidenDown(Nearest([](double a) { return std::cos(a); }, x)), -1.0, 1.0); }
  double cos_up(double x) { return Clamp(WidenUp(Nearest([](double a) { return std::cos(a); }, x)), -1.0, 1.0); }
  double tan_down(double x) { return WidenDown(Nearest([](double a) { return std::tan(a); }, x)); }
  double tan_up(double x) { return WidenUp(Nearest([](double a) { return std::tan(a); }, x)); }
  double atan_down(double x) { return Clamp(WidenDown(Nearest([](double a) { return std::atan(a); }, x)), -kPiHalfUp, kPiHalfUp); }
  double atan_up(double x) { return Clamp(WidenUp(Nearest([](double a) { return std::atan(a); }, x)), -kPiHalfUp, kPiHalfUp); }
  double asin_down(double x) { return Clamp(WidenDown(Nearest([](double a) { return std::asin(a); }, x)), -kPiHalfUp, kPiHalfUp); }
  double asin_up(double x) { return Clamp(WidenUp(Nearest([](double a) { return std::asin(a); }, x)), -kPiHalfUp, kPiHalfUp); }
  double acos_down(double x) { return Clamp(WidenDown(Nearest([](double a) { return std::acos(a); }, x)), 0.0, kPiUp); }
  double acos_up(double x) { return Clamp(WidenUp(Nearest([](double a) { return std::acos(a); }, x)), 0.0, kPiUp); }
  double tanh_down(double x) { return Clamp(WidenDown<kHyperbolicUlps>(Nearest([](double a) { return std::tanh(a); }, x)), -1.0, 1.0); }
  double tanh_up(double x) { return Clamp(WidenUp<kHyperbolicUlps>(Nearest([](double a) { return std::tanh(a); }, x)), -1.0, 1.0); }
  double sinh_down(double x) {
    return -CapAtMax(-WidenDown<kHyperbolicUlps>(Nearest([](double a) { return std::sinh(a); }, x)), x >= -kCoshFiniteMax);
  }
  double sinh_up(double x) {
    return CapAtMax(WidenUp<kHyperbolicUlps>(Nearest([](double a) { return std::sinh(a); }, x)), x <= kCoshFiniteMax);
  }
  double cosh_down(double x) { return Clamp(WidenDown<kHyperbolicUlps>(Nearest([](double a) { return std::cosh(a); }, x)), 1.0, kInf); }
  double cosh_up(double x) {
    return CapAtMax(Clamp(WidenUp<kHyperbolicUlps>(Nearest([](double a) { return std::cosh(a); }, x)), 1.0, kInf),
                    std::abs(x) <= kCoshFiniteMax);
  }
  double asinh_down(double x) { return WidenDown<kHyperbolicUlps>(Nearest([](double a) { return std::asinh(a); }, x)); }
  double asinh_up(double x) { return WidenUp<kHyperbolicUlps>(Nearest([](double a) { return std::asinh(a); }, x)); }
  double acosh_down(double x) { return Clamp(WidenDown<kHyperbolicUlps>(Nearest([](double a) { return std::acosh(a); }, x)), 0.0, kInf); }
  double acosh_up(double x) { return Clamp(WidenUp<kHyperbolicUlps>(Nearest([](double a) { return std::acosh(a); }, x)), 0.0, kInf); }
  double atanh_down(double x) { return WidenDown<kHyperbolicUlps>(Nearest([](double a) { return std::atanh(a); }, x)); }
  double atanh_up(double x) { return WidenUp<kHyperbolicUlps>(Nearest([](double a) { return std::atanh(a); }, x)); }

  /// Hardware square root honours the rounding mode; the volatile operand stops GCC folding
  /// sqrt(<literal>) in round-to-nearest (toolchain.md section 4).
  double sqrt_down(double x) {
    this->downward();
    volatile double xv = x;
    volatile double r = std::sqrt(xv);
    this->upward();
    return r;
  }
  double sqrt_up(double x) {
    volatile double xv = x;
    volatile double r = std::sqrt(xv);
    return r;
  }
};

using Policies = boost::numeric::interval_lib::policies<
    boost::numeric::interval_lib::save_state<RoundedMath>,
    boost::numeric::interval_lib::checking_base<double>>;

}  // namespace detail

/// The project's interval scalar. Closed under + - * / and the functions listed in the file comment.
using Interval = boost::numeric::interval<double, detail::Policies>;

/// The same interval type without per-operation rounding-mode switches (about 10x faster: 8 ns
/// against 78 ns per multiply-add, measured). Valid **only** while an UpwardScope is alive on the
/// current thread; use it inside hot enclosure routines and convert back with ToInterval.
using FastInterval = boost::numeric::interval_lib::unprotect<Interval>::type;

/// RAII guard: sets upward rounding on this thread and restores the previous mode on exit.
/// Never call Ipopt, BLAS, odeint or other round-to-nearest code while one is alive.
using UpwardScope = Interval::traits_type::rounding;

inline Interval ToInterval(const FastInterval& x) { return Interval(x.lower(), x.upper(), true); }
inline FastInterval ToFast(const Interval& x) { return FastInterval(x.lower(), x.upper(), true); }

namespace detail {

/// True when an end of x is NaN.
template <typename I>
bool IsEmptyEnd(const I& x) {
  return std::isnan(x.lower()) || std::isnan(x.upper());
}
/// True when the divisor y may be 0 (or is empty): then a quotient by y is empty.
template <typename I>
bool MayBeZero(const I& y) {
  return !(y.lower() > 0.0 || y.upper() < 0.0);
}

// Division and negative powers, found by ADL (Policies lives in this namespace). They are
// templates of the same shape as Boost's but with the policies fixed, so partial ordering prefers
// them to Boost's, and (all parameters deduced) they never apply through implicit conversions.
// Empty whenever the divisor may be 0, see the file comment.
using FastPolicies = FastInterval::traits_type;
template <typename T>
boost::numeric::interval<T, Policies> operator/(const boost::numeric::interval<T, Policies>& x,
                                                const boost::numeric::interval<T, Policies>& y) {
  return MayBeZero(y) ? Interval::empty() : boost::numeric::operator/<T, Policies>(x, y);
}
template <typename T>
boost::numeric::interval<T, Policies> operator/(const T& x, const boost::numeric::interval<T, Policies>& y) {
  return MayBeZero(y) ? Interval::empty() : boost::numeric::operator/<T, Policies>(x, y);
}
template <typename T>
boost::numeric::interval<T, FastPolicies> operator/(const boost::numeric::interval<T, FastPolicies>& x,
                                                    const boost::numeric::interval<T, FastPolicies>& y) {
  return MayBeZero(y) ? FastInterval::empty() : boost::numeric::operator/<T, FastPolicies>(x, y);
}
template <typename T>
boost::numeric::interval<T, FastPolicies> operator/(const T& x, const boost::numeric::interval<T, FastPolicies>& y) {
  return MayBeZero(y) ? FastInterval::empty() : boost::numeric::operator/<T, FastPolicies>(x, y);
}
template <typename T>
boost::numeric::interval<T, Policies> pow(const boost::numeric::interval<T, Policies>& x, int n) {
  if (n == 0) return IsEmptyEnd(x) ? Interval::empty() : Interval(1.0);
  return n < 0 && MayBeZero(x) ? Interval::empty() : boost::numeric::pow<T, Policies>(x, n);
}
template <typename T>
boost::numeric::interval<T, FastPolicies> pow(const boost::numeric::interval<T, FastPolicies>& x, int n) {
  if (n == 0) return IsEmptyEnd(x) ? FastInterval::empty() : FastInterval(1.0);
  return n < 0 && MayBeZero(x) ? FastInterval::empty() : boost::numeric::pow<T, FastPolicies>(x, n);
}

}  // namespace detail

/// Rigorous enclosure of the rational num/den (e.g. Exact(1, 10) contains 1/10 exactly, width 1
/// ulp). Integers beyond 2^53 are enclosed first. den == 0 gives an empty interval.
Interval Exact(long long num, long long den);

/// Enclosure of pi.
Interval Pi();

/// True when both ends are finite numbers (false for empty, NaN or unbounded intervals).
inline bool IsFinite(const Interval& x) { return std::isfinite(x.lower()) && std::isfinite(x.upper()); }
inline bool IsFinite(const FastInterval& x) { return std::isfinite(x.lower()) && std::isfinite(x.upper()); }
/// True when an end is NaN (the interval is empty).
inline bool IsEmpty(const Interval& x) { return std::isnan(x.lower()) || std::isnan(x.upper()); }
inline bool IsEmpty(const FastInterval& x) { return std::isnan(x.lower()) || std::isnan(x.upper()); }

/// Certain comparisons: true only when the relation holds for every pair of points and both
/// operands are finite (false for empty, NaN or unbounded operands).
inline bool CertainlyLess(const Interval& a, const Interval& b) {
  return IsFinite(a) && IsFinite(b) && a.upper() < b.lower();
}
inline bool CertainlyLessEq(const Interval& a, const Interval& b) {
  return IsFinite(a) && IsFinite(b) && a.upper() <= b.lower();
}
inline bool CertainlyPositive(const Interval& a) { return IsFinite(a) && a.lower() > 0.0; }
inline bool CertainlyNegative(const Interval& a) { return IsFinite(a) && a.upper() < 0.0; }
/// Possible comparisons: true when the relation holds for some pair of points, and true for
/// empty, NaN or unbounded operands, so that such a value never rules a violation out.
inline bool PossiblyLess(const Interval& a, const Interval& b) { return !CertainlyLessEq(b, a); }
inline bool PossiblyPositive(const Interval& a) { return !(IsFinite(a) && a.upper() <= 0.0); }

/// Hull of two intervals that stays empty when either operand is empty (NaN), unlike
/// boost::numeric::hull, which returns the other operand.
inline Interval Hull(const Interval& a, const Interval& b) {
  if (IsEmpty(a) || IsEmpty(b)) return Interval::empty();
  return Interval(std::min(a.lower(), b.lower()), std::max(a.upper(), b.upper()), true);
}
inline FastInterval Hull(const FastInterval& a, const FastInterval& b) {
  if (IsEmpty(a) || IsEmpty(b)) return FastInterval::empty();
  return FastInterval(std::min(a.lower(), b.lower()), std::max(a.upper(), b.upper()), true);
}

/// x^2 with the tight form (lower end 0 when 0 is in x).
inline Interval Square(const Interval& x) { return boost::numeric::square(x); }
inline double Square(double x) { return x * x; }

/// Midpoint and width, in round-to-nearest doubles (for bisection and reporting, not for proofs).
inline double Mid(const Interval& x) { return boost::numeric::median(x); }
inline double Width(const Interval& x) { return boost::numeric::width(x); }

/// A scalar of type T from a rigorous enclosure: the enclosure itself for Interval, its midpoint
/// for double (Drake's ScalarFrom pattern for parameters such as r = 1/10).
template <typename T>
T ScalarFrom(const Interval& x);
template <>
inline Interval ScalarFrom<Interval>(const Interval& x) { return x; }
template <>
inline double ScalarFrom<double>(const Interval& x) { return Mid(x); }

/// Runs the rounding self-test: 1/3, the sum of ten 0.1 and sqrt(2) (checked against their
/// tightest enclosures), cos(pi_d) and [1,2] * NaN, each with literal and with run-time operands,
/// for Interval and for FastInterval inside an UpwardScope; also that the rounding mode is
/// round-to-nearest on entry and after Interval operations, upward inside the scope, and that
/// Exact(1, 10) is tight. Returns an empty string when rounding is correct, else a description of
/// the first failure. A build without -frounding-math or with -ffast-math fails it. The CLI
/// refuses to certify when it fails.
std::string RoundingSelfTest();

}  // namespace fbv::bounds

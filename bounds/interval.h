#pragma once
/// @file
/// The rigorous interval scalar of the project: Boost.Interval over double with
///  - `rounded_arith_opp` arithmetic (stays in upward mode, lower ends as -((-x) op y)); the only
///    Boost policy that toolchain.md section 4 measured correct under g++ -O2/-O3 with
///    -frounding-math (a PUBLIC compile option of fbv_bounds);
///  - transcendental functions evaluated by glibc in round-to-nearest and widened outward by
///    kTranscUlps ulps with nextafter, then clamped to the function's range (glibc ignores the
///    rounding mode for sin, cos, tan and atan, so Boost's own policies are not rigorous);
///  - `checking_base` checking: NaN is an empty interval with NaN ends and propagates through
///    every operation (Boost's default `checking_strict` turns [1,2] * NaN into [0,0]).
///
/// Empty / unbounded behaviour: an empty interval has NaN endpoints; `IsFinite` is false for it
/// and for any interval with an infinite end. Division by an interval containing 0 gives an
/// unbounded or empty result, never a finite wrong one. Code that certifies must test
/// `IsFinite` (never a negated comparison, see toolchain.md section 4).

#include <boost/numeric/interval.hpp>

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
  static double WidenDown(double r) {
    for (int i = 0; i < kTranscUlps; ++i) r = std::nextafter(r, -std::numeric_limits<double>::infinity());
    return r;
  }
  static double WidenUp(double r) {
    for (int i = 0; i < kTranscUlps; ++i) r = std::nextafter(r, std::numeric_limits<double>::infinity());
    return r;
  }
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

  double exp_down(double x) { return Clamp(WidenDown(Nearest([](double a) { return std::exp(a); }, x)), 0.0, kInf); }
  double exp_up(double x) { return WidenUp(Nearest([](double a) { return std::exp(a); }, x)); }
  double log_down(double x) { return WidenDown(Nearest([](double a) { return std::log(a); }, x)); }
  double log_up(double x) { return WidenUp(Nearest([](double a) { return std::log(a); }, x)); }
  double cos_down(double x) { return Clamp(WidenDown(Nearest([](double a) { return std::cos(a); }, x)), -1.0, 1.0); }
  double cos_up(double x) { return Clamp(WidenUp(Nearest([](double a) { return std::cos(a); }, x)), -1.0, 1.0); }
  double tan_down(double x) { return WidenDown(Nearest([](double a) { return std::tan(a); }, x)); }
  double tan_up(double x) { return WidenUp(Nearest([](double a) { return std::tan(a); }, x)); }
  double atan_down(double x) { return Clamp(WidenDown(Nearest([](double a) { return std::atan(a); }, x)), -2.0, 2.0); }
  double atan_up(double x) { return Clamp(WidenUp(Nearest([](double a) { return std::atan(a); }, x)), -2.0, 2.0); }
  double tanh_down(double x) { return Clamp(WidenDown(Nearest([](double a) { return std::tanh(a); }, x)), -1.0, 1.0); }
  double tanh_up(double x) { return Clamp(WidenUp(Nearest([](double a) { return std::tanh(a); }, x)), -1.0, 1.0); }
  double sinh_down(double x) { return WidenDown(Nearest([](double a) { return std::sinh(a); }, x)); }
  double sinh_up(double x) { return WidenUp(Nearest([](double a) { return std::sinh(a); }, x)); }
  double cosh_down(double x) { return Clamp(WidenDown(Nearest([](double a) { return std::cosh(a); }, x)), 1.0, kInf); }
  double cosh_up(double x) { return WidenUp(Nearest([](double a) { return std::cosh(a); }, x)); }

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

/// The project's interval scalar. Closed under + - * / and the functions of interval_math.h.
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

/// Rigorous enclosure of the rational num/den (e.g. Exact(1, 10) contains 1/10 exactly).
/// @pre den != 0.
Interval Exact(long long num, long long den);

/// Enclosure of pi.
Interval Pi();

/// True when both ends are finite numbers (false for empty, NaN or unbounded intervals).
inline bool IsFinite(const Interval& x) {
  return std::isfinite(x.lower()) && std::isfinite(x.upper());
}
/// True when an end is NaN (the interval is empty).
inline bool IsEmpty(const Interval& x) { return std::isnan(x.lower()) || std::isnan(x.upper()); }

/// Certain comparisons: true only when the relation holds for every pair of points.
/// False for empty (NaN) operands.
inline bool CertainlyLess(const Interval& a, const Interval& b) { return a.upper() < b.lower(); }
inline bool CertainlyLessEq(const Interval& a, const Interval& b) { return a.upper() <= b.lower(); }
inline bool CertainlyPositive(const Interval& a) { return a.lower() > 0.0; }
inline bool CertainlyNegative(const Interval& a) { return a.upper() < 0.0; }
/// Possible comparisons: true when the relation holds for some pair of points. True for empty
/// (NaN) operands, so that a NaN never rules a violation out.
inline bool PossiblyLess(const Interval& a, const Interval& b) { return !(a.lower() >= b.upper()); }
inline bool PossiblyPositive(const Interval& a) { return !(a.upper() <= 0.0); }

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

/// Runs the rounding self-test (1/3, sums of 0.1, sqrt of a literal, cos(pi_d), exp near the
/// known bad case). Returns an empty string when rounding is correct, else a description of the
/// first failure. The CLI refuses to certify when it fails.
std::string RoundingSelfTest();

}  // namespace fbv::bounds

#pragma once
/// @file
/// Forward-mode automatic differentiation: a dual number Dual<T, N> = (value, gradient) over a
/// scalar T (double, Interval or FastInterval) with a gradient of N components (N = kDynamic for a
/// run-time size), plus Gradient(f, x) and Jacobian(f, x) for templated functors.
///
/// Over an interval scalar a Dual is an enclosure: for every point of the input boxes, the value
/// and the gradient of the differentiated function at that point lie in `v` and `d`.
///
/// Nonsmooth functions (abs, min, max) over an interval scalar: when the kink may be inside the
/// box (abs of an interval containing 0, min/max of overlapping values) the derivative is the
/// componentwise hull of both one-sided derivatives. This encloses Clarke's generalized gradient
/// of the composed function at every point of the box (the Clarke gradient of abs at 0 is
/// [-1, 1]; of min(a, b) at a tie, co{a', b'}), i.e. a Clarke-gradient enclosure; it is what a
/// Lipschitz bound or a mean-value form needs. Over double a tie takes one side: abs(0) has
/// derivative +d, min(a, b) and max(a, b) take `a` when a.v == b.v; document at the call site
/// where this matters (a double derivative at a kink is one element of the Clarke gradient).
///
/// sqrt at 0 and log at 0 give unbounded (or NaN) derivatives, never a finite wrong one.
/// FastInterval duals are valid only inside an UpwardScope (see interval.h).

#include <string>
#include <stdexcept>
#include <Eigen/Core>

#include <array>
#include <cmath>
#include <concepts>
#include <type_traits>
#include <vector>

#include "bounds/eigen_interval.h"
#include "bounds/interval.h"

namespace fbv::bounds {

/// Gradient size chosen at run time.
inline constexpr int kDynamic = -1;

/// True for Boost interval types (Interval, FastInterval).
template <typename T>
struct IsBoostInterval : std::false_type {};
template <typename B, typename P>
struct IsBoostInterval<boost::numeric::interval<B, P>> : std::true_type {};
template <typename T>
inline constexpr bool kIsInterval = IsBoostInterval<T>::value;

/// x^2 with the tight interval form, for interval types other than Interval (FastInterval).
template <typename T>
  requires(kIsInterval<T> && !std::same_as<T, Interval>)
T Square(const T& x) {
  return boost::numeric::square(x);
}

namespace dual_detail {

/// Hull of two scalars (intervals only) that stays empty when either is empty (bounds::Hull): a
/// derivative that could not be enclosed (empty) must never be dropped from a Clarke hull.
template <typename T>
T Hull(const T& a, const T& b) {
  return ::fbv::bounds::Hull(a, b);
}

/// Scalar square for any T (interval: tight form).
template <typename T>
T Sq(const T& x) {
  if constexpr (kIsInterval<T>) {
    return boost::numeric::square(x);
  } else {
    return x * x;
  }
}

template <typename T, int N>
struct Storage {
  using type = std::array<T, N>;
};
template <typename T>
struct Storage<T, kDynamic> {
  using type = std::vector<T>;
};

}  // namespace dual_detail

/// A forward-mode dual number: value `v` and gradient `d` (d[i] = dv/dx_i).
/// @tparam T double, Interval or FastInterval.
/// @tparam N gradient size, or kDynamic.
template <typename T, int N>
class Dual {
 public:
  using Scalar = T;
  using Grad = typename dual_detail::Storage<T, N>::type;

  /// A constant (zero gradient). For kDynamic the gradient is empty, i.e. treated as zero of any
  /// size by the arithmetic below.
  Dual() : v(T(0.0)) { Fill(T(0.0)); }
  Dual(const T& value) : v(value) { Fill(T(0.0)); }  // NOLINT: implicit, like a scalar
  template <typename U>
    requires(std::same_as<U, double> && !std::same_as<T, double>)
  Dual(U value) : v(T(value)) {  // NOLINT
    Fill(T(0.0));
  }
  /// The i-th independent variable of `size` (size must equal N for fixed N).
  static Dual Variable(const T& value, int i, int size = N) {
    Dual r;
    r.v = value;
    if constexpr (N == kDynamic) r.d.assign(size, T(0.0));
    r.d[i] = T(1.0);
    return r;
  }

  int size() const { return static_cast<int>(d.size()); }

  T v;
  Grad d;

 private:
  void Fill(const T& z) {
    if constexpr (N != kDynamic) d.fill(z);
  }
};

namespace dual_detail {

/// r.d = a * x.d (gradient scaling), sized like x.
template <typename T, int N>
Dual<T, N> Scaled(const T& value, const T& a, const Dual<T, N>& x) {
  Dual<T, N> r(value);
  if constexpr (N == kDynamic) r.d.resize(x.d.size(), T(0.0));
  for (std::size_t i = 0; i < x.d.size(); ++i) r.d[i] = a * x.d[i];
  return r;
}

/// r.d = a * x.d + b * y.d, with sizes reconciled for kDynamic (an empty gradient is zero).
template <typename T, int N, typename Fa, typename Fb>
Dual<T, N> Combine(const T& value, const Dual<T, N>& x, Fa fa, const Dual<T, N>& y, Fb fb) {
  Dual<T, N> r(value);
  if constexpr (N == kDynamic) {
    const std::size_t n = std::max(x.d.size(), y.d.size());
    r.d.assign(n, T(0.0));
    for (std::size_t i = 0; i < n; ++i) {
      const bool hx = i < x.d.size(), hy = i < y.d.size();
      if (hx && hy) r.d[i] = fa(x.d[i]) + fb(y.d[i]);
      else if (hx) r.d[i] = fa(x.d[i]);
      else r.d[i] = fb(y.d[i]);
    }
  } else {
    for (int i = 0; i < N; ++i) r.d[i] = fa(x.d[i]) + fb(y.d[i]);
  }
  return r;
}

/// Componentwise hull of two gradients (interval scalars).
template <typename T, int N>
Dual<T, N> HullGrad(const T& value, const Dual<T, N>& x, const Dual<T, N>& y) {
  Dual<T, N> r(value);
  const std::size_t n = std::max(x.d.size(), y.d.size());
  if constexpr (N == kDynamic) r.d.assign(n, T(0.0));
  for (std::size_t i = 0; i < n; ++i) {
    const T a = i < x.d.size() ? x.d[i] : T(0.0);
    const T b = i < y.d.size() ? y.d[i] : T(0.0);
    r.d[i] = Hull(a, b);
  }
  return r;
}

}  // namespace dual_detail

// ---- arithmetic -------------------------------------------------------------------------------

template <typename T, int N>
Dual<T, N> operator-(const Dual<T, N>& x) {
  return dual_detail::Scaled(-x.v, T(-1.0), x);
}
template <typename T, int N>
Dual<T, N> operator+(const Dual<T, N>& x, const Dual<T, N>& y) {
  return dual_detail::Combine(
      x.v + y.v, x, [](const T& a) { return a; }, y, [](const T& b) { return b; });
}
template <typename T, int N>
Dual<T, N> operator-(const Dual<T, N>& x, const Dual<T, N>& y) {
  return dual_detail::Combine(
      x.v - y.v, x, [](const T& a) { return a; }, y, [](const T& b) { return -b; });
}
template <typename T, int N>
Dual<T, N> operator*(const Dual<T, N>& x, const Dual<T, N>& y) {
  const T xv = x.v, yv = y.v;
  return dual_detail::Combine(
      xv * yv, x, [&](const T& a) { return yv * a; }, y, [&](const T& b) { return xv * b; });
}
template <typename T, int N>
Dual<T, N> operator/(const Dual<T, N>& x, const Dual<T, N>& y) {
  const T q = x.v / y.v;
  const T yv = y.v;
  return dual_detail::Combine(
      q, x, [&](const T& a) { return a / yv; }, y, [&](const T& b) { return -(q * b) / yv; });
}

// Mixed with a scalar (the scalar argument is not deduced, so a double converts to T).
template <typename T, int N>
Dual<T, N> operator+(const Dual<T, N>& x, const std::type_identity_t<T>& c) {
  Dual<T, N> r = x;
  r.v = x.v + c;
  return r;
}
template <typename T, int N>
Dual<T, N> operator+(const std::type_identity_t<T>& c, const Dual<T, N>& x) {
  return x + c;
}
template <typename T, int N>
Dual<T, N> operator-(const Dual<T, N>& x, const std::type_identity_t<T>& c) {
  Dual<T, N> r = x;
  r.v = x.v - c;
  return r;
}
template <typename T, int N>
Dual<T, N> operator-(const std::type_identity_t<T>& c, const Dual<T, N>& x) {
  return dual_detail::Scaled(c - x.v, T(-1.0), x);
}
template <typename T, int N>
Dual<T, N> operator*(const Dual<T, N>& x, const std::type_identity_t<T>& c) {
  return dual_detail::Scaled(x.v * c, c, x);
}
template <typename T, int N>
Dual<T, N> operator*(const std::type_identity_t<T>& c, const Dual<T, N>& x) {
  return x * c;
}
template <typename T, int N>
Dual<T, N> operator/(const Dual<T, N>& x, const std::type_identity_t<T>& c) {
  Dual<T, N> r(x.v / c);
  if constexpr (N == kDynamic) r.d.resize(x.d.size(), T(0.0));
  for (std::size_t i = 0; i < x.d.size(); ++i) r.d[i] = x.d[i] / c;
  return r;
}
template <typename T, int N>
Dual<T, N> operator/(const std::type_identity_t<T>& c, const Dual<T, N>& x) {
  return Dual<T, N>(c) / x;
}

template <typename T, int N, typename U>
Dual<T, N>& operator+=(Dual<T, N>& x, const U& y) {
  return x = x + y;
}
template <typename T, int N, typename U>
Dual<T, N>& operator-=(Dual<T, N>& x, const U& y) {
  return x = x - y;
}
template <typename T, int N, typename U>
Dual<T, N>& operator*=(Dual<T, N>& x, const U& y) {
  return x = x * y;
}
template <typename T, int N, typename U>
Dual<T, N>& operator/=(Dual<T, N>& x, const U& y) {
  return x = x / y;
}

// ---- elementary functions (chain rule: f(x).d = f'(x.v) * x.d) -------------------------------

template <typename T, int N>
Dual<T, N> sin(const Dual<T, N>& x) {
  using std::cos, std::sin;
  return dual_detail::Scaled(T(sin(x.v)), T(cos(x.v)), x);
}
template <typename T, int N>
Dual<T, N> cos(const Dual<T, N>& x) {
  using std::cos, std::sin;
  return dual_detail::Scaled(T(cos(x.v)), T(-sin(x.v)), x);
}
template <typename T, int N>
Dual<T, N> tan(const Dual<T, N>& x) {
  using std::tan;
  const T t = tan(x.v);
  return dual_detail::Scaled(t, T(1.0 + dual_detail::Sq(t)), x);
}
template <typename T, int N>
Dual<T, N> exp(const Dual<T, N>& x) {
  using std::exp;
  const T e = exp(x.v);
  return dual_detail::Scaled(e, e, x);
}
template <typename T, int N>
Dual<T, N> log(const Dual<T, N>& x) {
  using std::log;
  return dual_detail::Scaled(T(log(x.v)), T(T(1.0) / x.v), x);
}
template <typename T, int N>
Dual<T, N> sqrt(const Dual<T, N>& x) {
  using std::sqrt;
  const T r = sqrt(x.v);
  return dual_detail::Scaled(r, T(T(1.0) / (T(2.0) * r)), x);
}
/// x^n for an integer n (n = 0 gives the constant 1).
template <typename T, int N>
Dual<T, N> pow(const Dual<T, N>& x, int n) {
  using std::pow;
  if (n == 0) return dual_detail::Scaled(T(1.0), T(0.0), x);
  if constexpr (kIsInterval<T>) {
    // bounds/interval.h's pow: x^0 = [1, 1] (the derivative of x^1 on [0, 0] included), empty for
    // n < 0 when 0 may be in x.
    return dual_detail::Scaled(T(detail::pow(x.v, n)), T(T(static_cast<double>(n)) * detail::pow(x.v, n - 1)), x);
  } else {
    return dual_detail::Scaled(T(pow(x.v, n)), T(n * pow(x.v, n - 1)), x);
  }
}
template <typename T, int N>
Dual<T, N> atan(const Dual<T, N>& x) {
  using std::atan;
  return dual_detail::Scaled(T(atan(x.v)), T(T(1.0) / (T(1.0) + dual_detail::Sq(x.v))), x);
}
template <typename T, int N>
Dual<T, N> tanh(const Dual<T, N>& x) {
  using std::tanh;
  const T t = tanh(x.v);
  return dual_detail::Scaled(t, T(T(1.0) - dual_detail::Sq(t)), x);
}
/// x^2 with the tight value enclosure.
template <typename T, int N>
Dual<T, N> Square(const Dual<T, N>& x) {
  return dual_detail::Scaled(dual_detail::Sq(x.v), T(T(2.0) * x.v), x);
}

/// Nested duals (second order, Dual<Dual<S>>): the innermost value, for sign tests at kinks.
template <typename T>
struct IsDualNumber : std::false_type {};
template <typename S, int M>
struct IsDualNumber<Dual<S, M>> : std::true_type {};
template <typename T>
const auto& InnermostValue(const T& x) {
  if constexpr (IsDualNumber<T>::value) return InnermostValue(x.v);
  else return x;
}
/// Sign of the innermost value of a nested dual: +1 / -1 when certain, 0 when it may vanish.
template <typename T>
int CertainSign(const T& x) {
  const auto& v = InnermostValue(x);
  if constexpr (kIsInterval<std::decay_t<decltype(v)>>) return v.lower() > 0.0 ? 1 : (v.upper() < 0.0 ? -1 : 0);
  else return v > 0.0 ? 1 : (v < 0.0 ? -1 : 0);
}
[[noreturn]] inline void SecondOrderKink(const char* op) {
  throw std::domain_error(std::string("second-order dual: ") + op +
                          " at a possible kink has no Hessian (use the first-order dual there)");
}

/// |x|. Interval: when 0 may be in x.v the derivative is hull(d, -d) (Clarke enclosure).
/// double: derivative +d at x.v == 0. Nested duals (second order): the branch where the sign is
/// certain, else std::domain_error (no Hessian at a kink; same for min and max).
template <typename T, int N>
Dual<T, N> abs(const Dual<T, N>& x) {
  if constexpr (kIsInterval<T>) {
    if (x.v.lower() > 0.0) return x;
    if (x.v.upper() < 0.0) return -x;
    return dual_detail::HullGrad(T(boost::numeric::abs(x.v)), x, -x);
  } else if constexpr (IsDualNumber<T>::value) {
    const int sign = CertainSign(x.v);
    if (sign == 0) SecondOrderKink("abs");
    return sign > 0 ? x : -x;
  } else {
    return x.v < 0.0 ? -x : x;
  }
}
/// min(a, b). Interval: when the values overlap, the derivative is the hull of both.
template <typename T, int N>
Dual<T, N> min(const Dual<T, N>& a, const Dual<T, N>& b) {
  if constexpr (kIsInterval<T>) {
    if (a.v.upper() < b.v.lower()) return a;
    if (b.v.upper() < a.v.lower()) return b;
    return dual_detail::HullGrad(T(boost::numeric::min(a.v, b.v)), a, b);
  } else if constexpr (IsDualNumber<T>::value) {
    const int sign = CertainSign(T(a.v - b.v));
    if (sign == 0) SecondOrderKink("min");
    return sign < 0 ? a : b;
  } else {
    return b.v < a.v ? b : a;
  }
}
/// max(a, b). Interval: when the values overlap, the derivative is the hull of both.
template <typename T, int N>
Dual<T, N> max(const Dual<T, N>& a, const Dual<T, N>& b) {
  if constexpr (kIsInterval<T>) {
    if (a.v.lower() > b.v.upper()) return a;
    if (b.v.lower() > a.v.upper()) return b;
    return dual_detail::HullGrad(T(boost::numeric::max(a.v, b.v)), a, b);
  } else if constexpr (IsDualNumber<T>::value) {
    const int sign = CertainSign(T(a.v - b.v));
    if (sign == 0) SecondOrderKink("max");
    return sign > 0 ? a : b;
  } else {
    return b.v > a.v ? b : a;
  }
}

// ---- gradients and Jacobians of templated functors ----------------------------------------------

/// Value and gradient of a scalar function.
template <typename T>
struct ValueGradient {
  T value;
  Eigen::Matrix<T, Eigen::Dynamic, 1> gradient;
};

/// Value and Jacobian of a vector function.
template <typename T>
struct ValueJacobian {
  Eigen::Matrix<T, Eigen::Dynamic, 1> value;
  Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> jacobian;
};

/// Seeds x as independent variables: x_i -> Dual::Variable(x_i, i).
template <int N = kDynamic, typename T>
Eigen::Matrix<Dual<T, N>, Eigen::Dynamic, 1> Seed(const Eigen::Matrix<T, Eigen::Dynamic, 1>& x) {
  Eigen::Matrix<Dual<T, N>, Eigen::Dynamic, 1> xd(x.size());
  for (int i = 0; i < x.size(); ++i) xd[i] = Dual<T, N>::Variable(x[i], i, static_cast<int>(x.size()));
  return xd;
}

/// Value and gradient of f at x (T = double) or enclosures over the box x (T = Interval).
/// `f` is a functor callable with an Eigen column vector of Dual<T, N> (dynamic rows) returning
/// Dual<T, N>. N = kDynamic works for any size; a fixed N (== x.size()) avoids allocations.
template <int N = kDynamic, typename T, typename F>
ValueGradient<T> Gradient(F&& f, const Eigen::Matrix<T, Eigen::Dynamic, 1>& x) {
  const auto y = f(Seed<N>(x));
  ValueGradient<T> r{y.v, Eigen::Matrix<T, Eigen::Dynamic, 1>::Constant(x.size(), T(0.0))};
  for (int i = 0; i < static_cast<int>(y.d.size()) && i < x.size(); ++i) r.gradient[i] = y.d[i];
  return r;
}

/// Value and Jacobian (rows = outputs) of a vector function f at x or over the box x.
/// `f` returns an Eigen column vector of Dual<T, N>.
template <int N = kDynamic, typename T, typename F>
ValueJacobian<T> Jacobian(F&& f, const Eigen::Matrix<T, Eigen::Dynamic, 1>& x) {
  const auto y = f(Seed<N>(x));
  ValueJacobian<T> r;
  r.value.resize(y.size());
  r.jacobian = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>::Constant(y.size(), x.size(), T(0.0));
  for (int k = 0; k < y.size(); ++k) {
    r.value[k] = y[k].v;
    for (int i = 0; i < static_cast<int>(y[k].d.size()) && i < x.size(); ++i) r.jacobian(k, i) = y[k].d[i];
  }
  return r;
}

}  // namespace fbv::bounds

namespace Eigen {
/// Eigen support for matrices of duals (arithmetic only).
template <typename T, int N>
struct NumTraits<fbv::bounds::Dual<T, N>> : GenericNumTraits<fbv::bounds::Dual<T, N>> {
  using Real = fbv::bounds::Dual<T, N>;
  using NonInteger = fbv::bounds::Dual<T, N>;
  using Nested = fbv::bounds::Dual<T, N>;
  using Literal = fbv::bounds::Dual<T, N>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 3 * (N > 0 ? N : 4),
    MulCost = 3 * (N > 0 ? N : 4)
  };
  static inline Real epsilon() { return Real(T(std::numeric_limits<double>::epsilon())); }
  static inline Real dummy_precision() { return Real(T(1e-12)); }
  static inline Real highest() { return Real(T(std::numeric_limits<double>::max())); }
  static inline Real lowest() { return Real(T(-std::numeric_limits<double>::max())); }
  static inline int digits10() { return 15; }
};
}  // namespace Eigen

#pragma once
/// @file
/// GoogleTest assertions for intervals (header-only). Each returns ::testing::AssertionResult, so a
/// failure prints the intervals with 17 digits:
///   EXPECT_TRUE(Encloses(enclosure, exact_value));
///   EXPECT_TRUE(EnclosesWithWidth(enclosure, exact_value, 1e-12));
///   EXPECT_TRUE(EnclosesInterval(outer, inner));
///   EXPECT_TRUE(IsCertifiablyFinite(x));
/// Works for Interval and FastInterval (any type with lower() and upper()).

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

namespace fbv::test {

/// "[lo, hi]" with 17 significant digits.
template <typename I>
std::string IntervalToString(const I& x) {
  std::ostringstream s;
  s.precision(17);
  s << "[" << x.lower() << ", " << x.upper() << "]";
  return s.str();
}

/// x is non-empty, contains `value` (a double taken as exact), and has no NaN end.
template <typename I>
::testing::AssertionResult Encloses(const I& x, double value) {
  if (std::isnan(x.lower()) || std::isnan(x.upper()) || std::isnan(value))
    return ::testing::AssertionFailure() << IntervalToString(x) << " or the value " << value << " is NaN";
  if (x.lower() <= value && value <= x.upper()) return ::testing::AssertionSuccess();
  std::ostringstream s;
  s.precision(17);
  s << IntervalToString(x) << " does not contain " << value;
  return ::testing::AssertionFailure() << s.str();
}

/// Encloses(x, value), and x is finite with width hi - lo <= max_width (catches [-inf, inf]).
template <typename I>
::testing::AssertionResult EnclosesWithWidth(const I& x, double value, double max_width) {
  ::testing::AssertionResult r = Encloses(x, value);
  if (!r) return r;
  const double w = x.upper() - x.lower();
  if (std::isfinite(x.lower()) && std::isfinite(x.upper()) && w <= max_width) return ::testing::AssertionSuccess();
  std::ostringstream s;
  s.precision(17);
  s << IntervalToString(x) << " contains " << value << " but its width " << w << " exceeds " << max_width;
  return ::testing::AssertionFailure() << s.str();
}

/// inner is a subset of outer (both non-empty).
template <typename I, typename J>
::testing::AssertionResult EnclosesInterval(const I& outer, const J& inner) {
  const bool empty = std::isnan(outer.lower()) || std::isnan(outer.upper()) || std::isnan(inner.lower()) ||
                     std::isnan(inner.upper());
  if (!empty && outer.lower() <= inner.lower() && inner.upper() <= outer.upper())
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << IntervalToString(outer) << " does not enclose " << IntervalToString(inner);
}

/// Both ends finite (so the interval could support a CERTIFIED verdict).
template <typename I>
::testing::AssertionResult IsCertifiablyFinite(const I& x) {
  if (std::isfinite(x.lower()) && std::isfinite(x.upper())) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << IntervalToString(x) << " is empty or unbounded";
}

}  // namespace fbv::test

#pragma once
/// @file
/// Decimal output of doubles and intervals for people, rounded in a chosen direction.
///
/// Every function here is exact: it works on the complete decimal expansion of the double
/// (std::to_chars with 767 digits), never on `printf("%.6g")`, whose round-to-nearest output can
/// lie on the wrong side of the bound it prints.
///
/// Which direction to use for a certified number:
///  - an enclosure [lo, hi] of a quantity: FormatInterval (lo printed down, hi printed up);
///  - "quantity <= b" (an upper bound on a constant such as LipL or Mtilde): FormatUp(b), also
///    called FormatUpperBound;
///  - "quantity >= b" (a lower bound such as a certified decay rate wbar): FormatDown(b), also
///    called FormatLowerBound;
///  - "every parameter value p <= pmax is admissible" (a sampling period delta, a radius):
///    FormatSafeUpperLimit(pmax) rounds DOWN, so the printed limit is itself admissible;
///  - "every p >= pmin is admissible": FormatSafeLowerLimit(pmin) rounds UP.
///
/// Output format: at most `significant_digits` significant digits, trailing zeros removed, fixed
/// notation when the decimal exponent e satisfies -5 <= e < significant_digits, else scientific
/// ("1.25e-07"). Special values print as "inf", "-inf", "nan"; zero as "0".
/// `significant_digits` is clamped to [1, 767].

#include <optional>
#include <string>
#include <string_view>

#include "bounds/interval.h"

namespace fbv::bounds {

/// Shortest decimal string that parses back (strtod, round-to-nearest) to exactly x.
std::string FormatExact(double x);

/// Decimal string with at most significant_digits digits whose value is <= x (largest such).
std::string FormatDown(double x, int significant_digits);

/// Decimal string with at most significant_digits digits whose value is >= x (smallest such).
std::string FormatUp(double x, int significant_digits);

/// "[lo, hi]" with lo printed by FormatDown and hi by FormatUp, so the printed interval contains
/// x. An empty interval (NaN ends) prints as "[empty]".
std::string FormatInterval(const Interval& x, int significant_digits);

/// Upper bound b of a quantity ("quantity <= b"), printed rounded up. Same as FormatUp.
inline std::string FormatUpperBound(double b, int significant_digits) {
  return FormatUp(b, significant_digits);
}
/// Lower bound b of a quantity ("quantity >= b"), printed rounded down. Same as FormatDown.
inline std::string FormatLowerBound(double b, int significant_digits) {
  return FormatDown(b, significant_digits);
}
/// The largest certified admissible value of a parameter (every p <= pmax is admissible), printed
/// rounded down so that the printed number is admissible too. Same as FormatDown.
inline std::string FormatSafeUpperLimit(double pmax, int significant_digits) {
  return FormatDown(pmax, significant_digits);
}
/// The smallest certified admissible value of a parameter (every p >= pmin is admissible), printed
/// rounded up. Same as FormatUp.
inline std::string FormatSafeLowerLimit(double pmin, int significant_digits) {
  return FormatUp(pmin, significant_digits);
}

/// Rigorous enclosure of a decimal literal such as "0.1", "-2.5e-3" or "7": a point interval when
/// the decimal is a double, else the two neighbouring doubles around it. Accepts an optional sign,
/// digits with an optional '.', and an optional exponent. Returns nullopt for anything else
/// (including "inf", "nan", hex floats, blanks and trailing text). A literal beyond the double
/// range encloses it with an infinite end ("1e999" gives [DBL_MAX, inf]).
std::optional<Interval> ParseEnclosure(std::string_view text);

}  // namespace fbv::bounds

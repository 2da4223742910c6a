#include "bounds/float_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

namespace fbv::bounds {
namespace {

/// A non-negative decimal 0.digits x 10^exp10; digits has no leading or trailing zeros (empty for 0).
struct Decimal {
  std::string digits;
  long long exp10 = 0;
};

constexpr int kMaxDigits = 767;

/// The exact decimal expansion of |x| (x finite).
Decimal ExactDecimal(double x) {
  Decimal d;
  x = std::fabs(x);
  if (x == 0.0) return d;
  char buf[kMaxDigits + 32];
  const auto res = std::to_chars(buf, buf + sizeof(buf), x, std::chars_format::scientific, kMaxDigits);
  const std::string_view s(buf, static_cast<size_t>(res.ptr - buf));
  const size_t e = s.find('e');
  d.digits.push_back(s[0]);
  d.digits.append(s.substr(2, e - 2));
  int exponent = 0;
  std::from_chars(s.data() + e + 1 + (s[e + 1] == '+'), s.data() + s.size(), exponent);
  d.exp10 = exponent + 1;
  while (!d.digits.empty() && d.digits.back() == '0') d.digits.pop_back();
  return d;
}

/// Rounds |d| to at most n significant digits, away from zero when up, else toward zero.
Decimal RoundDigits(Decimal d, int n, bool up) {
  if (static_cast<int>(d.digits.size()) <= n) return d;
  d.digits.resize(static_cast<size_t>(n));  // the dropped tail is non-zero (no trailing zeros)
  if (up) {
    int i = n - 1;
    while (i >= 0 && d.digits[static_cast<size_t>(i)] == '9') d.digits[static_cast<size_t>(i--)] = '0';
    if (i < 0) {
      d.digits.insert(d.digits.begin(), '1');
      d.digits.pop_back();
      ++d.exp10;
    } else {
      ++d.digits[static_cast<size_t>(i)];
    }
  }
  while (!d.digits.empty() && d.digits.back() == '0') d.digits.pop_back();
  return d;
}

/// Writes sign * 0.digits x 10^exp10 in fixed or scientific notation (see float_io.h).
std::string Render(bool negative, const Decimal& d, int n) {
  if (d.digits.empty()) return "0";
  std::string out = negative ? "-" : "";
  const long long e = d.exp10 - 1;  // exponent of the leading digit
  const std::string& g = d.digits;
  if (e >= -5 && e < n) {
    if (e < 0) {
      out += "0.";
      out.append(static_cast<size_t>(-e - 1), '0');
      out += g;
    } else if (static_cast<long long>(g.size()) <= e + 1) {
      out += g;
      out.append(static_cast<size_t>(e + 1 - static_cast<long long>(g.size())), '0');
    } else {
      out.append(g, 0, static_cast<size_t>(e + 1));
      out += '.';
      out.append(g, static_cast<size_t>(e + 1));
    }
  } else {
    out += g[0];
    if (g.size() > 1) {
      out += '.';
      out.append(g, 1);
    }
    out += 'e';
    out += e < 0 ? '-' : '+';
    const long long ae = e < 0 ? -e : e;
    if (ae < 10) out += '0';
    out += std::to_string(ae);
  }
  return out;
}

std::string FormatDirected(double x, int significant_digits, bool toward_plus_inf) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  const int n = std::clamp(significant_digits, 1, kMaxDigits);
  const bool negative = std::signbit(x) && x != 0.0;
  // Rounding toward +inf moves the magnitude up for positive x and down for negative x.
  const bool magnitude_up = toward_plus_inf != negative;
  return Render(negative, RoundDigits(ExactDecimal(x), n, magnitude_up), n);
}

/// Three-way comparison of non-negative decimals.
int Compare(const Decimal& a, const Decimal& b) {
  if (a.digits.empty() || b.digits.empty()) {
    return static_cast<int>(!a.digits.empty()) - static_cast<int>(!b.digits.empty());
  }
  if (a.exp10 != b.exp10) return a.exp10 < b.exp10 ? -1 : 1;
  const int c = a.digits.compare(b.digits);
  return (c > 0) - (c < 0);
}

/// Three-way comparison of the signed decimal (negative, d) with the double r.
int CompareSigned(bool negative, const Decimal& d, double r) {
  if (std::isinf(r)) return r > 0 ? -1 : 1;
  const bool d_neg = negative && !d.digits.empty();
  const bool r_neg = r < 0.0;
  if (d_neg != r_neg) {
    if (d.digits.empty() && r == 0.0) return 0;
    return d_neg ? -1 : 1;
  }
  const int c = Compare(d, ExactDecimal(r));
  return d_neg ? -c : c;
}

}  // namespace

std::string FormatExact(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), x);
  return std::string(buf, res.ptr);
}

std::string FormatDown(double x, int significant_digits) {
  return FormatDirected(x, significant_digits, false);
}

std::string FormatUp(double x, int significant_digits) {
  return FormatDirected(x, significant_digits, true);
}

std::string FormatInterval(const Interval& x, int significant_digits) {
  if (IsEmpty(x)) return "[empty]";
  return "[" + FormatDown(x.lower(), significant_digits) + ", " + FormatUp(x.upper(), significant_digits) +
         "]";
}

std::optional<Interval> ParseEnclosure(std::string_view text) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  size_t i = 0;
  bool negative = false;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) negative = text[i++] == '-';
  Decimal d;
  long long point_shift = 0;  // digits before the point, not counting leading zeros
  bool any_digit = false, seen_point = false, leading = true;
  long long leading_zeros_after_point = 0;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '.' && !seen_point) {
      seen_point = true;
    } else if (c >= '0' && c <= '9') {
      any_digit = true;
      if (leading && c == '0') {
        if (seen_point) ++leading_zeros_after_point;
        continue;
      }
      leading = false;
      if (!seen_point) ++point_shift;
      d.digits.push_back(c);
    } else {
      break;
    }
  }
  if (!any_digit) return std::nullopt;
  long long exponent = 0;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    bool exp_negative = false;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) exp_negative = text[i++] == '-';
    bool exp_digit = false;
    for (; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i) {
      exp_digit = true;
      if (exponent < 1000000000LL) exponent = exponent * 10 + (text[i] - '0');
    }
    if (!exp_digit) return std::nullopt;
    if (exp_negative) exponent = -exponent;
  }
  if (i != text.size()) return std::nullopt;
  while (!d.digits.empty() && d.digits.back() == '0') d.digits.pop_back();
  d.exp10 = (point_shift > 0 ? point_shift : -leading_zeros_after_point) + exponent;
  if (d.digits.empty()) return Interval(0.0);

  // A nearby double from the library, then exact steps to the doubles on either side.
  const size_t unsigned_start = (text[0] == '+' || text[0] == '-') ? 1 : 0;
  double r = 0.0;
  const auto parsed = std::from_chars(text.data() + unsigned_start, text.data() + text.size(), r);
  if (parsed.ec == std::errc::result_out_of_range) r = d.exp10 > 0 ? kInf : 0.0;
  if (negative) r = -r;
  double lo = r, hi = r;
  while (CompareSigned(negative, d, lo) < 0) lo = std::nextafter(lo, -kInf);
  while (CompareSigned(negative, d, hi) > 0) hi = std::nextafter(hi, kInf);
  if (CompareSigned(negative, d, lo) == 0) return Interval(lo);
  if (CompareSigned(negative, d, hi) == 0) return Interval(hi);
  if (hi == r) hi = std::nextafter(lo, kInf);
  if (lo == r) lo = std::nextafter(hi, -kInf);
  return Interval(lo, hi, true);
}

}  // namespace fbv::bounds

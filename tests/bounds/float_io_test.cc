#include "bounds/float_io.h"

#include <gtest/gtest.h>
#include <mpfr.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>

namespace fbv::bounds {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The decimal string s rounded to 53 bits in direction rnd (MPFR, correctly rounded). Since every
/// double is a 53-bit number, value(s) <= x iff RoundTo53(s, RNDU) <= x, and value(s) >= x iff
/// RoundTo53(s, RNDD) >= x; for exponents within the normal double range the result is a double.
double RoundTo53(const std::string& s, mpfr_rnd_t rnd) {
  mpfr_t v;
  mpfr_init2(v, 53);
  char* end = nullptr;
  mpfr_strtofr(v, s.c_str(), &end, 10, rnd);
  EXPECT_EQ(*end, '\0') << "MPFR did not parse all of " << s;
  const double d = mpfr_get_d(v, rnd);
  mpfr_clear(v);
  return d;
}

int SignificantDigits(const std::string& s) {
  int n = 0;
  bool leading = true;
  std::string mantissa = s.substr(0, s.find('e'));
  while (!mantissa.empty() && (mantissa.back() == '0' || mantissa.back() == '.')) {
    if (mantissa.find('.') == std::string::npos) break;  // integer zeros are significant placeholders
    mantissa.pop_back();
  }
  for (char c : mantissa) {
    if (c < '0' || c > '9') continue;
    if (leading && c == '0') continue;
    leading = false;
    ++n;
  }
  if (mantissa.find('.') == std::string::npos) {  // "12300": trailing zeros are not counted
    while (n > 1 && mantissa.back() == '0') {
      mantissa.pop_back();
      --n;
    }
  }
  return n;
}

double RandomFiniteDouble(std::mt19937_64& rng) {
  for (;;) {
    const std::uint64_t bits = rng();
    double x;
    std::memcpy(&x, &bits, sizeof(x));
    if (std::isfinite(x)) return x;
  }
}

TEST(FloatIoTest, KnownValues) {
  EXPECT_EQ(FormatDown(0.1, 6), "0.1");  // the double 0.1 is 0.1000000000000000055...
  EXPECT_EQ(FormatUp(0.1, 6), "0.100001");
  EXPECT_EQ(FormatUp(-0.1, 6), "-0.1");
  EXPECT_EQ(FormatDown(-0.1, 6), "-0.100001");
  EXPECT_EQ(FormatDown(1.0 / 3.0, 3), "0.333");
  EXPECT_EQ(FormatUp(1.0 / 3.0, 3), "0.334");
  EXPECT_EQ(FormatDown(2.0 / 3.0, 3), "0.666");
  EXPECT_EQ(FormatUp(2.0 / 3.0, 3), "0.667");
  EXPECT_EQ(FormatDown(1.0, 3), "1");
  EXPECT_EQ(FormatUp(1.0, 3), "1");
  EXPECT_EQ(FormatUp(999.96, 4), "1000");
  EXPECT_EQ(FormatDown(999.96, 4), "999.9");
  EXPECT_EQ(FormatUp(9999.6, 4), "1e+04");
  EXPECT_EQ(FormatDown(123456.0, 3), "1.23e+05");
  EXPECT_EQ(FormatUp(123456.0, 3), "1.24e+05");
  EXPECT_EQ(FormatDown(123456.0, 6), "123456");
  EXPECT_EQ(FormatDown(std::ldexp(1.0, -30), 4), "9.313e-10");  // 9.31322574615478515625e-10
  EXPECT_EQ(FormatUp(std::ldexp(1.0, -30), 4), "9.314e-10");
  EXPECT_EQ(FormatDown(std::ldexp(1.0, -30), 30), "9.31322574615478515625e-10");
  EXPECT_EQ(FormatUp(0.00012, 2), "0.00013");  // 1.20000000000000003e-4
  EXPECT_EQ(FormatDown(0.00012, 2), "0.00012");
  EXPECT_EQ(FormatDown(1e300, 3), "1e+300");  // 1.0000000000000000525e300
  EXPECT_EQ(FormatUp(1e300, 3), "1.01e+300");
  EXPECT_EQ(FormatUp(std::numeric_limits<double>::max(), 3), "1.8e+308");
  EXPECT_EQ(FormatDown(std::numeric_limits<double>::max(), 3), "1.79e+308");
  EXPECT_EQ(FormatDown(std::numeric_limits<double>::denorm_min(), 2), "4.9e-324");
  EXPECT_EQ(FormatUp(std::numeric_limits<double>::denorm_min(), 2), "5e-324");
  EXPECT_EQ(FormatDown(0.0, 5), "0");
  EXPECT_EQ(FormatUp(-0.0, 5), "0");
  EXPECT_EQ(FormatDown(kInf, 5), "inf");
  EXPECT_EQ(FormatUp(-kInf, 5), "-inf");
  EXPECT_EQ(FormatDown(std::nan(""), 5), "nan");
  EXPECT_EQ(FormatUp(0.1, 0), "0.2");  // digits clamped to at least 1
}

TEST(FloatIoTest, SafeLimitsRoundTowardTheSafeSide) {
  // A certified admissible maximum of a parameter is printed down, an upper bound of a quantity up.
  EXPECT_EQ(FormatSafeUpperLimit(0.123456789, 3), "0.123");
  EXPECT_EQ(FormatUpperBound(0.123456789, 3), "0.124");
  EXPECT_EQ(FormatLowerBound(0.123456789, 3), "0.123");
  EXPECT_EQ(FormatSafeLowerLimit(0.123456789, 3), "0.124");
}

TEST(FloatIoTest, FormatIntervalRoundsOutward) {
  EXPECT_EQ(FormatInterval(Exact(1, 3), 4), "[0.3333, 0.3334]");
  EXPECT_EQ(FormatInterval(Interval(-2.0, 0.5), 4), "[-2, 0.5]");
  EXPECT_EQ(FormatInterval(Exact(-1, 10), 3), "[-0.101, -0.0999]");  // upper end -0.09999999999999999167
  EXPECT_EQ(FormatInterval(Interval(1.0, 2.0) * Interval(std::nan("")), 4), "[empty]");
  EXPECT_EQ(FormatInterval(Interval(1.0, kInf), 4), "[1, inf]");
}

TEST(FloatIoTest, FormatExactRoundTrips) {
  std::mt19937_64 rng(20261214);
  for (int i = 0; i < 200000; ++i) {
    const double x = RandomFiniteDouble(rng);
    const std::string s = FormatExact(x);
    ASSERT_EQ(std::strtod(s.c_str(), nullptr), x) << s;
  }
  EXPECT_EQ(FormatExact(0.1), "0.1");
  EXPECT_EQ(FormatExact(kInf), "inf");
}

TEST(FloatIoTest, RandomDoublesNeverPrintToTheWrongSide) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> digits(1, 17);
  for (int i = 0; i < 100000; ++i) {
    const double x = RandomFiniteDouble(rng);
    const int n = digits(rng);
    const std::string down = FormatDown(x, n), up = FormatUp(x, n);
    ASSERT_LE(RoundTo53(down, MPFR_RNDU), x) << down << " printed for " << FormatExact(x);
    ASSERT_GE(RoundTo53(up, MPFR_RNDD), x) << up << " printed for " << FormatExact(x);
    ASSERT_LE(SignificantDigits(down), n) << down;
    ASSERT_LE(SignificantDigits(up), n) << up;
    if (n == 17) {
      // 17 digits separate doubles: strtod of the result is x or its neighbour on the right side.
      const double pd = std::strtod(down.c_str(), nullptr), pu = std::strtod(up.c_str(), nullptr);
      ASSERT_TRUE(pd == x || pd == std::nextafter(x, -kInf)) << down << " for " << FormatExact(x);
      ASSERT_TRUE(pu == x || pu == std::nextafter(x, kInf)) << up << " for " << FormatExact(x);
    }
    if (down == up) {
      // Equal strings only when x itself has at most n digits.
      ASSERT_EQ(RoundTo53(down, MPFR_RNDD), x);
      ASSERT_EQ(RoundTo53(down, MPFR_RNDU), x);
    }
  }
}

TEST(FloatIoTest, RoundingIsTight) {
  // Between the n-digit results there is no other n-digit decimal: bumping the last digit of the
  // down result by one unit gives a value > x. Checked on numbers in (1, 10) where the unit is 10^(1-n).
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(1.0, 10.0);
  for (int i = 0; i < 20000; ++i) {
    const double x = u(rng);
    const int n = 1 + i % 15;
    const std::string down = FormatDown(x, n);
    mpfr_t v, unit;
    mpfr_inits2(200, v, unit, static_cast<mpfr_ptr>(nullptr));
    mpfr_set_str(v, down.c_str(), 10, MPFR_RNDN);  // exact enough at 200 bits for <= 17 digits
    mpfr_set_ui(unit, 10, MPFR_RNDN);
    mpfr_pow_si(unit, unit, 1 - n, MPFR_RNDN);
    mpfr_add(v, v, unit, MPFR_RNDN);
    ASSERT_GT(mpfr_cmp_d(v, x), 0) << down << " is not the largest " << n << "-digit value <= " << x;
    mpfr_clears(v, unit, static_cast<mpfr_ptr>(nullptr));
  }
}

TEST(FloatIoTest, ParseEnclosureKnownValues) {
  const auto tenth = ParseEnclosure("0.1");
  ASSERT_TRUE(tenth.has_value());
  EXPECT_EQ(tenth->lower(), std::nextafter(0.1, 0.0));
  EXPECT_EQ(tenth->upper(), 0.1);  // the double 0.1 is above 1/10
  const auto half = ParseEnclosure("-0.5e0");
  ASSERT_TRUE(half.has_value());
  EXPECT_EQ(half->lower(), -0.5);
  EXPECT_EQ(half->upper(), -0.5);
  const auto seven = ParseEnclosure("+007.000");
  ASSERT_TRUE(seven.has_value());
  EXPECT_EQ(seven->lower(), 7.0);
  EXPECT_EQ(seven->upper(), 7.0);
  const auto big = ParseEnclosure("1e999");
  ASSERT_TRUE(big.has_value());
  EXPECT_EQ(big->lower(), std::numeric_limits<double>::max());
  EXPECT_EQ(big->upper(), kInf);
  const auto tiny = ParseEnclosure("-1e-400");
  ASSERT_TRUE(tiny.has_value());
  EXPECT_EQ(tiny->lower(), -std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(tiny->upper(), 0.0);
  const auto zero = ParseEnclosure("-0.000e5");
  ASSERT_TRUE(zero.has_value());
  EXPECT_EQ(zero->lower(), 0.0);
  for (const char* bad : {"", "-", ".", "e5", "1e", "1.2.3", "0x1p3", "nan", "inf", " 1", "1 ", "1,5", "--1"}) {
    EXPECT_FALSE(ParseEnclosure(bad).has_value()) << "accepted '" << bad << "'";
  }
}

TEST(FloatIoTest, ParseEnclosureIsTheTightestEnclosure) {
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> ndig(1, 30), digit(0, 9), expo(-300, 300);
  for (int i = 0; i < 100000; ++i) {
    std::string s = (i % 2) ? "-" : "";
    const int n = ndig(rng);
    for (int k = 0; k < n; ++k) {
      s += static_cast<char>('0' + digit(rng));
      if (k == 0 && n > 1) s += '.';
    }
    s += "e" + std::to_string(expo(rng));
    const auto enc = ParseEnclosure(s);
    ASSERT_TRUE(enc.has_value()) << s;
    ASSERT_EQ(enc->lower(), RoundTo53(s, MPFR_RNDD)) << s;
    ASSERT_EQ(enc->upper(), RoundTo53(s, MPFR_RNDU)) << s;
  }
}

TEST(FloatIoTest, PrintedBoundsParseBackOnTheRightSide) {
  std::mt19937_64 rng(5);
  for (int i = 0; i < 20000; ++i) {
    const double x = RandomFiniteDouble(rng);
    const int n = 1 + i % 17;
    const auto down = ParseEnclosure(FormatDown(x, n));
    const auto up = ParseEnclosure(FormatUp(x, n));
    ASSERT_TRUE(down && up);
    ASSERT_LE(down->upper(), x);
    ASSERT_GE(up->lower(), x);
  }
}

}  // namespace
}  // namespace fbv::bounds
